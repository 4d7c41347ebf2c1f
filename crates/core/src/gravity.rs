//! Gravity of the Earth: point mass plus the J2 zonal term, and the gravity
//! gradient G = ∂g/∂r the variational equation needs (paper eq. 6).

use crate::earth::Ellipsoid;
use nalgebra::{Matrix3, Vector3};

/// Gravitational acceleration at an ECEF (or any Earth-centred, Z-polar)
/// position: −μ r/|r|³ plus J2 (Vallado, "Fundamentals of Astrodynamics",
/// 4th ed., eq. 8-30), m/s².
pub fn acceleration_j2(r_m: &Vector3<f64>, ell: &Ellipsoid) -> Vector3<f64> {
    let r2 = r_m.norm_squared();
    let r = r2.sqrt();
    let mu_r3 = ell.gm_m3ps2 / (r2 * r);
    let k = 1.5 * ell.j2 * (ell.a_m * ell.a_m) / r2;
    let z2_r2 = r_m.z * r_m.z / r2;
    let lateral = 1.0 - k * (5.0 * z2_r2 - 1.0);
    let polar = 1.0 - k * (5.0 * z2_r2 - 3.0);
    -mu_r3 * Vector3::new(r_m.x * lateral, r_m.y * lateral, r_m.z * polar)
}

/// Gradient of the point-mass gravity, ∂g/∂r = μ/|r|³ (3 r̂ r̂ᵀ − I), 1/s².
/// J2 changes it by 0.1–0.6 % ([`gradient_j2`]).
pub fn gradient_point_mass(r_m: &Vector3<f64>, ell: &Ellipsoid) -> Matrix3<f64> {
    let r = r_m.norm();
    let u = r_m / r;
    ell.gm_m3ps2 / (r * r * r) * (3.0 * u * u.transpose() - Matrix3::identity())
}

/// Gradient of the point-mass plus J2 gravity of [`acceleration_j2`],
/// ∂g/∂r = ∂²U/∂r², 1/s². With c = μ J2 a²/2 the J2 potential is
/// U₂ = −c (3z²/r⁵ − 1/r³), whose Hessian is written out term by term.
/// Over a coast of several minutes, a deviation of kilometres is moved by
/// the J2 part of the gradient by decimetres.
pub fn gradient_j2(r_m: &Vector3<f64>, ell: &Ellipsoid) -> Matrix3<f64> {
    let r2 = r_m.norm_squared();
    let r = r2.sqrt();
    let (r5, r7) = (r2 * r2 * r, r2 * r2 * r2 * r);
    let r9 = r7 * r2;
    let c = 0.5 * ell.gm_m3ps2 * ell.j2 * ell.a_m * ell.a_m;
    let z = r_m.z;
    let ez = Vector3::z();
    let rrt = r_m * r_m.transpose();
    let cross = ez * r_m.transpose() + r_m * ez.transpose();
    let hessian_j2 = ez * ez.transpose() * (6.0 / r5) - cross * (30.0 * z / r7)
        + Matrix3::identity() * (3.0 / r5 - 15.0 * z * z / r7)
        + rrt * (105.0 * z * z / r9 - 15.0 / r7);
    gradient_point_mass(r_m, ell) - hessian_j2 * c
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::WGS84;

    /// The J2 potential U = μ/r [1 − J2 (a/r)² (3 sin²φ − 1)/2], written
    /// independently of the acceleration under test.
    fn potential(r: &Vector3<f64>) -> f64 {
        let rn = r.norm();
        let s2 = (r.z / rn).powi(2);
        WGS84.gm_m3ps2 / rn * (1.0 - WGS84.j2 * (WGS84.a_m / rn).powi(2) * (3.0 * s2 - 1.0) / 2.0)
    }

    #[test]
    fn acceleration_is_the_gradient_of_the_potential() {
        for r in [
            Vector3::new(6.6e6, 1.0e6, 2.0e6),
            Vector3::new(1e5, -2e5, 6.5e6),
            Vector3::new(2.6e7, 0.0, 0.0),
        ] {
            let h = 1.0;
            let fd = Vector3::from_fn(|i, _| {
                let mut d = Vector3::zeros();
                d[i] = h;
                (potential(&(r + d)) - potential(&(r - d))) / (2.0 * h)
            });
            let a = acceleration_j2(&r, &WGS84);
            assert!((a - fd).norm() < 1e-7 * a.norm(), "{a} vs {fd}");
        }
    }

    #[test]
    fn surface_gravity_at_the_equator_is_published_value() {
        // Gravitational (no centrifugal) acceleration on the equator:
        // normal gravity 9.7803253 m/s² (TR8350.2) + ω²a = 9.8142 m/s².
        let g = acceleration_j2(&Vector3::new(WGS84.a_m, 0.0, 0.0), &WGS84).norm();
        let centrifugal = WGS84.omega_radps.powi(2) * WGS84.a_m;
        assert!((g - centrifugal - 9.780_325_3).abs() < 2e-4, "{g}");
    }

    #[test]
    fn j2_gradient_matches_finite_differences_of_the_j2_acceleration() {
        for r in [
            Vector3::new(5.0e6, 3.0e6, 2.5e6),
            Vector3::new(1e5, -2e5, 6.5e6),
            Vector3::new(6.4e6, 0.0, 1.0e3),
        ] {
            let g = gradient_j2(&r, &WGS84);
            let j2_part = g - gradient_point_mass(&r, &WGS84);
            for j in 0..3 {
                let mut d = Vector3::zeros();
                d[j] = 10.0;
                let col =
                    (acceleration_j2(&(r + d), &WGS84) - acceleration_j2(&(r - d), &WGS84)) / 20.0;
                // The J2 part is 1e-3 of the whole: it must be right to 1e-4 of itself.
                assert!(
                    (col - g.column(j)).norm() < 1e-4 * j2_part.norm(),
                    "{r} column {j}"
                );
            }
            let share = j2_part.norm() / g.norm();
            // J2 times a factor of order 1 to 6 (depending on latitude).
            assert!(share > 5e-4 && share < 1e-2, "J2 share {share}");
            assert!(
                (g - g.transpose()).norm() < 1e-12 * g.norm(),
                "a Hessian is symmetric"
            );
        }
    }

    #[test]
    fn gradient_matches_finite_differences_of_point_mass() {
        let r = Vector3::new(5.0e6, 3.0e6, 2.5e6);
        let point = |r: &Vector3<f64>| -WGS84.gm_m3ps2 * r / r.norm().powi(3);
        let g = gradient_point_mass(&r, &WGS84);
        for j in 0..3 {
            let mut d = Vector3::zeros();
            d[j] = 10.0;
            let col = (point(&(r + d)) - point(&(r - d))) / 20.0;
            assert!((col - g.column(j)).norm() < 1e-9 * g.norm(), "column {j}");
        }
    }
}
