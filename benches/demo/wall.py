#!/usr/bin/env python3
"""Wall time of `ascent demo` for one or more binaries, runs alternated so
that a change in the machine's load falls on every binary alike.

    python3 benches/demo/wall.py [--runs N] BINARY [BINARY ...]

Prints, per binary, the median, minimum and maximum wall time (s) and the
median user + system CPU time (s) over N runs (default 15) after 2 warm-up
runs each. Each run writes into a fresh temporary folder.
"""
import argparse
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time


def one_run(binary):
    out = tempfile.mkdtemp(prefix="ascent_demo_")
    shutil.rmtree(out)
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([binary, "demo", "--out", out], check=True,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    shutil.rmtree(out)
    return wall, cpu


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=15)
    parser.add_argument("binaries", nargs="+")
    args = parser.parse_args()
    for b in args.binaries:
        if not os.access(b, os.X_OK):
            sys.exit(f"{b}: not an executable")
        for _ in range(2):
            one_run(b)
    runs = {b: [] for b in args.binaries}
    for _ in range(args.runs):
        for b in args.binaries:
            runs[b].append(one_run(b))
    for b, r in runs.items():
        walls = [w for w, _ in r]
        cpus = [c for _, c in r]
        print(f"{b}: wall median {statistics.median(walls):.3f} s "
              f"(min {min(walls):.3f}, max {max(walls):.3f}), "
              f"CPU median {statistics.median(cpus):.3f} s, {len(r)} runs")


if __name__ == "__main__":
    main()
