//! Earth models: reference ellipsoids with their gravity and rotation constants.
//!
//! Every constant carries its source. WGS-84 is the frame of GPS broadcast
//! orbits and of Ascent's ECEF; PZ-90.11 is the frame of GLONASS broadcast
//! orbits (the two agree to a few centimetres since 2014, so Ascent applies
//! no datum shift between them; see `docs/frames.md`).

use serde::{Deserialize, Serialize};

/// Speed of light in vacuum, m/s (exact by the SI definition of the metre).
pub const SPEED_OF_LIGHT_MPS: f64 = 299_792_458.0;

/// A reference ellipsoid with the gravity and rotation constants that go with it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Ellipsoid {
    /// Short name, e.g. `"WGS-84"`.
    pub name: &'static str,
    /// Semi-major axis, m.
    pub a_m: f64,
    /// Flattening f = (a − b) / a.
    pub flattening: f64,
    /// Gravitational parameter GM (atmosphere included), m³/s².
    pub gm_m3ps2: f64,
    /// Mean angular velocity of the Earth's rotation, rad/s.
    pub omega_radps: f64,
    /// Second zonal harmonic J2 (unnormalised, = −C20).
    pub j2: f64,
}

/// WGS-84, from NIMA TR8350.2 3rd ed. (2000), tables 3.1 and 3.3; J2 from
/// the EGM96 C̄20 = −0.484166774985e-3 un-normalised (×√5).
pub const WGS84: Ellipsoid = Ellipsoid {
    name: "WGS-84",
    a_m: 6_378_137.0,
    flattening: 1.0 / 298.257_223_563,
    gm_m3ps2: 3.986_004_418e14,
    omega_radps: 7.292_115e-5,
    j2: 1.082_629_989_05e-3,
};

/// PZ-90.11, from the GLONASS ICD (edition 5.1, 2008, table 3.2 with the
/// PZ-90.11 values of "Parametry Zemli 1990", 2014): a, 1/f, GM, ω and J2⁰.
pub const PZ90_11: Ellipsoid = Ellipsoid {
    name: "PZ-90.11",
    a_m: 6_378_136.0,
    flattening: 1.0 / 298.257_84,
    gm_m3ps2: 3.986_004_418e14,
    omega_radps: 7.292_115e-5,
    j2: 1.082_625_75e-3,
};

impl Ellipsoid {
    /// Semi-minor axis b = a (1 − f), m.
    pub fn b_m(&self) -> f64 {
        self.a_m * (1.0 - self.flattening)
    }

    /// First eccentricity squared e² = f (2 − f).
    pub fn e2(&self) -> f64 {
        self.flattening * (2.0 - self.flattening)
    }

    /// Radius of curvature in the prime vertical N(φ) = a / √(1 − e² sin²φ), m.
    pub fn prime_vertical_radius_m(&self, lat_rad: f64) -> f64 {
        let s = lat_rad.sin();
        self.a_m / (1.0 - self.e2() * s * s).sqrt()
    }

    /// Earth's angular velocity vector in ECEF, rad/s (rotation about +Z).
    pub fn omega_ecef_radps(&self) -> nalgebra::Vector3<f64> {
        nalgebra::Vector3::new(0.0, 0.0, self.omega_radps)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wgs84_derived_constants_match_tr8350() {
        // TR8350.2 table 3.3: b = 6356752.3142 m, e² = 6.69437999014e-3.
        assert!((WGS84.b_m() - 6_356_752.314_2).abs() < 1e-4);
        assert!((WGS84.e2() - 6.694_379_990_14e-3).abs() < 1e-14);
    }

    #[test]
    fn pz90_semi_minor_axis() {
        // a(1 − f) with the PZ-90.11 values: 6356751.3618 m.
        assert!((PZ90_11.b_m() - 6_356_751.361_8).abs() < 1e-3);
    }
}
