//! The first orbit of the paper's table 6: H_min, H_max, period and
//! inclination from the state vector at engine cutoff.
//!
//! Definitions (also in docs/orbit.md):
//! - H_min, H_max: heights of the osculating perigee and apogee above the
//!   WGS-84 ellipsoid, measured along the radius at the apsis's geocentric
//!   latitude (sin φ = sin i sin ω, and −sin i sin ω at apogee).
//! - Period: the draconic period, node to node, of the state propagated
//!   with J2 (what launch ballistics report), and the osculating Keplerian
//!   period 2π√(a³/μ) beside it. An orbit within 0.1° of the equator has
//!   no usable node: its period is the osculating one.
//! - Inclination: of the osculating plane to the equator of date.

use crate::elements::{Elements, ElementsError};
use crate::propagate::{draconic_period_s, PropagationError};
use ascent_core::earth::Ellipsoid;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The first orbit's parameters, in the units of table 6.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FirstOrbit {
    /// Perigee height above the ellipsoid, km.
    pub hmin_km: f64,
    /// Apogee height above the ellipsoid, km.
    pub hmax_km: f64,
    /// Draconic period (J2), min.
    pub period_min: f64,
    /// Osculating Keplerian period, min.
    pub period_osc_min: f64,
    /// Inclination, deg.
    pub incl_deg: f64,
}

/// Why no first orbit could be given.
#[derive(Debug, Error, Clone, Copy, PartialEq)]
pub enum OrbitError {
    /// The state is not a closed orbit.
    #[error(transparent)]
    Elements(#[from] ElementsError),
    /// The propagation for the draconic period failed.
    #[error(transparent)]
    Propagation(#[from] PropagationError),
}

/// Seconds per minute.
const S_PER_MIN: f64 = 60.0;
/// Below this inclination (0.1°) the node, and so the draconic period, is
/// not defined well enough; the osculating period is given instead.
const MIN_INCL_FOR_NODES_RAD: f64 = 0.1 * std::f64::consts::PI / 180.0;

impl FirstOrbit {
    /// The first orbit of an Earth-fixed state (ECEF, Earth-relative velocity).
    pub fn from_ecef(
        r_ecef_m: &Vector3<f64>,
        v_ecef_mps: &Vector3<f64>,
        ell: &Ellipsoid,
    ) -> Result<Self, OrbitError> {
        // The inertial frame coinciding with ECEF at this instant.
        let v_inertial = v_ecef_mps + ell.omega_ecef_radps().cross(r_ecef_m);
        Self::from_inertial(r_ecef_m, &v_inertial, ell)
    }

    /// The first orbit of a state in an inertial frame whose Z is the
    /// Earth's rotation axis.
    pub fn from_inertial(
        r_m: &Vector3<f64>,
        v_mps: &Vector3<f64>,
        ell: &Ellipsoid,
    ) -> Result<Self, OrbitError> {
        let el = Elements::from_state(r_m, v_mps, ell.gm_m3ps2)?;
        let sin_lat_perigee = el.incl_rad.sin() * el.argp_rad.sin();
        let height_km =
            |radius_m: f64, sin_lat: f64| (radius_m - ellipsoid_radius_m(ell, sin_lat)) / 1e3;
        let period_osc_s = el.period_s(ell.gm_m3ps2);
        let equatorial = el.incl_rad.sin().abs() < MIN_INCL_FOR_NODES_RAD.sin();
        let period_s = if equatorial {
            period_osc_s
        } else {
            draconic_period_s(r_m, v_mps, ell)?
        };
        Ok(Self {
            hmin_km: height_km(el.perigee_radius_m(), sin_lat_perigee),
            hmax_km: height_km(el.apogee_radius_m(), -sin_lat_perigee),
            period_min: period_s / S_PER_MIN,
            period_osc_min: period_osc_s / S_PER_MIN,
            incl_deg: el.incl_rad.to_degrees(),
        })
    }

    /// The parameters as a vector (hmin, hmax, period, period_osc, incl).
    pub fn to_array(&self) -> [f64; 5] {
        [
            self.hmin_km,
            self.hmax_km,
            self.period_min,
            self.period_osc_min,
            self.incl_deg,
        ]
    }

    /// Parameters from a vector in the order of [`Self::to_array`].
    pub fn from_array(a: [f64; 5]) -> Self {
        Self {
            hmin_km: a[0],
            hmax_km: a[1],
            period_min: a[2],
            period_osc_min: a[3],
            incl_deg: a[4],
        }
    }

    /// Element-wise difference `self − reference` (table 6's "error").
    pub fn minus(&self, reference: &Self) -> Self {
        let (a, b) = (self.to_array(), reference.to_array());
        Self::from_array(std::array::from_fn(|k| a[k] - b[k]))
    }
}

/// Geocentric radius of the ellipsoid at geocentric latitude φ (given sin φ).
fn ellipsoid_radius_m(ell: &Ellipsoid, sin_lat: f64) -> f64 {
    let (a, b) = (ell.a_m, ell.b_m());
    let cos2 = 1.0 - sin_lat * sin_lat;
    a * b / (b * b * cos2 + a * a * sin_lat * sin_lat).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::earth::WGS84;

    #[test]
    fn circular_equatorial_orbit_by_hand() {
        // 200 km circular, equatorial: H_min = H_max = 200 km, T ≈ 88.4 min.
        let r0 = WGS84.a_m + 200e3;
        let v = (WGS84.gm_m3ps2 / r0).sqrt();
        let o = FirstOrbit::from_inertial(
            &Vector3::new(r0, 0.0, 0.0),
            &Vector3::new(0.0, v, 0.0),
            &WGS84,
        )
        .unwrap();
        assert!(
            (o.hmin_km - 200.0).abs() < 1e-6 && (o.hmax_km - 200.0).abs() < 1e-6,
            "{o:?}"
        );
        let t_kepler_min = std::f64::consts::TAU * (r0.powi(3) / WGS84.gm_m3ps2).sqrt() / 60.0;
        assert!((o.period_osc_min - t_kepler_min).abs() < 1e-9);
        assert!(o.incl_deg.abs() < 1e-9);
    }

    #[test]
    fn polar_radius_used_over_the_pole() {
        // Perigee over the north pole of a polar orbit: height above b, not a.
        let rp = WGS84.b_m() + 250e3;
        let ra = WGS84.b_m() + 400e3;
        let a = (rp + ra) / 2.0;
        let vp = (WGS84.gm_m3ps2 * (2.0 / rp - 1.0 / a)).sqrt();
        let o = FirstOrbit::from_inertial(
            &Vector3::new(0.0, 0.0, rp),
            &Vector3::new(0.0, -vp, 0.0),
            &WGS84,
        )
        .unwrap();
        assert!((o.hmin_km - 250.0).abs() < 1e-6, "{o:?}");
        assert!((o.incl_deg - 90.0).abs() < 1e-9);
    }
}
