"""Orekit's CCSDS parser on Ascent's cutoff OPMs (issue 17): each file must
parse, and its covariance (Orekit returns SI units) must be the filter's:
√(trace of the position block) equal to summary.json's position σ.

Usage: python orekit_opm.py DATA_DIR RUN_DIR   (orekit_opm.sh sets it up)

The Orekit set-up (leap seconds, the Earth body) is orekit_setup.py.
"""
import json
import math
import os
import sys
import orekit_setup  # noqa: F401  (the VM, the data, the Earth body)
from java.io import File
from org.orekit.data import DataSource
from org.orekit.files.ccsds.ndm import ParserBuilder

summary = json.load(open(os.path.join(sys.argv[2], "summary.json")))
parser = ParserBuilder().buildOpmParser()
for mode, m in summary["modes"].items():
    path = os.path.join(sys.argv[2], f"cutoff_{mode}.opm")
    opm = parser.parseMessage(DataSource(File(path)))
    data = opm.getData()
    pv = data.getStateVectorBlock().toTimeStampedPVCoordinates()
    cov = data.getCovarianceBlock().getCovarianceMatrix()
    sigma_m = math.sqrt(sum(cov.getEntry(i, i) for i in range(3)))
    want = m["cutoff"]["position_sigma_m"]
    ok = abs(sigma_m / want - 1) < 1e-12
    print(f"{mode}: epoch {pv.getDate()}, |r| {pv.getPosition().getNorm():.3f} m, "
          f"σ_pos from Orekit's covariance {sigma_m:.6f} m, summary.json {want:.6f} m: "
          f"{'equal' if ok else 'DIFFERENT'}")
    if not ok:
        sys.exit(1)
