"""Orekit set-up shared by the CCSDS checks (orekit_opm.py, orekit_oem.py):
the VM, the data directory given as the first argument (leap seconds in
UTC-TAI.history) and, for CENTER_NAME = EARTH, a celestial body: JPL
ephemerides cannot be fetched here, so Earth is registered as a body at the
origin of GCRF (parsing needs the body's name and frames, not its
ephemeris).
"""
import sys
import orekit_jpype as orekit
orekit.initVM()
from jpype import JImplements, JOverride
from java.io import File
from org.orekit.data import DataContext, DirectoryCrawler
from org.orekit.bodies import CelestialBodyFactory
from org.orekit.frames import FramesFactory
from org.orekit.utils import TimeStampedPVCoordinates, Constants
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
