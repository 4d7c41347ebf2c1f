#!/usr/bin/env python3
"""How `ascent process` (radar mode) grows with the flight's length, the
radar rate and the number of stations (issue 21): for each variant of the
default scenario, `ascent simulate` writes a launch and `ascent process`
tracks it; the table gives radar rows, wall time and peak RSS of
`process` (best of 3), and time per row.

    python3 benches/scaling/cost_growth.py [--ascent target/release/ascent]

Variants: coast after cutoff 30 (default) / 300 s (beyond, the stations
have lost the vehicle: no more rows); every station's
rate 0.5 (default) / 1 / 5 / 20 Hz; 8 (default) / 16 / 32 / 50 stations,
the extra ones copies of the default eight moved by 0.05° steps (the same
geometry, more data).
"""
import argparse
import os
import re
import subprocess
import tempfile
import time
import resource

p = argparse.ArgumentParser()
p.add_argument("--ascent", default="target/release/ascent")
args, _ = p.parse_known_args()
ascent = os.path.abspath(args.ascent)
base = subprocess.run([ascent, "scenario", "default"], capture_output=True, text=True, check=True).stdout


def with_coast(text, s):
    return re.sub(r"^coast_s = .*$", f"coast_s = {s}", text, count=1, flags=re.M)


def with_rate(text, hz):
    return re.sub(r"^rate_hz = .*$", f"rate_hz = {hz}", text, flags=re.M)


def station_blocks(text):
    """Each `[[stations]]` table with its `[stations.measures]`, as text."""
    blocks, cur = [], None
    for line in text.splitlines(keepends=True):
        if line.startswith("[[stations]]"):
            if cur is not None:
                blocks.append("".join(cur))
            cur = [line]
        elif cur is not None and line.startswith("[") and not line.startswith("[stations.measures]"):
            blocks.append("".join(cur))
            cur = None
        elif cur is not None:
            cur.append(line)
    if cur is not None:
        blocks.append("".join(cur))
    return blocks


def with_stations(text, n):
    blocks = station_blocks(text)
    extra = []
    for k in range(n - len(blocks)):
        b = blocks[k % len(blocks)]
        copy = k // len(blocks) + 1
        b = re.sub(r'name = "(.*)"', lambda m: f'name = "{m.group(1)} {copy + 1}"', b, count=1)
        b = re.sub(r"lat_deg = (.*)", lambda m: f"lat_deg = {float(m.group(1)) + 0.05 * copy:.4f}", b, count=1)
        extra.append(b if b.endswith("\n\n") else b + "\n")
    i = text.index("[[stations]]")
    return text[:i] + "".join(extra) + text[i:]


def run(label, scenario):
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "s.toml")
        open(path, "w").write(scenario)
        sim = os.path.join(d, "sim")
        subprocess.run([ascent, "simulate", "--scenario", path, "--out", sim, "--seed", "1"],
                       check=True, capture_output=True)
        rows = sum(1 for l in open(os.path.join(sim, "radar.csv")) if l[:1].isdigit())
        best = None
        for k in range(3):
            out = os.path.join(d, f"p{k}")
            cmd = ["/usr/bin/time", "-f", "%e %M", ascent, "process", "--nominal", f"{sim}/nominal.csv",
                   "--stations", f"{sim}/stations.csv", "--radar", f"{sim}/radar.csv", "--mode", "radar",
                   "--out", out]
            r = subprocess.run(cmd, capture_output=True, text=True, check=True)
            wall, rss = r.stderr.strip().splitlines()[-1].split()
            t = (float(wall), int(rss))
            best = t if best is None or t[0] < best[0] else best
        print(f"| {label} | {rows} | {best[0]:.2f} s | {best[1] / 1024:.0f} MB | {1e6 * best[0] / rows:.0f} µs |",
              flush=True)


if __name__ == "__main__":
    print("| variant | radar rows | wall | peak RSS | per row |")
    print("|---|---|---|---|---|")
    for s in (30, 300):
        run(f"coast {s} s", with_coast(base, s))
    for hz in (1, 5, 20):
        run(f"rate {hz} Hz", with_rate(base, hz))
    for n in (16, 32, 50):
        run(f"{n} stations", with_stations(base, n))
