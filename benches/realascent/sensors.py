"""Radar and receiver fixes on a true 1-s ECEF trajectory, drawn as
testdata/realascent/README.md states its own were: 1 Hz per station above its 3° mask,
60 m / 1.5 mrad, about 1 % gross errors of 20σ on one component; fixes at 1 Hz with 2 m white
noise per axis plus a Gauss–Markov bias (1.5 m per axis, τ 900 s), velocity 0.05 m/s, the σ
columns carrying the white part only."""
import csv
import json
import math
import os
import shutil

import numpy as np

from geom import Hermite, enu_axes, geodetic_to_ecef, radar_ideal

EPOCH = "2020-03-15T12:00:00 UTC"  # testdata/realascent's epoch
GROSS_PROBABILITY = 0.008  # 8 of 1213 rows in crs8_crs9, 14 of 1970 in crs8_crs8
GROSS_SIGMA = 20.0
FIX_SIGMA_M, FIX_SIGMA_MPS = 2.0, 0.05
BIAS_SIGMA_M, BIAS_TAU_S = 1.5, 900.0


def write_truth(out, t, p, v, label):
    with open(os.path.join(out, "truth.csv"), "w") as f:
        f.write(f"# truth: {label}\n# frame: ECEF\n# epoch: {EPOCH}\nt_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps\n")
        for i in range(len(t)):
            f.write(f"{t[i]:.3f},{p[i, 0]:.4f},{p[i, 1]:.4f},{p[i, 2]:.4f},"
                    f"{v[i, 0]:.6f},{v[i, 1]:.6f},{v[i, 2]:.6f}\n")


def write_radar(out, stations_csv, t, p, v, rng):
    at = Hermite(t, p, v)
    shutil.copy(stations_csv, os.path.join(out, "stations.csv"))
    rows, gross = [], []
    for s in csv.DictReader(open(stations_csv)):
        lat, lon, h = float(s["lat_deg"]), float(s["lon_deg"]), float(s["alt_m"])
        r_st, axes = geodetic_to_ecef(lat, lon, h), enu_axes(lat, lon)
        sigma = np.array([float(s["sigma_range_m"]), float(s["sigma_az_rad"]), float(s["sigma_el_rad"])])
        mask = math.radians(float(s["min_el_deg"]))
        for tr in t[1:]:
            z = np.array(radar_ideal(at, r_st, axes, tr))
            if z[2] < mask:
                continue
            z += rng.normal(0.0, 1.0, 3) * sigma
            if rng.random() < GROSS_PROBABILITY:
                k, sign = int(rng.integers(3)), (1 if rng.random() < 0.5 else -1)
                z[k] += sign * GROSS_SIGMA * sigma[k]
                gross.append((tr, s["name"], ("range", "az", "el")[k], sign))
            z[1] %= 2 * math.pi
            rows.append((tr, s["name"], z))
    rows.sort(key=lambda r: r[0])
    with open(os.path.join(out, "radar.csv"), "w") as f:
        f.write(f"# epoch: {EPOCH}\ntime_s,station,range_m,az_rad,el_rad\n")
        for tr, name, z in rows:
            f.write(f"{tr:.3f},{name},{z[0]:.3f},{z[1]:.8f},{z[2]:.8f}\n")
    with open(os.path.join(out, "gross.csv"), "w") as f:
        f.write("time_s,station,component,size_sigma\n")
        for tr, name, comp, sign in gross:
            f.write(f"{tr:.3f},{name},{comp},{'+' if sign > 0 else '-'}{GROSS_SIGMA:.0f}\n")
    return len(rows), len(gross)


def write_fixes(out, t, p, v, rng):
    phi = math.exp(-1.0 / BIAS_TAU_S)
    bias = rng.normal(0.0, BIAS_SIGMA_M, 3)
    cp, cv = FIX_SIGMA_M**2, FIX_SIGMA_MPS**2
    with open(os.path.join(out, "pvt.csv"), "w") as f:
        f.write(f"# epoch: {EPOCH}\ntime_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,sigma_pos_m,sigma_vel_mps,"
                "cov_xx_m2,cov_xy_m2,cov_xz_m2,cov_yy_m2,cov_yz_m2,cov_zz_m2,"
                "cov_vxvx_m2ps2,cov_vxvy_m2ps2,cov_vxvz_m2ps2,cov_vyvy_m2ps2,cov_vyvz_m2ps2,cov_vzvz_m2ps2\n")
        for i in range(1, len(t)):
            bias = phi * bias + rng.normal(0.0, BIAS_SIGMA_M * math.sqrt(1 - phi**2), 3)
            x = p[i] + bias + rng.normal(0.0, FIX_SIGMA_M, 3)
            y = v[i] + rng.normal(0.0, FIX_SIGMA_MPS, 3)
            f.write(f"{t[i]:.3f},{x[0]:.4f},{x[1]:.4f},{x[2]:.4f},{y[0]:.6f},{y[1]:.6f},{y[2]:.6f},"
                    f"{FIX_SIGMA_M},{FIX_SIGMA_MPS},{cp},0,0,{cp},0,{cp},{cv},0,0,{cv},0,{cv}\n")


def write_reference(out, t, p, v):
    s = int(round(t[-1]))
    lines = ["CCSDS_OPM_VERS = 3.0", "CREATION_DATE = 2020-03-15T12:00:00", "ORIGINATOR = ASCENT-BENCHES",
             "OBJECT_NAME = LAUNCHER", "OBJECT_ID = LAUNCHER", "CENTER_NAME = EARTH", "REF_FRAME = ITRF2014",
             "TIME_SYSTEM = UTC", f"EPOCH = 2020-03-15T12:{s // 60:02d}:{s % 60:02d}.000"]
    lines += [f"{k} = {x / 1e3:.9f} [km]" for k, x in zip(("X", "Y", "Z"), p[-1])]
    lines += [f"{k} = {x / 1e3:.9f} [km/s]" for k, x in zip(("X_DOT", "Y_DOT", "Z_DOT"), v[-1])]
    open(os.path.join(out, "reference.opm"), "w").write("\n".join(lines) + "\n")


def write_pair(out, nominal_csv, stations_csv, truth, label, events, seed, provenance):
    """A pair folder as testdata/realascent's: the nominal copied, the truth and its sensors."""
    os.makedirs(out, exist_ok=True)
    t, p, v = truth
    rng = np.random.default_rng(seed)
    shutil.copy(nominal_csv, os.path.join(out, "nominal.csv"))
    write_truth(out, t, p, v, label)
    n, g = write_radar(out, stations_csv, t, p, v, rng)
    write_fixes(out, t, p, v, rng)
    write_reference(out, t, p, v)
    meta = {"pair": os.path.basename(out), "seed": seed, "epoch": EPOCH, "t_end_s": float(t[-1]),
            "made_by": "benches/realascent/make_pairs.py", "source": provenance,
            "flights": {"truth": {"flight": label, "events": events}}, "radar_lines": n, "gross_lines": g}
    json.dump(meta, open(os.path.join(out, "meta.json"), "w"), indent=1)
    return n, g
