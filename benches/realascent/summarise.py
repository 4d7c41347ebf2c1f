#!/usr/bin/env python3
"""A table of the shared scorer's JSON (`score_realascent.py --json FILE`) over many pairs,
against issue 16's goals: NEES ≤ 9, reports beyond 3σ ≤ 5 %, good radar rejected ≤ 1.5 %,
good fixes rejected ≤ 2 %, no lock-out, every gross error rejected.

    python3 benches/realascent/summarise.py scores.json
"""
import json
import re
import sys
from collections import defaultdict

GOALS = dict(nees=9.0, out3=0.05, radar=0.015, fixes=0.02)


def row(key, r):
    c = r["counts"]
    radar = c["radar_good_rej"] / max(c["radar_good"], 1)
    fixes = c["pvt_rej"] / c["pvt"] if c["pvt"] else None
    miss = [k for k, v in (("nees", r["nees6_mean"]), ("out3", r["frac_out3"]), ("radar", radar),
                           ("fixes", fixes)) if v is not None and v > GOALS[k]]
    if r["lockouts"]:
        miss.append("lock-out")
    if c["gross_rej"] < c["gross"]:
        miss.append("gross")
    return dict(key=key, nees=r["nees6_mean"], out3=r["frac_out3"], radar=radar, fixes=fixes,
                pos=r["pos_rms_m"], vel=r["vel_rms_mps"], miss=miss)


def main():
    scores = json.load(open(sys.argv[1]))
    rows = [row(k, r) for k, r in sorted(scores.items()) if "/" in k and "counts" in r]
    print(f"{'pair/mode':24s} {'NEES':>6s} {'>3σ':>5s} {'radar rej':>9s} {'fix rej':>7s} "
          f"{'pos RMS':>8s} {'vel RMS':>8s}  goals missed")
    for x in rows:
        fx = f"{100 * x['fixes']:6.1f}%" if x["fixes"] is not None else f"{'-':>7s}"
        print(f"{x['key']:24s} {x['nees']:6.1f} {100 * x['out3']:4.0f}% {100 * x['radar']:8.1f}% {fx} "
              f"{x['pos']:8.1f} {x['vel']:8.3f}  {', '.join(x['miss'])}")
    groups = defaultdict(list)
    for x in rows:
        pair, mode = x["key"].split("/")
        groups[(re.sub(r"_s\d+$", "", pair), mode)].append(x)
    print(f"\n{'pairs (draws)':24s} {'NEES mean':>9s} {'range':>11s} {'>3σ max':>8s} "
          f"{'fix rej max':>11s} {'meet all':>8s}")
    for (pair, mode), xs in sorted(groups.items()):
        n = [x["nees"] for x in xs]
        fx = [x["fixes"] for x in xs if x["fixes"] is not None]
        fxs = f"{100 * max(fx):10.1f}%" if fx else f"{'-':>11s}"
        ok = sum(not x["miss"] for x in xs)
        print(f"{pair + '/' + mode + f' ({len(xs)})':24s} {sum(n) / len(n):9.2f} {min(n):5.1f}–{max(n):5.1f} "
              f"{100 * max(x['out3'] for x in xs):7.0f}% {fxs} {ok:5d}/{len(xs)}")


if __name__ == "__main__":
    main()
