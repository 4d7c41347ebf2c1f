//! The instantaneous impact point (IIP) of range safety: where the vehicle
//! would reach the ellipsoid if its thrust stopped now, by ballistic
//! flight under point-mass and J2 gravity, in vacuum (the IIP of the
//! intact vehicle, as range safety computes it in real time) or with the
//! drag of a given ballistic coefficient in the US 1976 air
//! ([`Ballistic`]), with its σ ellipse from the state covariance.
//!
//! The flight is propagated in the inertial frame that coincides with
//! ECEF at the state's epoch (classical RK4, [`crate::propagate::rk4_step`]);
//! the surface is crossed where the geodetic height changes sign (the
//! ellipsoid is symmetric about the rotation axis, so the height needs no
//! rotation), found by regula falsi inside the step; the longitude then
//! takes off the Earth's rotation over the flight.

use crate::propagate::rk4_step;
use ascent_core::atmosphere::air;
use ascent_core::earth::Ellipsoid;
use ascent_core::frames::LocalFrame;
use ascent_core::geodetic::Geodetic;
use ascent_core::gravity::acceleration_j2;
use nalgebra::{Matrix2, Matrix6, SMatrix, Vector3, Vector6};

/// RK4 step of the ballistic flight, s: the local error (n h)⁵ is 5e-12
/// of the state at LEO mean motion, and the flight's curvature near the
/// surface is that of the same gravity.
const STEP_S: f64 = 5.0;
/// RK4 step with drag below [`AIR_TOP_M`], s: a reentering body
/// decelerates by tens of g over a few seconds.
const AIR_STEP_S: f64 = 0.5;
/// Height below which drag is integrated with [`AIR_STEP_S`], m: above
/// it the US 1976 density is below 2·10⁻⁸ kg/m³.
const AIR_TOP_M: f64 = 120e3;
/// The crossing is found when the height is within this of the surface, m
/// (a microsecond of fall at a few km/s is a few mm).
const CROSSING_TOLERANCE_M: f64 = 1e-6;
/// ... or when its bracket is this short, s.
const CROSSING_BRACKET_S: f64 = 1e-12;
/// Most regula-falsi steps of the crossing; each one shrinks the bracket,
/// Illinois' halving keeps it superlinear, and 200 steps of plain
/// bisection would bracket 5 s to below 1e-12 s anyway.
const CROSSING_STEPS: usize = 200;
/// Longest ballistic flight searched, in Keplerian periods: an orbit whose
/// perigee dips below the surface meets it within one revolution.
const MAX_FLIGHT_PERIODS: f64 = 1.1;
/// An osculating perigee this far above the equatorial radius cannot
/// reach the surface within a revolution (J2 moves the osculating perigee
/// by a few km, docs/orbit.md): no flight is propagated.
const PERIGEE_MARGIN_M: f64 = 20e3;
/// Finite-difference steps of the IIP's Jacobian: position, m; velocity,
/// m/s. Small beside any launch σ, large beside the crossing's precision (a few µm).
const DX_M: f64 = 1.0;
const DV_MPS: f64 = 1e-3;

/// What the ballistic flight feels besides gravity.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ballistic {
    /// Ballistic coefficient m/(C_D·A), kg/m²: drag −½ρ|vₐ|vₐ/B with vₐ
    /// the velocity through the air, which turns with the Earth; `None`:
    /// vacuum.
    pub ballistic_kgpm2: Option<f64>,
}

