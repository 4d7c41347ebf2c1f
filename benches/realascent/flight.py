"""A real flight's trajectory from its webcast altitude and downrange (shahar603/Telemetry-Data,
transcribed in testdata/realascent/telemetry), made as testdata/realascent/README.md says its
own were: a smoothing spline per coordinate, weights from the webcast's resolution, a penalty
on the jerk, free acceleration jumps at MECO, SES (and SECO), placed on the great circle leaving
SLC-40 at the launch azimuth. With LAM the 1-s acceleration and its changes match that
folder's CRS-9 truth (within 1 m/s², jerk RMS 0.25 / 0.04 / 0.06 against 0.22 / 0.04 / 0.06
m/s³ in stage 1, early and late stage 2)."""
import json
import math

import numpy as np
from scipy.interpolate import BSpline

from geom import geodetic_to_ecef

SITE = (28.56194, -80.57722, 5.0)  # SLC-40, testdata/realascent/crs8_crs9/meta.json
AZ_DEG = 42.80681494315676  # Earth-relative launch azimuth for 51.6°, the same meta.json
R_MEAN_M = 6371000.0  # mean Earth radius (IUGG)
KNOT_S = 2.0  # knot spacing of the smoothing spline
K = 5  # quintic: the jerk is continuous within a stage
LAM = 3.0  # jerk penalty, s⁵ per (residual/σ)²
RES_LOW_M, RES_HIGH_M, RES_SWITCH_M = 100.0, 1000.0, 100e3  # webcast resolution below/above 100 km
HUBER_K = 2.0  # residuals beyond 2σ are down-weighted (webcast glitches)
PAD_S = 10  # seconds at rest on the pad before lift-off


def jerk_gram(knots, nc):
    """∫ B'''_i B'''_j dt, exact (Gauss–Legendre, 4 points per knot interval)."""
    basis = BSpline(knots, np.eye(nc), K)
    gx, gw = np.polynomial.legendre.leggauss(4)
    g = np.zeros((nc, nc))
    for a, b in zip(knots[:-1], knots[1:]):
        if b > a:
            x = 0.5 * (b - a) * gx + 0.5 * (a + b)
            j = basis(x, 3)
            g += (j * (0.5 * (b - a) * gw)[:, None]).T @ j
    return g


def fit(t, y, sigma, joints):
    """min Σ w (y − f)²/σ² + LAM ∫ f'''², robust weights; knots of multiplicity 4 at the
    joints keep position and velocity continuous and let the acceleration jump."""
    inner = [x for x in np.arange(t[0] + KNOT_S, t[-1] - KNOT_S / 2, KNOT_S)
             if all(abs(x - j) > KNOT_S / 2 for j in joints)]
    inner += [j for j in joints for _ in range(K - 1)]
    knots = np.r_[[t[0]] * (K + 1), sorted(inner), [t[-1]] * (K + 1)]
    b = BSpline.design_matrix(t, knots, K).toarray()
    g = jerk_gram(knots, b.shape[1])
    w0 = 1.0 / sigma**2
    w = w0.copy()
    for _ in range(6):
        bw = b * w[:, None]
        c = np.linalg.solve(b.T @ bw + LAM * g, bw.T @ y)
        z = np.abs(y - b @ c) / sigma
        w = w0 * np.minimum(1.0, HUBER_K / np.maximum(z, 1e-12))
    return BSpline(knots, c, K)


def ground_map(s, h):
    """ECEF position at downrange s (flown at height h: the angle is s/(R + h)) and height h
    on the great circle leaving the site at the launch azimuth."""
    la, lo = math.radians(SITE[0]), math.radians(SITE[1])
    u0 = np.array([math.cos(la) * math.cos(lo), math.cos(la) * math.sin(lo), math.sin(la)])
    e = np.array([-math.sin(lo), math.cos(lo), 0.0])
    n = np.cross(u0, e)
    a = math.radians(AZ_DEG)
    d0 = math.cos(a) * n + math.sin(a) * e
    th = s / (R_MEAN_M + h)
    u = math.cos(th) * u0 + math.sin(th) * d0
    return geodetic_to_ecef(math.degrees(math.asin(u[2])), math.degrees(math.atan2(u[1], u[0])), h + SITE[2])


def state(flight, t, side=0.0):
    """ECEF position, velocity and acceleration at t (side −1/+1: just before/after)."""
    tq = t + side * 1e-9
    sp_s, sp_h = flight["s"], flight["h"]
    s, h = float(sp_s(tq)), float(sp_h(tq))
    sd, hd, sdd, hdd = float(sp_s(tq, 1)), float(sp_h(tq, 1)), float(sp_s(tq, 2)), float(sp_h(tq, 2))
    d = 1.0  # m: the map's partials by central differences (its curvature is 1/R)
    m = ground_map
    p = m(s, h)
    ps, ph = (m(s + d, h) - m(s - d, h)) / (2 * d), (m(s, h + d) - m(s, h - d)) / (2 * d)
    pss, phh = (m(s + d, h) - 2 * p + m(s - d, h)) / d**2, (m(s, h + d) - 2 * p + m(s, h - d)) / d**2
    psh = (m(s + d, h + d) - m(s + d, h - d) - m(s - d, h + d) + m(s - d, h - d)) / (4 * d * d)
    v = ps * sd + ph * hd
    acc = ps * sdd + ph * hdd + pss * sd**2 + 2 * psh * sd * hd + phh * hd**2
    return p, v, acc


def load(fn):
    """The flight of a telemetry file, smoothed over all of it (`end_s`: its last second)."""
    d = json.load(open(fn))
    t = np.array(d["time"], float)
    h, s = np.array(d["altitude_km"]) * 1e3, np.array(d["downrange_km"]) * 1e3
    pre = np.arange(-PAD_S, 0.0)
    t, h, s = np.r_[pre, t], np.r_[np.zeros(PAD_S), h], np.r_[np.zeros(PAD_S), s]
    sigma = np.where(h < RES_SWITCH_M, RES_LOW_M, RES_HIGH_M)
    ev = d["events"]
    joints = [float(ev[k]) for k in ("meco", "ses1", "seco1") if ev.get(k) is not None and ev[k] < t[-1]]
    return dict(name=d["flight"], source=d["source"], events=ev, joints=joints, end_s=float(t[-1]),
                s=fit(t, s, sigma, joints), h=fit(t, h, sigma, joints))


def table(flight, t_end_s, repeat_joints):
    """(t, p, v, a) every second; at the joints, if asked, the row twice (a before, after)."""
    out = []
    for t in np.arange(0.0, t_end_s + 0.5, 1.0):
        sides = (-1.0, 1.0) if repeat_joints and t in flight["joints"] else (0.0,)
        out += [(t,) + state(flight, t, side) for side in sides]
    return out

