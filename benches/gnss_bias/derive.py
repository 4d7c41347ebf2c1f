#!/usr/bin/env python3
"""The GNSS position bias a receiver's fixes carry on an ascent, from real
broadcast ephemerides against real precise orbits, over a day of launches.

    python3 benches/gnss_bias/derive.py [--ascent target/release/ascent] [--hours 1,2,...]

For each launch hour of 2020-06-25 (the day of the project's navigation
and SP3 files), the default launch is simulated with the receiver's noise
and gross errors turned off: the simulated receiver then measures the
true ranges to the satellites' precise (SP3) positions and clocks, and
solves its fixes with the broadcast ephemerides, so a fix minus the true
flight is the broadcast orbit and clock error seen through the
receiver's geometry along the ascent — what the filter's GNSS bias state
stands for. Those errors, in SSK axes (x downrange, y up, z across),
give per axis

* the bias's σ: the RMS over every fix of every launch (an ensemble of
  launch times, not one flight's realisation);
* its structure function D(Δt) = E[(b(t + Δt) − b(t))²] over the flights,
  which for a first-order Gauss–Markov bias is 2σ²(1 − e^(−Δt/τ)), and
  the correlation time τ each Δt implies.

Prints one table; writes nothing in the project.
"""
import argparse
import math
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "realascent"))
# The CSV header's `# key: value` lines; the launch frame's axes at lift-off
# (SSK x downrange, y geodetic up, z across, in ECEF: docs/frames.md).
from receiver_bias import header_keys, nssk_axes as ssk_axes  # noqa: E402

A_WGS, F_WGS = 6378137.0, 1.0 / 298.257223563  # WGS-84
LAGS_S = [10, 30, 60, 120, 240, 400]


def table(path):
    lines = [l for l in open(path) if not l.startswith("#")]
    names = lines[0].strip().split(",")
    data = np.array([[float(x) if x else np.nan for x in l.strip().split(",")] for l in lines[1:]])
    return {n: data[:, i] for i, n in enumerate(names)}


def site_ecef(lat_deg, lon_deg, alt_m):
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    e2 = F_WGS * (2 - F_WGS)
    n = A_WGS / math.sqrt(1 - e2 * math.sin(la) ** 2)
    return np.array([(n + alt_m) * math.cos(la) * math.cos(lo),
                     (n + alt_m) * math.cos(la) * math.sin(lo),
                     (n * (1 - e2) + alt_m) * math.sin(la)])


def truth_at(truth, t):
    """Cubic Hermite of the SSK truth (1 Hz, position and velocity) at t."""
    ts = truth["t_s"]
    i = int(np.clip(np.searchsorted(ts, t) - 1, 0, len(ts) - 2))
    h = ts[i + 1] - ts[i]
    s = (t - ts[i]) / h
    p = [np.array([truth[k][j] for k in ("x_m", "y_m", "z_m")]) for j in (i, i + 1)]
    v = [np.array([truth[k][j] for k in ("vx_mps", "vy_mps", "vz_mps")]) for j in (i, i + 1)]
    h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
    h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
    return h00 * p[0] + h10 * h * v[0] + h01 * p[1] + h11 * h * v[1]


def scenario_for(ascent, hour, iono_factor):
    text = subprocess.run([ascent, "scenario", "default"], check=True, capture_output=True,
                          text=True).stdout
    text = re.sub(r'^liftoff = ".*"$', f'liftoff = "2020-06-25T{hour:02d}:00:00 UTC"', text, flags=re.M)
    for key, value in (("pseudorange_sigma_m", "0.001"), ("pseudorange_rate_sigma_mps", "0.0001"),
                       ("gross_probability", "0.0"), ("iono_truth_factor", str(iono_factor))):
        text, n = re.subn(rf"^{key} = .*$", f"{key} = {value}", text, count=1, flags=re.M)
        assert n == 1, key
    return text


def fix_errors(ascent, hour, iono_factor, work):
    """(t_s, SSK fix − truth) of one launch at `hour` UTC."""
    scen = os.path.join(work, f"h{hour:02d}.toml")
    out = os.path.join(work, f"h{hour:02d}")
    open(scen, "w").write(scenario_for(ascent, hour, iono_factor))
    subprocess.run([ascent, "simulate", "--scenario", scen, "--out", out], check=True,
                   capture_output=True)
    keys = header_keys(os.path.join(out, "truth.csv"))
    lat, lon, alt, az = (float(keys[k]) for k in ("site_lat_deg", "site_lon_deg", "site_alt_m",
                                                  "azimuth_deg"))
    c, origin = ssk_axes(lat, lon, az), site_ecef(lat, lon, alt)
    truth, pvt = table(os.path.join(out, "truth.csv")), table(os.path.join(out, "pvt.csv"))
    rows = []
    for k, t in enumerate(pvt["time_s"]):
        fix = np.array([pvt[a][k] for a in ("x_m", "y_m", "z_m")])
        rows.append((t, *(c @ (fix - origin) - truth_at(truth, t))))
    return np.array(rows)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--ascent", default="target/release/ascent")
    ap.add_argument("--hours", default=",".join(str(h) for h in range(1, 23)))
    ap.add_argument("--iono-factor", type=float, default=1.0,
                    help="true ionosphere over the receiver's Klobuchar model (1: none left)")
    a = ap.parse_args()
    hours = [int(h) for h in a.hours.split(",")]
    with tempfile.TemporaryDirectory() as work:
        flights = [fix_errors(a.ascent, h, a.iono_factor, work) for h in hours]
    every = np.vstack([f[:, 1:] for f in flights])
    sigma = np.sqrt(np.mean(every**2, axis=0))
    mean = every.mean(axis=0)
    print(f"{len(flights)} launches (hours {a.hours} UTC), {len(every)} fixes, true ionosphere "
          f"{a.iono_factor} × Klobuchar's; SSK x, y, z")
    print(f"  mean fix − truth       {mean[0]:6.2f} {mean[1]:6.2f} {mean[2]:6.2f} m")
    print(f"  σ (RMS)                {sigma[0]:6.2f} {sigma[1]:6.2f} {sigma[2]:6.2f} m"
          f"   (RMS of the three {math.sqrt(np.mean(sigma**2)):.2f} m)")
    print("  per flight, RMS        " + "  ".join(
        f"{h:02d}h " + "/".join(f"{v:.1f}" for v in np.sqrt(np.mean(f[:, 1:]**2, axis=0)))
        for h, f in zip(hours, flights)))
    print("  lag s   D(Δt) m² x, y, z            τ implied s x, y, z   pairs")
    for lag in LAGS_S:
        diffs = []
        for f in flights:
            t, b = f[:, 0], f[:, 1:]
            j = np.searchsorted(t, t + lag - 0.5)
            ok = (j < len(t))
            ok[ok] &= np.abs(t[j[ok]] - t[ok] - lag) < 0.5
            diffs.append(b[j[ok]] - b[ok])
        d = np.vstack(diffs)
        big_d = np.mean(d**2, axis=0)
        ratio = 1 - big_d / (2 * sigma**2)
        tau = [(-lag / math.log(r)) if 0 < r < 1 else float("inf") for r in ratio]
        print(f"  {lag:5d}   {big_d[0]:7.3f} {big_d[1]:7.3f} {big_d[2]:7.3f}      "
              f"{tau[0]:7.0f} {tau[1]:7.0f} {tau[2]:7.0f}   {len(d)}")


if __name__ == "__main__":
    sys.exit(main())