impl Ballistic {
    /// One RK4 step of `h_s` of the inertial state `x`.
    fn step(&self, x: &Vector6<f64>, h_s: f64, ell: &Ellipsoid) -> Vector6<f64> {
        let Some(b) = self.ballistic_kgpm2 else {
            return rk4_step(x, h_s, ell);
        };
        let f = |x: &Vector6<f64>| {
            let r = x.fixed_rows::<3>(0).into_owned();
            let v = x.fixed_rows::<3>(3).into_owned();
            let v_air = v - ell.omega_ecef_radps().cross(&r);
            let rho = air(Geodetic::altitude_m(&r, ell)).density_kgpm3;
            let a = acceleration_j2(&r, ell) - v_air * (0.5 * rho * v_air.norm() / b);
            Vector6::new(v.x, v.y, v.z, a.x, a.y, a.z)
        };
        let k1 = f(x);
        let k2 = f(&(x + k1 * (h_s / 2.0)));
        let k3 = f(&(x + k2 * (h_s / 2.0)));
        let k4 = f(&(x + k3 * h_s));
        x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h_s / 6.0)
    }

    /// The step to take from `x`, whose geodetic height `height` gives.
    fn step_s(
        &self,
        x: &Vector6<f64>,
        ell: &Ellipsoid,
        height: impl Fn(&Vector6<f64>) -> f64,
    ) -> f64 {
        let in_air = self.ballistic_kgpm2.is_some()
            && !above_by_radius(x, ell, AIR_TOP_M)
            && height(x) < AIR_TOP_M;
        if in_air {
            AIR_STEP_S
        } else {
            STEP_S
        }
    }
}

/// Where and when a ballistic flight meets the ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactPoint {
    /// Geodetic latitude and longitude of the impact (height 0).
    pub geodetic: Geodetic,
    /// Flight time from the state to the impact, s.
    pub flight_s: f64,
    /// The impact point in ECEF at the impact time, m.
    pub r_ecef_m: Vector3<f64>,
}

/// The IIP with its horizontal uncertainty.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImpactWithSigma {
    /// The impact point of the state itself.
    pub point: ImpactPoint,
    /// Covariance of the impact's north and east position, m².
    pub cov_ne_m2: Matrix2<f64>,
}

impl ImpactWithSigma {
    /// The 1σ ellipse: semi-major and semi-minor axes, m, and the major
    /// axis' azimuth from north towards east, rad in [0, π).
    pub fn ellipse(&self) -> (f64, f64, f64) {
        let c = &self.cov_ne_m2;
        let (nn, ee, ne) = (c[(0, 0)], c[(1, 1)], c[(0, 1)]);
        let mean = 0.5 * (nn + ee);
        let half = (0.25 * (nn - ee).powi(2) + ne * ne).sqrt();
        let azimuth = (0.5 * (2.0 * ne).atan2(nn - ee)).rem_euclid(std::f64::consts::PI);
        (
            (mean + half).max(0.0).sqrt(),
            (mean - half).max(0.0).sqrt(),
            azimuth,
        )
    }
}

/// The impact point of the ECEF state (r, v) on `ell` in vacuum; `None`
/// when the flight does not come down within a revolution (an orbit, or
/// escape). A state at or below the surface impacts where it is.
pub fn impact_point(
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    ell: &Ellipsoid,
) -> Option<ImpactPoint> {
    impact_point_with(r_ecef_m, v_ecef_mps, ell, &Ballistic::default())
}

/// As [`impact_point`], for the flight `ballistic` describes.
pub fn impact_point_with(
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    ell: &Ellipsoid,
    ballistic: &Ballistic,
) -> Option<ImpactPoint> {
    let height = |x: &Vector6<f64>| Geodetic::altitude_m(&x.fixed_rows::<3>(0).into_owned(), ell);
    let v_inertial = v_ecef_mps + ell.omega_ecef_radps().cross(r_ecef_m);
    let mut x = Vector6::new(
        r_ecef_m.x,
        r_ecef_m.y,
        r_ecef_m.z,
        v_inertial.x,
        v_inertial.y,
        v_inertial.z,
    );
    if height(&x) <= 0.0 {
        return Some(at_surface(&x, 0.0, ell));
    }
    if perigee_radius_m(r_ecef_m, &v_inertial, ell) > ell.a_m + PERIGEE_MARGIN_M {
        return None;
    }
    let max_flight_s = MAX_FLIGHT_PERIODS * period_s(r_ecef_m, &v_inertial, ell)?;
    let mut t_s = 0.0;
    while t_s < max_flight_s {
        let step_s = ballistic.step_s(&x, ell, height);
        let next = ballistic.step(&x, step_s, ell);
        // Far from the surface the radius alone says the step stays above.
        let below_m = (!above_by_radius(&next, ell, 0.0))
            .then(|| height(&next))
            .filter(|h_m| *h_m <= 0.0);
        if let Some(below_m) = below_m {
            let above_m = height(&x);
            let h = crossing_s(
                |h| height(&ballistic.step(&x, h, ell)),
                above_m,
                step_s,
                below_m,
            );
            return Some(at_surface(&ballistic.step(&x, h, ell), t_s + h, ell));
        }
        x = next;
        t_s += step_s;
    }
    None
}

