#!/usr/bin/env python3
"""Loose runs of the real pairs against the receiver bias each one drew.

    python3 benches/realascent/bias_vs_goals.py /tmp/realpairs/s.json /tmp/realpairs \
        [/tmp/holdout/s.json /tmp/holdout]

Each pair's fixes carry a Gauss-Markov bias (1.5 m per axis, tau 900 s, longer
than the flight) that their sigma columns do not carry; fixes alone cannot tell
it from position, so a run's position (e/sigma)^2 holds about one draw of it per
axis. The draw of a run is its fixes minus the truth, averaged over the flight,
in NSSK (`receiver_bias.py`); z2 = sum over the axes of (draw / 1.5 m)^2 is
chi-square with 3 degrees of freedom. The table gives, per band of z2, how many
runs missed the NEES or the beyond-3-sigma goal (`summarise.py`'s goals). The
controls (truth = nominal) are left out.
"""
import json
import os
import re
import sys

import numpy as np

import receiver_bias as rb
import summarise

BANDS = [(0.0, 1.0), (1.0, 3.0), (3.0, 6.0), (6.0, float("inf"))]


def draw_z2(case):
    """Sum over NSSK axes of (flight-mean fix error / generator sigma)^2."""
    keys = rb.header_keys(os.path.join(case, "nominal.csv"))
    axes = rb.nssk_axes(*(float(keys[k]) for k in ("site_lat_deg", "site_lon_deg", "azimuth_deg")))
    truth = {round(r[0], 3): r[1:] for r in rb.rows(os.path.join(case, "truth.csv"))}
    errors = [rb.to_nssk(axes, r[0], r[1:] - truth[round(r[0], 3)])
              for r in rb.rows(os.path.join(case, "pvt.csv")) if round(r[0], 3) in truth]
    mean = np.array(errors).mean(axis=0)
    return float(((mean / rb.GENERATOR_BIAS_SIGMA_M) ** 2).sum())


def is_control(pair):
    a, b = re.sub(r"_s\d+$", "", pair).replace("given_", "").split("_")
    return a == b


def runs(scores_path, folder):
    scores = json.load(open(scores_path))
    for key, r in sorted(scores.items()):
        pair = key.split("/")[0]
        if key.endswith("/loose") and "counts" in r and not is_control(pair):
            x = summarise.row(key, r)
            missed = "nees" in x["miss"] or "out3" in x["miss"]
            yield draw_z2(os.path.join(folder, pair)), missed, x["nees"]


def main():
    args = sys.argv[1:]
    if len(args) < 2 or len(args) % 2:
        sys.exit(__doc__)
    rows = [run for s, f in zip(args[::2], args[1::2]) for run in runs(s, f)]
    z2 = np.array([r[0] for r in rows])
    missed = np.array([r[1] for r in rows])
    nees = np.array([r[2] for r in rows])
    print(f"{len(rows)} loose runs; NEES and draw correlate at {np.corrcoef(z2, nees)[0, 1]:.2f}")
    for lo, hi in BANDS:
        m = (z2 >= lo) & (z2 < hi)
        if m.any():
            print(f"  z2 in [{lo:g}, {hi:g}): {m.sum():3d} runs, NEES or beyond-3-sigma goal missed "
                  f"in {missed[m].sum():3d} ({100 * missed[m].mean():.0f} %), median NEES {np.median(nees[m]):.1f}")


if __name__ == "__main__":
    main()
