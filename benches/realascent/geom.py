"""WGS-84 geometry and the contract's radar model (two-way light time, Earth rotation) for
the real-pair generator. Checked against testdata/realascent's own radar file by
check_radar.py: residuals zero-mean with the stated 60 m / 1.5 mrad."""
import math

import numpy as np

A_WGS, F_WGS = 6378137.0, 1.0 / 298.257223563  # WGS-84 (NIMA TR8350.2)
E2 = F_WGS * (2 - F_WGS)
OMEGA = 7.292115e-5  # Earth rotation, rad/s (IERS Conventions 2010)
C_LIGHT = 299792458.0  # m/s
LIGHT_TIME_ITERATIONS = 6  # 1e-9 s after three at 1000 km


def geodetic_to_ecef(lat_deg, lon_deg, h_m):
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    n = A_WGS / math.sqrt(1 - E2 * math.sin(la) ** 2)
    return np.array([(n + h_m) * math.cos(la) * math.cos(lo),
                     (n + h_m) * math.cos(la) * math.sin(lo),
                     (n * (1 - E2) + h_m) * math.sin(la)])


def enu_axes(lat_deg, lon_deg):
    """East, north and up (the ellipsoid's normal) at a geodetic point, ECEF."""
    la, lo = math.radians(lat_deg), math.radians(lon_deg)
    e = np.array([-math.sin(lo), math.cos(lo), 0.0])
    n = np.array([-math.sin(la) * math.cos(lo), -math.sin(la) * math.sin(lo), math.cos(la)])
    u = np.array([math.cos(la) * math.cos(lo), math.cos(la) * math.sin(lo), math.sin(la)])
    return e, n, u


def rz(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


class Hermite:
    """Cubic Hermite interpolation through 1-s ECEF samples of position and velocity."""

    def __init__(self, t, p, v):
        self.t, self.p, self.v = t, p, v

    def __call__(self, tq):
        i = int(np.clip(np.searchsorted(self.t, tq) - 1, 0, len(self.t) - 2))
        h = self.t[i + 1] - self.t[i]
        s = (tq - self.t[i]) / h
        h00, h10 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s
        h01, h11 = -2 * s**3 + 3 * s**2, s**3 - s**2
        return h00 * self.p[i] + h10 * h * self.v[i] + h01 * self.p[i + 1] + h11 * h * self.v[i + 1]


def radar_ideal(position_at, r_station, axes, t_receive):
    """Two-way range (up + down)/2 tagged at reception, azimuth and elevation from the
    station at reception to the vehicle at reflection, in an inertial frame aligned with
    ECEF at reception (CONTRACT.md's radar conventions)."""
    tau_down = 0.0
    for _ in range(LIGHT_TIME_ITERATIONS):
        p = rz(-OMEGA * tau_down) @ position_at(t_receive - tau_down)
        tau_down = np.linalg.norm(p - r_station) / C_LIGHT
    p_bounce = rz(-OMEGA * tau_down) @ position_at(t_receive - tau_down)
    tau_up = tau_down
    for _ in range(LIGHT_TIME_ITERATIONS):
        s_transmit = rz(-OMEGA * (tau_down + tau_up)) @ r_station
        tau_up = np.linalg.norm(p_bounce - s_transmit) / C_LIGHT
    los = p_bounce - r_station
    e, n, u = axes
    az = math.atan2(los @ e, los @ n) % (2 * math.pi)
    el = math.asin((los @ u) / np.linalg.norm(los))
    return C_LIGHT * (tau_down + tau_up) / 2, az, el
