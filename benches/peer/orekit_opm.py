"""Orekit's CCSDS parser on Ascent's cutoff OPMs (issue 17): each file must
parse, and its covariance (Orekit returns SI units) must be the filter's:
√(trace of the position block) equal to summary.json's position σ.

Usage: python orekit_opm.py DATA_DIR RUN_DIR   (orekit_opm.sh sets it up)

Orekit needs leap seconds (UTC-TAI.history in DATA_DIR) and, for
CENTER_NAME = EARTH, a celestial body. JPL ephemerides cannot be fetched
here, so Earth is registered as a body at the origin of GCRF: parsing an
OPM needs the body's name and frames, not its ephemeris.
"""
import json
import math
import os
import sys
import orekit_jpype as orekit
orekit.initVM()
from jpype import JImplements, JOverride
from java.io import File
from org.orekit.data import DataContext, DirectoryCrawler, DataSource
from org.orekit.files.ccsds.ndm import ParserBuilder
from org.orekit.bodies import CelestialBodyFactory
from org.orekit.frames import FramesFactory
from org.orekit.utils import IERSConventions, TimeStampedPVCoordinates, Constants
from org.hipparchus.geometry.euclidean.threed import Vector3D

DataContext.getDefault().getDataProvidersManager().addProvider(DirectoryCrawler(File(sys.argv[1])))

@JImplements("org.orekit.bodies.CelestialBody")
class Earth:
    @JOverride
    def getName(self): return "EARTH"
    @JOverride
    def getGM(self): return Constants.WGS84_EARTH_MU
    @JOverride
    def getInertiallyOrientedFrame(self): return FramesFactory.getGCRF()
    @JOverride
    def getBodyOrientedFrame(self): return FramesFactory.getGCRF()
    @JOverride
    def getPVCoordinates(self, date, frame):
        return TimeStampedPVCoordinates(date, Vector3D.ZERO, Vector3D.ZERO)
    @JOverride
    def getPosition(self, date, frame):
        return Vector3D.ZERO

@JImplements("org.orekit.bodies.CelestialBodyLoader")
class Loader:
    @JOverride
    def loadCelestialBody(self, name): return Earth()

CelestialBodyFactory.addCelestialBodyLoader(CelestialBodyFactory.EARTH, Loader())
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