/// Whether the point of `x` is surely higher than `h_m` above the
/// ellipsoid by its radius alone: the geodetic height of a point outside
/// is at least |r| − a (no point of the ellipsoid is farther than a from
/// the centre), so the flight's steps far from the surface need no
/// Vermeille (its cube root and six roots were most of a flight's cost).
fn above_by_radius(x: &Vector6<f64>, ell: &Ellipsoid, h_m: f64) -> bool {
    let r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    let bound_m = ell.a_m + h_m;
    r2 > bound_m * bound_m
}

/// The time h in (0, `hi_s`] at which `height(h)` crosses zero, from
/// `height(0) = above_m > 0` and `height(hi_s) = below_m ≤ 0`: the Illinois
/// variant of regula falsi (M. Dowell, P. Jarratt, BIT 11 (1971) 168–174),
/// which halves the stale end's value so that the bracket closes from both
/// sides. A smooth height meets [`CROSSING_TOLERANCE_M`] in a handful of
/// steps where bisection took forty.
fn crossing_s(height: impl Fn(f64) -> f64, above_m: f64, hi_s: f64, below_m: f64) -> f64 {
    let (mut a, mut fa) = (0.0, above_m);
    let (mut b, mut fb) = (hi_s, below_m);
    let mut stale = 0i8; // which end kept its place last: −1 a, +1 b
    for _ in 0..CROSSING_STEPS {
        if fb.abs() <= CROSSING_TOLERANCE_M || b - a <= CROSSING_BRACKET_S {
            return b;
        }
        let c = (a * fb - b * fa) / (fb - fa);
        // A secant point on the bracket's end (rounding) is no progress:
        // bisect instead.
        let c = if c > a && c < b { c } else { 0.5 * (a + b) };
        let fc = height(c);
        if fc > 0.0 {
            (a, fa) = (c, fc);
            if stale == 1 {
                fb *= 0.5;
            }
            stale = 1;
        } else {
            (b, fb) = (c, fc);
            if stale == -1 {
                fa *= 0.5;
            }
            stale = -1;
        }
    }
    b
}

/// The impact point and its north-east covariance from the ECEF state's
/// 6×6 covariance `p`, by the Jacobian of the impact position (central
/// differences); `None` if the state or a neighbour does not come down.
/// In vacuum.
pub fn impact_with_sigma(
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    p: &Matrix6<f64>,
    ell: &Ellipsoid,
) -> Option<ImpactWithSigma> {
    impact_with_sigma_with(r_ecef_m, v_ecef_mps, p, ell, &Ballistic::default())
}

