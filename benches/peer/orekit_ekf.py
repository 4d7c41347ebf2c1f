"""Orekit's extended Kalman filter (KalmanEstimator) on the peer-ballistic radar
file, for its accuracy and its throughput beside Ascent's (orekit_ekf.sh).

Usage: python orekit_ekf.py DATA_DIR CASE_DIR [REPEATS]
  DATA_DIR  Orekit data: UTC-TAI.history only (orekit_ekf.sh writes it)
  CASE_DIR  shared/testdata/peer-ballistic (radar, stations, nominal, truth)

The filter, as the case's README states Orekit's own run:
- NumericalPropagatorBuilder, point mass + J2 (J2OnlyPerturbation, WGS-84
  constants; no drag), Cartesian state in GCRF; Dormand-Prince 8(5,3).
- Process noise 1e-6 m^2/s^3: white acceleration noise, so Q over dt is
  q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I]. Orekit's ConstantProcessNoise would
  add one fixed Q per measurement, i.e. six times a second here and also
  between the rows of one epoch (dt = 0), so a small provider gives Q(dt).
  It is Python called from Java (3,606 calls a loop, ~10 us each); the time
  spent in it is printed with each repeat, a lower bound of what it costs.
- Range (two-way, light time, time tag = reception) and AngularAzEl per row,
  the stations' sigma; one DynamicOutlierFilter(warm-up 10, 3 sigma) per type
  (Orekit's warm-up counts the measurements processed, over all types).
- Initial state: nominal.csv's t = 0 row (ECEF -> GCRF), covariance
  diag(1 km^2 x3, (10 m/s)^2 x3), wide for the 509 m / 9 m/s error.

Zero EOP: Orekit's ITRF wants an EOP history; a loader registered below gives
a zero entry (UT1-UTC, LOD, pole, nutation corrections) for each day around
the epoch, and the ITRF is taken with simpleEOP = true (no tidal terms), so
ITRF = GCRF rotated by precession-nutation, ERA and TIO locator only.

Prints the position/velocity error RMS over 300-600 s against truth.csv (in
ECEF), the rows rejected per type, then the estimation loop's time
(processMeasurements over the prebuilt list, a fresh builder and estimator
each repeat), each repeat and the best, as scalar components per second.
"""
import csv
import math
import sys
import time

import orekit_jpype as orekit
orekit.initVM()
from jpype import JArray, JDouble, JImplements, JOverride
from java.io import File
from java.util import ArrayList
from org.hipparchus.geometry.euclidean.threed import Vector3D
from org.hipparchus.linear import MatrixUtils
from org.orekit.bodies import GeodeticPoint, OneAxisEllipsoid
from org.orekit.data import DataContext, DirectoryCrawler
from org.orekit.estimation.measurements import (AngularAzEl, EstimatedMeasurementBase,
                                                GroundStation, ObservableSatellite, Range)
from org.orekit.estimation.measurements.modifiers import DynamicOutlierFilter
from org.orekit.estimation.sequential import KalmanEstimatorBuilder
from org.orekit.forces.gravity import J2OnlyPerturbation
from org.orekit.frames import EOPEntry, FramesFactory, ITRFVersion, TopocentricFrame
from org.orekit.orbits import CartesianOrbit, PositionAngleType
from org.orekit.propagation.conversion import (DormandPrince853IntegratorBuilder,
                                               NumericalPropagatorBuilder)
from org.orekit.time import AbsoluteDate, TimeScalesFactory
from org.orekit.utils import Constants, IERSConventions, PVCoordinates

# The case (README.md of peer-ballistic).
MU = 3.986004418e14                        # m^3/s^2, README
J2 = 1.08262668355315e-3                   # README
RMS_WINDOW_S = (300.0, 600.0)              # README's error window
# The filter (README's "process noise 1e-6 m^2/s^3", warm-up 10, 3 sigma).
PROCESS_NOISE = 1e-6                       # m^2/s^3, acceleration PSD
OUTLIER_WARMUP, OUTLIER_SIGMAS = 10, 3.0
SIGMA0_POS_M, SIGMA0_VEL_MPS = 1000.0, 10.0  # initial sigma: 509 m, 9 m/s off
# Integrator: Orekit's orbit-determination tutorials' min/max step and
# position tolerance (steps here are never longer than the 1 s between rows).
MIN_STEP_S, MAX_STEP_S, POSITION_TOL_M = 0.001, 300.0, 10.0
POSITION_SCALE_M = 1.0                     # normalisation of the state
EOP_DAYS = 10                              # zero EOP entries each side

data_dir, case = sys.argv[1], sys.argv[2]
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 5
DataContext.getDefault().getDataProvidersManager().addProvider(DirectoryCrawler(File(data_dir)))
utc = TimeScalesFactory.getUTC()
with open(f"{case}/radar.csv") as f:  # '# epoch: 2024-03-20T12:00:00 UTC'
    stamp, scale = f.readline().removeprefix("# epoch:").split()
