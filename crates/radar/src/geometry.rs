//! Slant range, azimuth and elevation of a vector in the station frame SKIP
//! (paper eq. 7), with their gradients, and the range-rate of a moving
//! vehicle.
//!
//! For q = (x, y, z) in SKIP (X north, Y up, Z east): D = |q|,
//! A = atan2(z, x) from north towards east in [0, 2π), γ = asin(y / D).

use nalgebra::{Matrix3, RowVector3, Vector3};
use std::f64::consts::{PI, TAU};

/// Range, azimuth and elevation of one line of sight.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeAzEl {
    /// Slant range D, m.
    pub range_m: f64,
    /// Azimuth A, rad, from north towards east, in [0, 2π).
    pub az_rad: f64,
    /// Elevation γ, rad, above the tangent plane, in [−π/2, π/2].
    pub el_rad: f64,
}

/// The range-rate of a vehicle at `los_m` from a station fixed in the
/// same Earth-fixed axes, moving at `v_mps` in them: d|los|/dt, m/s
/// (positive receding), with its partials with respect to `los_m` and
/// `v_mps`; `None` at zero range.
pub fn range_rate(
    los_m: &Vector3<f64>,
    v_mps: &Vector3<f64>,
) -> Option<(f64, RowVector3<f64>, RowVector3<f64>)> {
    let range_m = los_m.norm();
    if !(range_m > 0.0 && range_m.is_finite()) {
        return None;
    }
    let u = los_m / range_m;
    let rate_mps = u.dot(v_mps);
    // d(u·v)/d(los) = (v − (u·v) u)ᵀ / |los|; d/dv = uᵀ.
    let d_los = (v_mps - u * rate_mps).transpose() / range_m;
    Some((rate_mps, d_los, u.transpose()))
}

/// Range, azimuth and elevation of `q_skip_m`, or `None` when the range is
/// zero or the vector lies on the vertical (azimuth undefined).
pub fn range_az_el(q_skip_m: &Vector3<f64>) -> Option<RangeAzEl> {
    let range_m = q_skip_m.norm();
    let horizontal_m = q_skip_m.x.hypot(q_skip_m.z);
    if !(range_m > 0.0 && horizontal_m > 0.0 && range_m.is_finite()) {
        return None;
    }
    Some(RangeAzEl {
        range_m,
        az_rad: wrap_two_pi(q_skip_m.z.atan2(q_skip_m.x)),
        el_rad: q_skip_m.y.atan2(horizontal_m),
    })
}

/// Rows: ∂D/∂q, ∂A/∂q, ∂γ/∂q at `q_skip_m` (same preconditions as
/// [`range_az_el`]; the azimuth row grows as 1/horizontal distance near zenith).
pub fn gradients(q_skip_m: &Vector3<f64>) -> Matrix3<f64> {
    let (x, y, z) = (q_skip_m.x, q_skip_m.y, q_skip_m.z);
    let d2 = q_skip_m.norm_squared();
    let d = d2.sqrt();
    let h2 = x * x + z * z;
    let h = h2.sqrt();
    Matrix3::new(
        x / d,
        y / d,
        z / d,
        -z / h2,
        0.0,
        x / h2,
        -x * y / (d2 * h),
        h / d2,
        -z * y / (d2 * h),
    )
}

/// An angle wrapped to [0, 2π).
pub fn wrap_two_pi(angle_rad: f64) -> f64 {
    let a = angle_rad.rem_euclid(TAU);
    // rem_euclid can round up to exactly 2π for tiny negative inputs.
    if a >= TAU {
        0.0
    } else {
        a
    }
}

/// An angle difference wrapped to (−π, π].
pub fn wrap_pi(angle_rad: f64) -> f64 {
    let a = wrap_two_pi(angle_rad);
    if a > PI {
        a - TAU
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cardinal_directions_by_hand() {
        let north = range_az_el(&Vector3::new(1000.0, 0.0, 0.0)).unwrap();
        assert_eq!(
            (north.range_m, north.az_rad, north.el_rad),
            (1000.0, 0.0, 0.0)
        );
        let east = range_az_el(&Vector3::new(0.0, 0.0, 5.0)).unwrap();
        assert!((east.az_rad - PI / 2.0).abs() < 1e-15);
        let west_up = range_az_el(&Vector3::new(0.0, 1.0, -1.0)).unwrap();
        assert!((west_up.az_rad - 1.5 * PI).abs() < 1e-15);
        assert!((west_up.el_rad - PI / 4.0).abs() < 1e-15);
        assert!((west_up.range_m - 2f64.sqrt()).abs() < 1e-15);
        // Just west of north: azimuth just below 2π, never negative.
        let nnw = range_az_el(&Vector3::new(1.0, 0.0, -1e-9)).unwrap();
        assert!(nnw.az_rad > TAU - 1e-8 && nnw.az_rad < TAU);
        assert!(range_az_el(&Vector3::new(0.0, 3.0, 0.0)).is_none());
        assert!(range_az_el(&Vector3::zeros()).is_none());
    }

    #[test]
    fn range_rate_by_hand() {
        // Receding along the line of sight, crossing it, approaching at 60°.
        let los = Vector3::new(3.0e5, 4.0e5, 0.0);
        let u = los / 5.0e5;
        let (radial, d_los, d_v) = range_rate(&los, &(u * 7000.0)).unwrap();
        assert!((radial - 7000.0).abs() < 1e-9);
        assert!(d_los.norm() < 1e-15 && (d_v - u.transpose()).norm() < 1e-15);
        let across = Vector3::new(-4.0, 3.0, 0.0) * 1000.0;
        let (rate, d_los, _) = range_rate(&los, &across).unwrap();
        assert!(rate.abs() < 1e-9);
        // Crossing at 5 km/s at 500 km: the rate grows as v²/ρ per metre along.
        assert!((d_los * u).norm() < 1e-12 && (d_los.norm() - 5000.0 / 5.0e5).abs() < 1e-12);
        let (closing, _, _) = range_rate(&los, &(-u * 7000.0 * 0.5 + across)).unwrap();
        assert!((closing + 3500.0).abs() < 1e-9);
        assert!(range_rate(&Vector3::zeros(), &u).is_none());
    }

    #[test]
    fn wraps() {
        assert_eq!(wrap_two_pi(-1e-300), 0.0);
        assert!((wrap_two_pi(-0.5) - (TAU - 0.5)).abs() < 1e-15);
        assert_eq!(wrap_pi(PI), PI);
        assert!((wrap_pi(-PI) - PI).abs() < 1e-15);
        assert!((wrap_pi(TAU - 0.1) + 0.1).abs() < 1e-15);
        assert!((wrap_pi(0.1 - TAU) - 0.1).abs() < 1e-15);
    }
}
