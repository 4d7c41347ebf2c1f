#!/usr/bin/env python3
"""The receiver bias actually drawn in a real-ascent case's fixes, in NSSK axes.

    python3 benches/realascent/receiver_bias.py [testdata/realascent/crs8_crs9]

The case's `pvt.csv` is the true flight plus 2 m white noise per axis plus a
Gauss-Markov bias (1.5 m per axis, tau 900 s) that its sigma columns do not
carry (its README). The fix minus the truth, averaged over 60 s (white part
2/sqrt(60) = 0.26 m), is that bias. Its size against 1.5 m says how far any
filter, even one told the generator's own bias model, must stray on that
one realisation: with tau = 900 s longer than the flight, the whole flight
sees about one draw, and the mean (e/sigma)^2 of one axis is a chi-square
with one degree of freedom, not its mean.

NSSK axes as in docs/frames.md: X downrange at the launch azimuth, Y up, Z
across, fixed at lift-off (inertial).
"""
import math
import os
import sys

import numpy as np

OMEGA_RADPS = 7.292115e-5  # WGS-84 Earth rotation rate
GENERATOR_BIAS_SIGMA_M = 1.5  # the case's README
WINDOW_S = 60.0


def header_keys(path):
    keys = {}
    for line in open(path):
        if not line.startswith("#"):
            break
        if ":" in line:
            k, v = line[1:].split(":", 1)
            keys[k.strip()] = v.strip()
    return keys


def rows(path):
    out = []
    for line in open(path):
        if line.startswith("#") or line[0].isalpha():
            continue
        out.append([float(x) for x in line.split(",")[:4]])
    return np.array(out)


def nssk_axes(lat_deg, lon_deg, az_deg):
    la, lo, az = map(math.radians, (lat_deg, lon_deg, az_deg))
    east = np.array([-math.sin(lo), math.cos(lo), 0.0])
    north = np.array([-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la)])
    up = np.array([math.cos(la) * math.cos(lo), math.cos(la) * math.sin(lo), math.sin(la)])
    x = math.cos(az) * north + math.sin(az) * east
    return np.array([x, up, np.cross(x, up)])


def to_nssk(axes, t_s, d_ecef):
    c, s = math.cos(OMEGA_RADPS * t_s), math.sin(OMEGA_RADPS * t_s)
    rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return axes @ rz @ d_ecef


def main():
    case = sys.argv[1] if len(sys.argv) > 1 else "testdata/realascent/crs8_crs9"
    keys = header_keys(os.path.join(case, "nominal.csv"))
    axes = nssk_axes(*(float(keys[k]) for k in ("site_lat_deg", "site_lon_deg", "azimuth_deg")))
    truth = {round(r[0], 3): r[1:] for r in rows(os.path.join(case, "truth.csv"))}
    err = []
    for r in rows(os.path.join(case, "pvt.csv")):
        t = truth.get(round(r[0], 3))
        if t is not None:
            err.append([r[0], *to_nssk(axes, r[0], r[1:] - t)])
    err = np.array(err)
    print(f"{case}: fix minus truth, NSSK, {WINDOW_S:.0f}-s means (m)")
    print("  t_s       X      Y      Z    |worst|/1.5 m")
    for lo in np.arange(0.0, err[-1, 0], WINDOW_S):
        m = (err[:, 0] >= lo) & (err[:, 0] < lo + WINDOW_S)
        mean = err[m, 1:].mean(axis=0)
        worst = np.abs(mean).max() / GENERATOR_BIAS_SIGMA_M
        print(f"  {lo:5.0f}  {mean[0]:6.2f} {mean[1]:6.2f} {mean[2]:6.2f}   {worst:.1f}")
    white = (err[1:, 1:] - err[:-1, 1:]).std(axis=0) / math.sqrt(2.0)
    print("white part per axis (successive differences / sqrt 2):", np.round(white, 2))


if __name__ == "__main__":
    main()