assert scale == "UTC", scale
epoch = AbsoluteDate(stamp, utc)


@JImplements("org.orekit.frames.EopHistoryLoader")
class ZeroEop:
    """One all-zero EOP entry per day around the epoch."""
    @JOverride
    def fillHistory(self, converter, history):
        mjd0 = int(epoch.getMJD())  # whole MJD of the epoch (UTC)
        for mjd in range(mjd0 - EOP_DAYS, mjd0 + EOP_DAYS + 1):
            date = AbsoluteDate.createMJDDate(mjd, 0.0, utc)
            history.add(EOPEntry(mjd, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
                                 ITRFVersion.ITRF_2020, date))


FramesFactory.addEOPHistoryLoader(IERSConventions.IERS_2010, ZeroEop())
itrf = FramesFactory.getITRF(IERSConventions.IERS_2010, True)
gcrf = FramesFactory.getGCRF()
earth = OneAxisEllipsoid(Constants.WGS84_EARTH_EQUATORIAL_RADIUS,
                         Constants.WGS84_EARTH_FLATTENING, itrf)


def rows(name):
    """The CSV's rows as dicts, '#' comment lines skipped."""
    with open(f"{case}/{name}") as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def given(*values):
    """True when every value is present (blank or missing cells are not)."""
    return all(v not in (None, "") and v.strip().lower() != "nan" for v in values)


@JImplements("org.orekit.estimation.sequential.CovarianceMatrixProvider")
class WhiteAcceleration:
    """P0 as chosen above; Q(dt) of white acceleration noise, dt >= 0."""
    def __init__(self):
        self.p0 = MatrixUtils.createRealDiagonalMatrix(
            [SIGMA0_POS_M ** 2] * 3 + [SIGMA0_VEL_MPS ** 2] * 3)
        self.cache = {}  # dt (s) -> Java matrix; dt here is 0 or 1 s
        self.seconds = 0.0  # time spent in getProcessNoiseMatrix

    @JOverride
    def getInitialCovarianceMatrix(self, state):
        return self.p0

    @JOverride
    def getProcessNoiseMatrix(self, previous, current):
        start = time.perf_counter()
        dt = abs(current.getDate().durationFrom(previous.getDate()))
        q = self.cache.get(dt)
        if q is None:
            pp, pv, vv = PROCESS_NOISE * dt ** 3 / 3, PROCESS_NOISE * dt ** 2 / 2, PROCESS_NOISE * dt
            m = [[0.0] * 6 for _ in range(6)]
            for i in range(3):
                m[i][i], m[i][i + 3], m[i + 3][i], m[i + 3][i + 3] = pp, pv, pv, vv
            q = self.cache[dt] = MatrixUtils.createRealMatrix(m)
        self.seconds += time.perf_counter() - start
        return q


# Measurements, built once: per row a Range and an AngularAzEl (both values).
sat = ObservableSatellite(0)
stations, sigmas = {}, {}
for s in rows("stations.csv"):
    point = GeodeticPoint(math.radians(float(s["lat_deg"])), math.radians(float(s["lon_deg"])),
                          float(s["alt_m"]))
    stations[s["name"]] = GroundStation(TopocentricFrame(earth, point, s["name"]))
    sigmas[s["name"]] = (float(s["sigma_range_m"]), float(s["sigma_az_rad"]), float(s["sigma_el_rad"]))
range_filter = DynamicOutlierFilter(OUTLIER_WARMUP, OUTLIER_SIGMAS)
angle_filter = DynamicOutlierFilter(OUTLIER_WARMUP, OUTLIER_SIGMAS)
measurements, skipped, components = ArrayList(), {"range": 0, "azel": 0}, 0
radar = sorted(rows("radar.csv"), key=lambda r: float(r["time_s"]))  # stable
for r in radar:
    date = epoch.shiftedBy(float(r["time_s"]))
    station = stations[r["station"]]
    s_range, s_az, s_el = sigmas[r["station"]]
    if given(r.get("range_m")):
        m = Range(station, True, date, float(r["range_m"]), s_range, 1.0, sat)
        m.addModifier(range_filter)
        measurements.add(m)
        components += 1
    else:
        skipped["range"] += 1
    if given(r.get("az_rad"), r.get("el_rad")):  # AngularAzEl takes both
        m = AngularAzEl(station, date, JArray(JDouble)([float(r["az_rad"]), float(r["el_rad"])]),
                        JArray(JDouble)([s_az, s_el]), JArray(JDouble)([1.0, 1.0]), sat)
        m.addModifier(angle_filter)
        measurements.add(m)
        components += 2
    else:
        skipped["azel"] += 1
print(f"measurements: {len(radar)} rows, {measurements.size()} Orekit measurements, "
      f"{components} scalar components; rows without range {skipped['range']}, "
      f"without az/el {skipped['azel']}")

