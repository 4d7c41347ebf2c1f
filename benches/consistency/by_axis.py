#!/usr/bin/env python3
"""Mean (error/sigma)^2 per axis and phase of the 10-s reports, over simulated
launches (docs/fusion.md, "Session 28": the table by axis).

    python3 benches/consistency/by_axis.py [--scenario F] [--mode radar]
        [--seeds 1..20] [--filter G] [--work DIR]

Each seed is simulated once with the scenario F (`ascent simulate`), then
processed with the filter scenario G (default F) and `--truth`; the table reads
the `true_*` columns of `deviations_<mode>.csv`. A consistent filter has 1 per
axis and 6 for the NEES; a filter whose process noise is far above its flight's
sits at 0.84 / 0.50 per position / velocity axis (`floor.py`).
"""
import argparse
import csv
import os
import subprocess
import sys

ASCENT = os.path.join(os.path.dirname(__file__), "..", "..", "target", "release", "ascent")
NAV = os.path.join(
    os.path.dirname(__file__), "..", "..", "testdata", "gnss", "ESBC00DNK_R_20201770000_01D_MN.rnx.gz"
)
PHASES_S = [(1, 60), (60, 150), (150, 300), (300, 450), (450, 700)]
AXES = [
    ("dx_m", "true_dx_m", "sx_m"),
    ("dy_m", "true_dy_m", "sy_m"),
    ("dz_m", "true_dz_m", "sz_m"),
    ("dvx_mps", "true_dvx_mps", "svx_mps"),
    ("dvy_mps", "true_dvy_mps", "svy_mps"),
    ("dvz_mps", "true_dvz_mps", "svz_mps"),
]


def run(args):
    subprocess.run(args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def one_seed(opts, seed):
    """The deviations CSV rows of one seed, simulated and processed."""
    sim = os.path.join(opts.work, f"sim_{seed}")
    if not os.path.exists(os.path.join(sim, "truth.csv")):
        run([ASCENT, "simulate", "--scenario", opts.scenario, "--out", sim, "--seed", str(seed), "--force"])
    out = os.path.join(opts.work, f"process_{opts.mode}_{seed}")
    inputs = ["--nominal", f"{sim}/nominal.csv", "--stations", f"{sim}/stations.csv", "--radar", f"{sim}/radar.csv"]
    if opts.mode != "radar":
        inputs += ["--gnss-obs", f"{sim}/gnss_obs.rnx", "--pvt", f"{sim}/pvt.csv", "--nav", NAV]
    run([ASCENT, "process", "--scenario", opts.filter or opts.scenario, *inputs, "--mode", opts.mode,
         "--truth", f"{sim}/truth.csv", "--out", out, "--force"])
    with open(os.path.join(out, f"deviations_{opts.mode}.csv")) as f:
        return list(csv.DictReader(f))


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", default=None, help="scenario to simulate (default: the built-in one)")
    p.add_argument("--filter", default=None, help="scenario whose [filter] processes (default: --scenario)")
    p.add_argument("--mode", default="radar", choices=["radar", "loose", "tight"])
    p.add_argument("--seeds", default="1..20")
    p.add_argument("--work", default="/tmp/ascent_by_axis")
    opts = p.parse_args()
    if opts.scenario is None:
        opts.scenario = os.path.join(opts.work, "default.toml")
        os.makedirs(opts.work, exist_ok=True)
        with open(opts.scenario, "w") as f:
            subprocess.run([ASCENT, "scenario", "default"], check=True, stdout=f)
    first, last = (int(v) for v in opts.seeds.split(".."))
    sums = {ph: [0.0] * 7 + [0] for ph in PHASES_S}
    for seed in range(first, last + 1):
        for r in one_seed(opts, seed):
            t = float(r["t_s"])
            for ph in PHASES_S:
                if ph[0] <= t < ph[1]:
                    acc = sums[ph]
                    for i, (est, true, sigma) in enumerate(AXES):
                        acc[i] += ((float(r[est]) - float(r[true])) / float(r[sigma])) ** 2
                    acc[6] += float(r["nees"])
                    acc[7] += 1
    print("| phase, s | x | y | z | vx | vy | vz | NEES |")
    print("|---|---|---|---|---|---|---|---|")
    for (a, b), acc in sums.items():
        n = max(acc[7], 1)
        print(f"| {a}–{b} | " + " | ".join(f"{v / n:.2f}" for v in acc[:7]) + " |")


if __name__ == "__main__":
    sys.exit(main())
