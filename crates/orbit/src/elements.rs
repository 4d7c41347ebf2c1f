//! Osculating Keplerian elements of an inertial state.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Osculating two-body elements.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Elements {
    /// Semi-major axis, m.
    pub a_m: f64,
    /// Eccentricity.
    pub e: f64,
    /// Inclination to the equator, rad.
    pub incl_rad: f64,
    /// Right ascension of the ascending node, rad (in the inertial frame used).
    pub raan_rad: f64,
    /// Argument of perigee, rad.
    pub argp_rad: f64,
    /// True anomaly, rad.
    pub true_anomaly_rad: f64,
}

/// A state that has no closed orbit.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
pub enum ElementsError {
    /// Specific energy ≥ 0: parabolic or hyperbolic.
    #[error("the state is not on a closed orbit (energy {energy_j_per_kg:.1} J/kg ≥ 0)")]
    NotBound {
        /// Specific orbital energy, J/kg.
        energy_j_per_kg: f64,
    },
    /// Zero position or angular momentum.
    #[error("degenerate state (zero radius or rectilinear motion)")]
    Degenerate,
}

impl Elements {
    /// Elements of an inertial state for gravitational parameter `mu_m3ps2`
    /// (Vallado, "Fundamentals of Astrodynamics", 4th ed., algorithm 9).
    pub fn from_state(
        r_m: &Vector3<f64>,
        v_mps: &Vector3<f64>,
        mu_m3ps2: f64,
    ) -> Result<Self, ElementsError> {
        let r = r_m.norm();
        let h = r_m.cross(v_mps);
        if r == 0.0 || h.norm() == 0.0 || !r.is_finite() {
            return Err(ElementsError::Degenerate);
        }
        let energy = v_mps.norm_squared() / 2.0 - mu_m3ps2 / r;
        if energy >= 0.0 || !energy.is_finite() {
            return Err(ElementsError::NotBound {
                energy_j_per_kg: energy,
            });
        }
        let e_vec = v_mps.cross(&h) / mu_m3ps2 - r_m / r;
        let node = Vector3::z().cross(&h);
        let incl = (h.z / h.norm()).clamp(-1.0, 1.0).acos();
        let raan = node.y.atan2(node.x).rem_euclid(std::f64::consts::TAU);
        let (argp, nu) = perigee_angles(r_m, &h, &node, &e_vec);
        Ok(Self {
            a_m: -mu_m3ps2 / (2.0 * energy),
            e: e_vec.norm(),
            incl_rad: incl,
            raan_rad: raan,
            argp_rad: argp,
            true_anomaly_rad: nu,
        })
    }

    /// Perigee radius a (1 − e), m.
    pub fn perigee_radius_m(&self) -> f64 {
        self.a_m * (1.0 - self.e)
    }

    /// Apogee radius a (1 + e), m.
    pub fn apogee_radius_m(&self) -> f64 {
        self.a_m * (1.0 + self.e)
    }

    /// Keplerian period 2π √(a³/μ), s.
    pub fn period_s(&self, mu_m3ps2: f64) -> f64 {
        std::f64::consts::TAU * (self.a_m.powi(3) / mu_m3ps2).sqrt()
    }
}

/// Argument of perigee and true anomaly, both measured in the orbit plane
/// from the node (argument of latitude less the true anomaly), so that they
/// stay defined for near-circular orbits.
fn perigee_angles(
    r: &Vector3<f64>,
    h: &Vector3<f64>,
    node: &Vector3<f64>,
    e_vec: &Vector3<f64>,
) -> (f64, f64) {
    let h_hat = h.normalize();
    // Node direction; for an equatorial orbit take the X axis.
    let n_hat = if node.norm() > 1e-12 * h.norm() {
        node.normalize()
    } else {
        Vector3::x()
    };
    let m_hat = h_hat.cross(&n_hat);
    let angle_of = |v: &Vector3<f64>| {
        v.dot(&m_hat)
            .atan2(v.dot(&n_hat))
            .rem_euclid(std::f64::consts::TAU)
    };
    let u = angle_of(r);
    let argp = if e_vec.norm() > 0.0 {
        angle_of(e_vec)
    } else {
        0.0
    };
    (argp, (u - argp).rem_euclid(std::f64::consts::TAU))
}

#[cfg(test)]
mod tests {
    use super::*;
    const MU: f64 = 3.986_004_418e14;

    #[test]
    fn vallado_example_2_5() {
        // Vallado 4th ed., example 2-5: r = (6524.834, 6862.875, 6448.296) km,
        // v = (4.901327, 5.533756, −1.976341) km/s → a = 36127.343 km,
        // e = 0.832853, i = 87.870°, Ω = 227.89°, ω = 53.38°, ν = 92.335°.
        let r = Vector3::new(6524.834e3, 6862.875e3, 6448.296e3);
        let v = Vector3::new(4.901327e3, 5.533756e3, -1.976341e3);
        let el = Elements::from_state(&r, &v, 3.986_004_418e14).unwrap();
        assert!((el.a_m / 1e3 - 36_127.343).abs() < 0.5, "{el:?}");
        assert!((el.e - 0.832_853).abs() < 1e-5);
        assert!((el.incl_rad.to_degrees() - 87.870).abs() < 1e-3);
        assert!((el.raan_rad.to_degrees() - 227.89).abs() < 1e-2);
        assert!((el.argp_rad.to_degrees() - 53.38).abs() < 1e-2);
        assert!((el.true_anomaly_rad.to_degrees() - 92.335).abs() < 1e-2);
    }

    #[test]
    fn circular_orbit_by_hand() {
        let r0 = 6_778_137.0;
        let v = (MU / r0).sqrt();
        let i = 51.6f64.to_radians();
        let el = Elements::from_state(
            &Vector3::new(r0, 0.0, 0.0),
            &Vector3::new(0.0, v * i.cos(), v * i.sin()),
            MU,
        )
        .unwrap();
        assert!((el.a_m - r0).abs() < 1e-6 && el.e < 1e-12);
        assert!((el.incl_rad - i).abs() < 1e-12);
        assert!(
            (el.period_s(MU) - 2.0 * std::f64::consts::PI * (r0.powi(3) / MU).sqrt()).abs() < 1e-9
        );
    }

    #[test]
    fn escape_is_an_error() {
        let r = Vector3::new(7e6, 0.0, 0.0);
        assert!(Elements::from_state(&r, &Vector3::new(0.0, 11e3, 0.0), MU).is_err());
        assert!(Elements::from_state(&r, &Vector3::new(1.0, 0.0, 0.0), MU).is_err());
    }
}
