//! J2 propagation of an inertial state, and the draconic period from it.

use ascent_core::earth::Ellipsoid;
use ascent_core::gravity::acceleration_j2;
use nalgebra::{Vector3, Vector6};
use thiserror::Error;

/// RK4 step for LEO propagation, s: local error ~ (n h)^5 ≈ 2e-10 per step.
const STEP_S: f64 = 10.0;
/// The search for two node crossings spans this many Keplerian periods.
const MAX_SPAN_PERIODS: f64 = 3.0;

/// The propagation did not find two ascending-node crossings.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
#[error("no full node-to-node revolution within {MAX_SPAN_PERIODS} periods (decaying, unbound or equatorial orbit)")]
pub struct PropagationError;

fn derivative(x: &Vector6<f64>, ell: &Ellipsoid) -> Vector6<f64> {
    let r = Vector3::new(x[0], x[1], x[2]);
    let a = acceleration_j2(&r, ell);
    Vector6::new(x[3], x[4], x[5], a.x, a.y, a.z)
}

/// One classical Runge–Kutta step of the J2 two-body motion in an inertial
/// frame with Z along the rotation axis.
pub fn rk4_step(x: &Vector6<f64>, h_s: f64, ell: &Ellipsoid) -> Vector6<f64> {
    let k1 = derivative(x, ell);
    let k2 = derivative(&(x + k1 * (h_s / 2.0)), ell);
    let k3 = derivative(&(x + k2 * (h_s / 2.0)), ell);
    let k4 = derivative(&(x + k3 * h_s), ell);
    x + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h_s / 6.0)
}

/// Time of the upward zero of z inside a step, from the cubic Hermite of z
/// and vz over the step, refined by bisection.
fn crossing_in_step(x0: &Vector6<f64>, x1: &Vector6<f64>, h: f64) -> f64 {
    let z = |s: f64| {
        let (s2, s3) = (s * s, s * s * s);
        (2.0 * s3 - 3.0 * s2 + 1.0) * x0[2]
            + (s3 - 2.0 * s2 + s) * h * x0[5]
            + (-2.0 * s3 + 3.0 * s2) * x1[2]
            + (s3 - s2) * h * x1[5]
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if z(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi) * h
}

/// Draconic period: the time between two successive ascending-node
/// crossings of the J2 motion starting from (r, v), s.
pub fn draconic_period_s(
    r_m: &Vector3<f64>,
    v_mps: &Vector3<f64>,
    ell: &Ellipsoid,
) -> Result<f64, PropagationError> {
    let a_m = 1.0 / (2.0 / r_m.norm() - v_mps.norm_squared() / ell.gm_m3ps2);
    if !(a_m.is_finite() && a_m > 0.0) {
        return Err(PropagationError);
    }
    let max_span_s = MAX_SPAN_PERIODS * std::f64::consts::TAU * (a_m.powi(3) / ell.gm_m3ps2).sqrt();
    let mut x = Vector6::new(r_m.x, r_m.y, r_m.z, v_mps.x, v_mps.y, v_mps.z);
    let mut t = 0.0;
    let mut crossings = [0.0; 2];
    let mut found = 0;
    while t < max_span_s && found < 2 {
        let next = rk4_step(&x, STEP_S, ell);
        if x[2] < 0.0 && next[2] >= 0.0 {
            crossings[found] = t + crossing_in_step(&x, &next, STEP_S);
            found += 1;
        }
        x = next;
        t += STEP_S;
    }
    if found < 2 {
        return Err(PropagationError);
    }
    Ok(crossings[1] - crossings[0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::earth::WGS84;

    #[test]
    fn without_j2_the_draconic_period_is_keplerian() {
        let ell = Ellipsoid { j2: 0.0, ..WGS84 };
        let r0 = WGS84.a_m + 220e3;
        let v = (ell.gm_m3ps2 / r0).sqrt() * 1.002;
        let i = 51.6f64.to_radians();
        let r = Vector3::new(r0, 0.0, 0.0);
        let vv = Vector3::new(0.0, v * i.cos(), v * i.sin());
        let a = 1.0 / (2.0 / r0 - v * v / ell.gm_m3ps2);
        let kepler = std::f64::consts::TAU * (a.powi(3) / ell.gm_m3ps2).sqrt();
        assert!((draconic_period_s(&r, &vv, &ell).unwrap() - kepler).abs() < 1e-3);
    }

    /// Draconic period by an independent integrator written here: Störmer–
    /// Verlet with a 0.5 s step, node crossings by linear interpolation.
    fn verlet_draconic_period_s(r: Vector3<f64>, v: Vector3<f64>) -> f64 {
        let h = 0.5;
        let (mut r, mut v, mut t) = (r, v, 0.0);
        let mut a = acceleration_j2(&r, &WGS84);
        let mut crossings = Vec::new();
        while crossings.len() < 2 {
            let v_half = v + a * (h / 2.0);
            let r_next = r + v_half * h;
            a = acceleration_j2(&r_next, &WGS84);
            v = v_half + a * (h / 2.0);
            if r.z < 0.0 && r_next.z >= 0.0 {
                crossings.push(t + h * r.z / (r.z - r_next.z));
            }
            r = r_next;
            t += h;
        }
        crossings[1] - crossings[0]
    }

    #[test]
    fn j2_draconic_period_agrees_with_an_independent_integrator() {
        let r0 = WGS84.a_m + 230e3;
        let i = 51.6f64.to_radians();
        let v = (WGS84.gm_m3ps2 / r0).sqrt() * 1.003;
        let (r, vv) = (
            Vector3::new(r0, 0.0, 1e5),
            Vector3::new(-100.0, v * i.cos(), v * i.sin()),
        );
        let td = draconic_period_s(&r, &vv, &WGS84).unwrap();
        let reference = verlet_draconic_period_s(r, vv);
        assert!((td - reference).abs() < 0.01, "{td} vs {reference}");
        // J2 shortens a 51.6° LEO node-to-node period by a few seconds
        // relative to Kepler: first order, 1.5 J2 (R/a)² (3 − 4 sin² i) T.
        let a = 1.0 / (2.0 / r.norm() - vv.norm_squared() / WGS84.gm_m3ps2);
        let tk = std::f64::consts::TAU * (a.powi(3) / WGS84.gm_m3ps2).sqrt();
        assert!((td - tk).abs() < 30.0, "{td} vs Kepler {tk}");
    }
}
