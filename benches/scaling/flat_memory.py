#!/usr/bin/env python3
"""Batch memory against input length (issue 21): `ascent process` in radar
mode on 5 k and on 5 M radar rows of one flight; peak RSS, wall time and
rows per second, whole command and tracking alone (`timing`).

    python3 benches/scaling/flat_memory.py [--ascent target/release/ascent] [--interpolate 16]

The flight: the default scenario with 50 stations at 20 Hz (the station
copies of `cost_growth.py`), simulated once (≈ 315 k rows); each station's
consecutive rows are then interpolated 16× (≈ 5 M rows, errors correlated
over 16 rows: a stress test of size, not of the filter), and every
1000th row of that is the 5 k file. Needs ≈ 2 GB of RAM for the
interpolation in Python and ≈ 1.5 GB of disk (the 5 M run writes a 1 GB
`measurements_radar.csv`).
"""
import argparse
import collections
import json
import os
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, here)
p = argparse.ArgumentParser()
p.add_argument("--ascent", default="target/release/ascent")
p.add_argument("--interpolate", type=int, default=16)
args = p.parse_args()
ascent = os.path.abspath(args.ascent)
sys.argv = [sys.argv[0], "--ascent", ascent]
import cost_growth as cg  # noqa: E402  (the scenario editors)


def densify(src, dst, k):
    head, rows = [], collections.defaultdict(list)
    for line in open(src):
        if not line[:1].isdigit():
            head.append(line)
            continue
        t, st, r, a, e = line.rstrip("\n").split(",")
        rows[st].append((float(t), r, a, e))
    out = []
    for st, rs in rows.items():
        for (t0, *v0), (t1, *v1) in zip(rs, rs[1:]):
            steps = k if t1 - t0 <= 0.2 else 1
            for j in range(steps):
                f = j / steps
                v = ["" if a == "" or b == "" else repr(float(a) + f * (float(b) - float(a))) for a, b in zip(v0, v1)]
                out.append((t0 + f * (t1 - t0), st, *v))
    out.sort(key=lambda x: x[0])
    with open(dst, "w") as f:
        f.writelines(head)
        for t, st, r, a, e in out:
            f.write(f"{t:.6f},{st},{r},{a},{e}\n")
    return len(out)


def thin(src, dst, every):
    n = 0
    with open(src) as f, open(dst, "w") as g:
        for i, line in enumerate(f):
            if not line[:1].isdigit():
                g.write(line)
            elif i % every == 0:
                g.write(line)
                n += 1
    return n


def process(sim, radar, out):
    cmd = ["/usr/bin/time", "-f", "%e %M", ascent, "process", "--nominal", f"{sim}/nominal.csv",
           "--stations", f"{sim}/stations.csv", "--radar", radar, "--mode", "radar", "--out", out]
    r = subprocess.run(cmd, capture_output=True, text=True, check=True)
    wall, rss = r.stderr.strip().splitlines()[-1].split()
    timing = json.load(open(f"{out}/summary.json"))["modes"]["radar"]["timing"]
    return float(wall), int(rss), timing["measurements_per_s"]


with tempfile.TemporaryDirectory() as d:
    scenario = os.path.join(d, "s.toml")
    open(scenario, "w").write(cg.with_rate(cg.with_stations(cg.base, 50), 20))
    sim = os.path.join(d, "sim")
    subprocess.run([ascent, "simulate", "--scenario", scenario, "--out", sim], check=True, capture_output=True)
    big = os.path.join(d, "big.csv")
    n_big = densify(f"{sim}/radar.csv", big, args.interpolate)
    small = os.path.join(d, "small.csv")
    n_small = thin(big, small, 1000)
    print("| radar rows | wall | peak RSS | rows/s, whole command | rows/s, tracking (`timing`) |")
    print("|---|---|---|---|---|")
    for n, path, tag in ((n_small, small, "s"), (n_big, big, "b")):
        wall, rss, per_s = process(sim, path, os.path.join(d, f"out-{tag}"))
        print(f"| {n} | {wall:.2f} s | {rss / 1024:.1f} MB | {n / wall:,.0f} | {per_s:,.0f} |", flush=True)