# Initial guess: nominal's first row, ECEF -> GCRF.
n0 = rows("nominal.csv")[0]
assert float(n0["t_s"]) == 0.0
pv_ecef = PVCoordinates(Vector3D(*(float(n0[k]) for k in ("x_m", "y_m", "z_m"))),
                        Vector3D(*(float(n0[k]) for k in ("vx_mps", "vy_mps", "vz_mps"))))
initial_orbit = CartesianOrbit(itrf.getTransformTo(gcrf, epoch).transformPVCoordinates(pv_ecef),
                               gcrf, epoch, MU)


def estimator(observer=None):
    """A fresh builder and KalmanEstimator from the initial guess, and its Q provider."""
    integrator = DormandPrince853IntegratorBuilder(MIN_STEP_S, MAX_STEP_S, POSITION_TOL_M)
    builder = NumericalPropagatorBuilder(initial_orbit, integrator, PositionAngleType.TRUE,
                                         POSITION_SCALE_M)  # adds NewtonianAttraction(MU)
    builder.addForceModel(J2OnlyPerturbation(MU, Constants.WGS84_EARTH_EQUATORIAL_RADIUS, J2, itrf))
    noise = WhiteAcceleration()
    kalman = KalmanEstimatorBuilder().addPropagationConfiguration(builder, noise).build()
    if observer is not None:
        kalman.setObserver(observer)
    return kalman, noise


@JImplements("org.orekit.estimation.sequential.KalmanObserver")
class Recorder:
    """Keeps the corrected ECEF state after each measurement, counts rejections."""
    def __init__(self):
        self.states, self.rejected = {}, {"range": 0, "azel": 0}

    @JOverride
    def init(self, estimation):  # a default method, but JPype's proxy needs it
        pass

    @JOverride
    def evaluationPerformed(self, estimation):
        predicted = estimation.getPredictedMeasurement()
        if predicted.getStatus() == EstimatedMeasurementBase.Status.REJECTED:
            kind = "range" if isinstance(predicted.getObservedMeasurement(), Range) else "azel"
            self.rejected[kind] += 1
        state = estimation.getCorrectedSpacecraftStates()[0]
        pv = state.getPVCoordinates(itrf)
        t = round(state.getDate().durationFrom(epoch), 6)
        self.states[t] = ([pv.getPosition().getX(), pv.getPosition().getY(), pv.getPosition().getZ()],
                          [pv.getVelocity().getX(), pv.getVelocity().getY(), pv.getVelocity().getZ()])


# Accuracy run (with the observer; not timed).
recorder = Recorder()
estimator(recorder)[0].processMeasurements(measurements)
truth = {round(float(r["time_s"]), 6): r for r in rows("truth.csv")}
pos_sq, vel_sq = [], []
for t, (p, v) in sorted(recorder.states.items()):
    if RMS_WINDOW_S[0] <= t <= RMS_WINDOW_S[1] and t in truth:
        tr = truth[t]
        pos_sq.append(sum((a - float(tr[k])) ** 2 for a, k in zip(p, ("x", "y", "z"))))
        vel_sq.append(sum((a - float(tr[k])) ** 2 for a, k in zip(v, ("vx", "vy", "vz"))))
t_end = max(recorder.states)
p_end, v_end = recorder.states[t_end]
tr = truth[t_end]
print(f"orekit accuracy over {RMS_WINDOW_S[0]:.0f}-{RMS_WINDOW_S[1]:.0f} s ({len(pos_sq)} epochs): "
      f"position RMS {math.sqrt(sum(pos_sq) / len(pos_sq)):.3f} m, "
      f"velocity RMS {math.sqrt(sum(vel_sq) / len(vel_sq)):.5f} m/s")
print(f"orekit error at t = {t_end:.0f} s: "
      f"{math.dist(p_end, [float(tr[k]) for k in ('x', 'y', 'z')]):.3f} m, "
      f"{math.dist(v_end, [float(tr[k]) for k in ('vx', 'vy', 'vz')]):.5f} m/s")
print(f"orekit rejected: {recorder.rejected['range']} range, {recorder.rejected['azel']} angle pairs")

# Throughput: the estimation loop only, best of `repeats` in this JVM.
times = []
for i in range(repeats):
    kalman, noise = estimator()
    start = time.perf_counter()
    propagator = kalman.processMeasurements(measurements)[0]
    times.append(time.perf_counter() - start)
    end = propagator.getInitialState().getPVCoordinates(itrf).getPosition()
    assert math.dist([end.getX(), end.getY(), end.getZ()], p_end) < 1e-6  # same run as above
    print(f"orekit repeat {i + 1}: {times[-1]:.3f} s, {components / times[-1]:.0f} components/s "
          f"({noise.seconds * 1e3:.0f} ms of it in the Python Q provider)")
best = min(times)
print(f"orekit best: {best:.3f} s, {components / best:.0f} components/s")
print(f"orekit_best_components_per_s {components / best:.1f}")