/// As [`impact_with_sigma`], for the flight `ballistic` describes.
pub fn impact_with_sigma_with(
    r_ecef_m: &Vector3<f64>,
    v_ecef_mps: &Vector3<f64>,
    p: &Matrix6<f64>,
    ell: &Ellipsoid,
    ballistic: &Ballistic,
) -> Option<ImpactWithSigma> {
    let point = impact_point_with(r_ecef_m, v_ecef_mps, ell, ballistic)?;
    let frame = LocalFrame::station(&point.geodetic, ell);
    let mut jacobian = SMatrix::<f64, 2, 6>::zeros();
    for k in 0..6 {
        let step = if k < 3 { DX_M } else { DV_MPS };
        let mut plus = [*r_ecef_m, *v_ecef_mps];
        let mut minus = plus;
        plus[k / 3][k % 3] += step;
        minus[k / 3][k % 3] -= step;
        let a = impact_point_with(&plus[0], &plus[1], ell, ballistic)?;
        let b = impact_point_with(&minus[0], &minus[1], ell, ballistic)?;
        // North and east (the station frame's X and Z) of the difference.
        let d = frame.vector_from_ecef(&(a.r_ecef_m - b.r_ecef_m)) / (2.0 * step);
        jacobian[(0, k)] = d.x;
        jacobian[(1, k)] = d.z;
    }
    let cov = jacobian * p * jacobian.transpose();
    Some(ImpactWithSigma {
        point,
        cov_ne_m2: (cov + cov.transpose()) * 0.5,
    })
}

/// The osculating perigee radius of the inertial state, m (∞ if unbound).
fn perigee_radius_m(r_m: &Vector3<f64>, v_mps: &Vector3<f64>, ell: &Ellipsoid) -> f64 {
    let mu = ell.gm_m3ps2;
    let energy = 0.5 * v_mps.norm_squared() - mu / r_m.norm();
    if energy >= 0.0 {
        return f64::INFINITY;
    }
    let a = -mu / (2.0 * energy);
    let e = (1.0 - r_m.cross(v_mps).norm_squared() / (mu * a))
        .max(0.0)
        .sqrt();
    a * (1.0 - e)
}

/// The Keplerian period of the inertial state, s; `None` if unbound.
fn period_s(r_m: &Vector3<f64>, v_mps: &Vector3<f64>, ell: &Ellipsoid) -> Option<f64> {
    let energy = 0.5 * v_mps.norm_squared() - ell.gm_m3ps2 / r_m.norm();
    (energy < 0.0).then(|| {
        let a = -ell.gm_m3ps2 / (2.0 * energy);
        std::f64::consts::TAU * (a * a * a / ell.gm_m3ps2).sqrt()
    })
}

/// The inertial state `x` after `t_s` of flight, as a point on the surface
/// of the rotated Earth.
fn at_surface(x: &Vector6<f64>, t_s: f64, ell: &Ellipsoid) -> ImpactPoint {
    let (s, c) = (ell.omega_radps * t_s).sin_cos();
    // ECEF = R_z(−ω t) · inertial.
    let r = Vector3::new(c * x[0] + s * x[1], -s * x[0] + c * x[1], x[2]);
    let mut geodetic = Geodetic::from_ecef(&r, ell);
    geodetic.alt_m = 0.0;
    ImpactPoint {
        geodetic,
        flight_s: t_s,
        r_ecef_m: geodetic.to_ecef(ell),
    }
}

#[cfg(test)]
mod tests {
    use super::crossing_s;
    use std::cell::Cell;

    /// Against closed-form roots: a fall under constant gravity from 100 m
    /// at 30 m/s down (root t = (−30 + √(900 + 1962)) / 9.81) and a curved
    /// one whose secant is far from its root; in few evaluations.
    #[test]
    fn the_crossing_meets_closed_form_roots_in_few_steps() {
        let g = 9.81;
        let calls = Cell::new(0);
        let fall = |t: f64| {
            calls.set(calls.get() + 1);
            100.0 - 30.0 * t - 0.5 * g * t * t
        };
        let root = (-30.0 + (900.0f64 + 2.0 * g * 100.0).sqrt()) / g;
        let t = crossing_s(fall, 100.0, 5.0, fall(5.0));
        assert!((t - root).abs() < 1e-9, "{t} against {root}");
        assert!(calls.get() <= 10, "{} evaluations", calls.get());
        let curved = |t: f64| 1.0 - t.powi(8);
        let t = crossing_s(curved, 1.0, 2.0, curved(2.0));
        assert!((t - 1.0).abs() < 1e-9, "{t}");
        // A root on the step's end is found there.
        assert_eq!(crossing_s(|t| 5.0 - t, 5.0, 5.0, 0.0), 5.0);
    }
}
