#!/usr/bin/env python3
"""Checks geom.radar_ideal against a radar file made by someone else: testdata/realascent's
(the issue's generator). Good rows minus the model on the true trajectory should be
zero-mean with the stations' σ (60 m, 1.5 mrad).

    python3 benches/realascent/check_radar.py [testdata/realascent/crs8_crs9]
"""
import csv
import math
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from geom import Hermite, enu_axes, geodetic_to_ecef, radar_ideal  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def rows(fn):
    return list(csv.DictReader(line for line in open(fn) if not line.startswith("#")))


def main():
    d = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "../../testdata/realascent/crs8_crs9")
    tr = np.array([[float(r[k]) for k in ("t_s", "x_m", "y_m", "z_m", "vx_mps", "vy_mps", "vz_mps")]
                   for r in rows(os.path.join(d, "truth.csv"))])
    at = Hermite(tr[:, 0], tr[:, 1:4], tr[:, 4:7])
    stations = {r["name"]: r for r in rows(os.path.join(d, "stations.csv"))}
    gross = {(float(r["time_s"]), r["station"]) for r in rows(os.path.join(d, "gross.csv"))}
    res = {}
    for r in rows(os.path.join(d, "radar.csv")):
        t, name = float(r["time_s"]), r["station"]
        if (t, name) in gross:
            continue
        s = stations[name]
        lat, lon, h = float(s["lat_deg"]), float(s["lon_deg"]), float(s["alt_m"])
        rng, az, el = radar_ideal(at, geodetic_to_ecef(lat, lon, h), enu_axes(lat, lon), t)
        daz = (float(r["az_rad"]) - az + math.pi) % (2 * math.pi) - math.pi
        res.setdefault(name, []).append((float(r["range_m"]) - rng, daz, float(r["el_rad"]) - el))
    print(f"{'station':14s} {'rows':>5s} {'range mean/σ m':>16s} {'az mean/σ mrad':>16s} {'el mean/σ mrad':>16s}")
    for name, v in res.items():
        v = np.array(v)
        m, s = v.mean(0), v.std(0)
        print(f"{name:14s} {len(v):5d} {m[0]:7.2f} / {s[0]:5.1f} {1e3 * m[1]:7.3f} / {1e3 * s[1]:5.2f} "
              f"{1e3 * m[2]:7.3f} / {1e3 * s[2]:5.2f}")


if __name__ == "__main__":
    main()
