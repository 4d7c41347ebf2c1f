"""Orekit's CCSDS parser on Ascent's trajectory OEMs (issue 17): each file
must parse; every ephemeris line must be the trajectory CSV's state (to
the digits written) and every covariance's √(trace of the position block)
the CSV's sigma_pos_m, in Orekit's SI units.

Usage: python orekit_oem.py DATA_DIR RUN_DIR   (orekit_opm.sh sets it up)
The Orekit set-up (leap seconds, the Earth body) is orekit_setup.py.
"""
import csv
import math
import os
import sys
run = sys.argv[2]
import orekit_setup  # noqa: F401  (the VM, the data, the Earth body)
from java.io import File
from org.orekit.data import DataSource
from org.orekit.files.ccsds.ndm import ParserBuilder
from org.orekit.time import TimeScalesFactory

parser = ParserBuilder().buildOemParser()
utc = TimeScalesFactory.getUTC()
for mode in ("radar", "loose", "tight"):
    path = os.path.join(run, f"trajectory_{mode}.oem")
    if not os.path.exists(path):
        continue
    oem = parser.parseMessage(DataSource(File(path)))
    seg = oem.getSegments().get(0)
    states = list(seg.getData().getEphemeridesDataLines())
    covs = list(seg.getData().getCovarianceMatrices())
    table = list(csv.DictReader(open(os.path.join(run, f"trajectory_{mode}.csv"))))
    finite = [r for r in table if math.isfinite(float(r["x_m"]))]
    # The OEM's first line is the first finite row; keys in ms from lift-off.
    t_first = float(finite[0]["t_s"])
    times = [float(r["t_s"]) for r in finite]
    t0 = states[0].getDate()
    worst_pos, worst_sigma = 0.0, 0.0
    for pv, cov in zip(states, covs):
        t = t_first + pv.getDate().durationFrom(t0)
        k = min(range(len(times)), key=lambda i: abs(times[i] - t))
        if abs(times[k] - t) > 1e-6:
            sys.exit(f"{mode}: no CSV row at {t} s")
        r = finite[k]
        p = pv.getPosition()
        d = math.dist((p.getX(), p.getY(), p.getZ()), (float(r["x_m"]), float(r["y_m"]), float(r["z_m"])))
        worst_pos = max(worst_pos, d)
        m = cov.getCovarianceMatrix()
        s = math.sqrt(sum(m.getEntry(i, i) for i in range(3)))
        worst_sigma = max(worst_sigma, abs(s / float(r["sigma_pos_m"]) - 1))
    ok = len(states) == len(covs) > 100 and worst_pos < 1e-6 and worst_sigma < 1e-9
    print(f"{mode}: {len(states)} states, {len(covs)} covariances, {seg.getMetadata().getStartTime()} "
          f"to {seg.getMetadata().getStopTime()}; worst |r| difference to the CSV {worst_pos:.2e} m, "
          f"worst σ_pos ratio − 1 {worst_sigma:.1e}: {'equal' if ok else 'DIFFERENT'}")
    if not ok:
        sys.exit(1)
