#!/usr/bin/env python3
"""Real pairs beyond testdata/realascent's one, for judging the filter on flights it was not
tuned on. Each pair folder has the layout of testdata/realascent/crs8_crs9 (nominal, truth,
stations, radar, gross, pvt, reference, meta), so the shared scorer takes it as it is:

    python3 benches/realascent/make_pairs.py --out /tmp/realpairs
    python3 ../shared/tools/score_realascent.py --data /tmp/realpairs --pair $(ls /tmp/realpairs) --json s.json
    python3 benches/realascent/summarise.py s.json

Three kinds, all with fresh sensor draws (seeds):
- A_B_sN for every two flights of testdata/realascent/telemetry (nominal A, truth B, both
  smoothed by flight.py, as far as both go), and with --controls A_A_sN;
- given_crs8_crs9_sN: the given pair's own trajectories;
- given_crs9_crs8_sN: the given pair reversed (the nominal from its CRS-9 truth, acceleration by
  second-order differences of its velocity, one-sided at the joints; the truth its CRS-8
  nominal).
"""
import argparse
import glob
import json
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import flight  # noqa: E402
from sensors import EPOCH, write_pair  # noqa: E402

DATA = os.path.join(HERE, "../../testdata/realascent")
GIVEN = os.path.join(DATA, "crs8_crs9")
STATIONS = os.path.join(GIVEN, "stations.csv")


def rows(fn):
    return np.array([[float(x) for x in line.split(",")] for line in open(fn) if line[0].isdigit()])


def header(fn):
    return [line for line in open(fn) if line.startswith("#")]


def write_nominal(fn, first_line, rows_tpva, site_lines):
    with open(fn, "w") as f:
        f.write(first_line + "# frame: ECEF\n" + f"# epoch: {EPOCH}\n" + "".join(site_lines))
        f.write("t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2\n")
        for t, p, v, a in rows_tpva:
            f.write(f"{t:.3f},{p[0]:.4f},{p[1]:.4f},{p[2]:.4f},{v[0]:.6f},{v[1]:.6f},{v[2]:.6f},"
                    f"{a[0]:.6f},{a[1]:.6f},{a[2]:.6f}\n")


SITE_LINES = [f"# site_lat_deg: {flight.SITE[0]}\n", f"# site_lon_deg: {flight.SITE[1]}\n",
              f"# site_alt_m: {flight.SITE[2]}\n", f"# azimuth_deg: {flight.AZ_DEG:.6f}\n"]


def telemetry_pairs(out, seeds, controls):
    files = sorted(glob.glob(os.path.join(DATA, "telemetry", "*.json")))
    flights = {os.path.basename(f)[:-5]: flight.load(f) for f in files}
    for a, fa in flights.items():
        for b, fb in flights.items():
            if a == b and not controls:
                continue
            # nominal and truth as far as both flights' telemetry goes
            end_s = min(fa["end_s"], fb["end_s"])
            nominal = os.path.join(out, "nominals", f"{a}_to_{end_s:.0f}s.csv")
            if not os.path.exists(nominal):
                os.makedirs(os.path.dirname(nominal), exist_ok=True)
                src = fa["source"]["analysed"]
                write_nominal(nominal, f"# nominal: {fa['name']} from shahar603/Telemetry-Data {src['commit'][:10]} "
                                       f"{src['path']}; smoothed by benches/realascent/flight.py\n",
                              flight.table(fa, end_s, True), SITE_LINES)
            rows_b = flight.table(fb, end_s, False)
            truth = tuple(np.array([r[k] for r in rows_b]) for k in range(3))
            for seed in seeds:
                write_pair(os.path.join(out, f"{a}_{b}_s{seed}"), nominal, STATIONS, truth, fb["name"],
                           fb["events"], seed, {"nominal": fa["source"], "truth": fb["source"]})


def given_pairs(out, seeds):
    meta = json.load(open(os.path.join(GIVEN, "meta.json")))
    tr9 = rows(os.path.join(GIVEN, "truth.csv"))
    nom8 = rows(os.path.join(GIVEN, "nominal.csv"))
    _, first = np.unique(nom8[:, 0], return_index=True)
    tr8 = nom8[first]  # the CRS-8 nominal is CRS-8's own trajectory
    source = {"pair": "testdata/realascent/crs8_crs9", "source": meta["source"]}
    for seed in seeds:
        write_pair(os.path.join(out, f"given_crs8_crs9_s{seed}"), os.path.join(GIVEN, "nominal.csv"), STATIONS,
                   (tr9[:, 0], tr9[:, 1:4], tr9[:, 4:7]), "SpaceX CRS-9",
                   meta["flights"]["truth"]["events"], seed, source)
    nominal9 = os.path.join(out, "nominals", "crs9_given.csv")
    os.makedirs(os.path.dirname(nominal9), exist_ok=True)
    write_nominal(nominal9, "# nominal: SpaceX CRS-9, testdata/realascent/crs8_crs9/truth.csv; acceleration by "
                            "second-order differences of its velocity, one-sided at the joints\n",
                  differenced(tr9, meta["flights"]["truth"]["joints_s"]), header(os.path.join(GIVEN, "nominal.csv"))[3:])
    for seed in seeds:
        write_pair(os.path.join(out, f"given_crs9_crs8_s{seed}"), nominal9, STATIONS,
                   (tr8[:, 0], tr8[:, 1:4], tr8[:, 4:7]), "SpaceX CRS-8",
                   meta["flights"]["nominal"]["events"], seed, source)


def differenced(tr, joints):
    """(t, p, v, a) rows with a from v by second-order differences, one-sided next to and
    at a joint (where the row is repeated: before, after)."""
    t, p, v = tr[:, 0], tr[:, 1:4], tr[:, 4:7]
    back = lambda i: (3 * v[i] - 4 * v[i - 1] + v[i - 2]) / 2  # noqa: E731
    fwd = lambda i: (-3 * v[i] + 4 * v[i + 1] - v[i + 2]) / 2  # noqa: E731
    out = []
    for i in range(len(t)):
        if t[i] in joints:
            out += [(t[i], p[i], v[i], back(i)), (t[i], p[i], v[i], fwd(i))]
        elif i == 0 or t[i - 1] in joints:
            out.append((t[i], p[i], v[i], fwd(i)))
        elif i == len(t) - 1 or t[i + 1] in joints:
            out.append((t[i], p[i], v[i], back(i)))
        else:
            out.append((t[i], p[i], v[i], (v[i + 1] - v[i - 1]) / 2))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--out", default="/tmp/realpairs")
    ap.add_argument("--seeds", type=int, nargs="*", default=[1, 2, 3, 4, 5])
    ap.add_argument("--controls", action="store_true", help="also A_A (truth = nominal)")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    telemetry_pairs(a.out, a.seeds, a.controls)
    given_pairs(a.out, a.seeds)
    print("\n".join(sorted(d for d in os.listdir(a.out) if d != "nominals")))


if __name__ == "__main__":
    main()
