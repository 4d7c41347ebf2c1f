//! Targeting: the guidance parameters that put the nominal flight on the
//! target orbit, by Newton iteration on the simulated flight.
//!
//! Unknowns: pitch at strap-on separation, the linear-tangent rate and the
//! launch azimuth. Conditions at cutoff: height above the ellipsoid, flight
//! path angle zero (cutoff at perigee), inclination. Cutoff itself comes when
//! the semi-major axis reaches that of the target orbit, so perigee and
//! apogee heights follow.

use crate::ascent::{Ascent, AscentError, Flight};
use ascent_core::earth::WGS84;
use ascent_core::geodetic::Geodetic;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The orbit the nominal flight aims at.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetOrbit {
    /// Perigee height, km (cutoff happens there).
    pub perigee_km: f64,
    /// Apogee height, km.
    pub apogee_km: f64,
    /// Inclination, deg.
    pub incl_deg: f64,
}

impl Default for TargetOrbit {
    fn default() -> Self {
        Self {
            perigee_km: 200.0,
            apogee_km: 240.0,
            incl_deg: 51.6,
        }
    }
}

impl TargetOrbit {
    /// Semi-major axis over an equatorial-radius Earth, m: the first guess
    /// of the cutoff energy.
    pub fn semi_major_axis_m(&self) -> f64 {
        WGS84.a_m + 0.5 * (self.perigee_km + self.apogee_km) * 1e3
    }
}

/// Targeting failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TargetingError {
    /// A trial flight failed.
    #[error("trial flight failed: {0}")]
    Flight(#[from] AscentError),
    /// Newton did not converge.
    #[error("targeting did not converge (residual {0:.3e})")]
    NoConvergence(f64),
}

/// Newton iterations at most.
const MAX_ITERATIONS: usize = 25;
/// Converged when height is within 1 m, path angle and inclination 1e-5°.
const TOLERANCE: [f64; 3] = [1.0, 1e-5, 1e-5];
/// Finite-difference steps: pitch (deg), tangent rate (1/s), azimuth (deg).
const STEPS: [f64; 3] = [1e-3, 1e-7, 1e-3];

/// Step halvings tried before giving up.
const MAX_HALVINGS: usize = 12;

/// Residual size in units of the tolerances.
fn weighted(f: &Vector3<f64>) -> f64 {
    (0..3).map(|k| (f[k] / TOLERANCE[k]).powi(2)).sum()
}

/// Residuals at cutoff: height error (m), flight path angle (deg), inclination error (deg).
fn residuals(flight: &Flight, target: &TargetOrbit) -> Vector3<f64> {
    let (r, v) = flight.cutoff_inertial;
    let h_m = Geodetic::altitude_m(&r, &WGS84);
    let gamma_deg = (r.dot(&v) / (r.norm() * v.norm())).asin().to_degrees();
    let incl_deg = (r.cross(&v).z / r.cross(&v).norm()).acos().to_degrees();
    Vector3::new(
        h_m - target.perigee_km * 1e3,
        gamma_deg,
        incl_deg - target.incl_deg,
    )
}

fn with_params(base: &Ascent, p: &Vector3<f64>) -> Ascent {
    let mut a = *base;
    a.guidance.pitch_at_staging_deg = p[0];
    a.guidance.tangent_rate_per_s = p[1];
    a.guidance.azimuth_deg = p[2];
    a
}

/// Outer passes that refine the cutoff energy for the ellipsoid radius at
/// the cutoff latitude (it changes by metres after the first).
const ENERGY_PASSES: usize = 3;

/// Solves the guidance of `base` for `target`; returns the targeted ascent.
///
/// Heights are above the ellipsoid, so the cutoff semi-major axis is
/// R(φ_c) + (H_p + H_a)/2 with R the ellipsoid radius at the cutoff's
/// geocentric latitude (the apogee lies at −φ_c, where R is the same).
pub fn target(base: &Ascent, target: &TargetOrbit) -> Result<Ascent, TargetingError> {
    let mut a = *base;
    a.cutoff_semi_major_axis_m = target.semi_major_axis_m();
    for _ in 0..ENERGY_PASSES {
        a = solve_guidance(&a, target)?;
        let (r, _) = a.fly()?.cutoff_inertial;
        let sin_lat = r.z / r.norm();
        let (ae, be) = (WGS84.a_m, WGS84.b_m());
        let radius_m =
            ae * be / (be * be * (1.0 - sin_lat * sin_lat) + ae * ae * sin_lat * sin_lat).sqrt();
        a.cutoff_semi_major_axis_m = radius_m + 0.5 * (target.perigee_km + target.apogee_km) * 1e3;
    }
    solve_guidance(&a, target)
}

/// Newton on the guidance parameters for a fixed cutoff energy.
fn solve_guidance(base: &Ascent, target: &TargetOrbit) -> Result<Ascent, TargetingError> {
    let a = *base;
    let g = a.guidance;
    let mut p = Vector3::new(g.pitch_at_staging_deg, g.tangent_rate_per_s, g.azimuth_deg);
    let mut f = residuals(&with_params(&a, &p).fly()?, target);
    for _ in 0..MAX_ITERATIONS {
        if (0..3).all(|k| f[k].abs() < TOLERANCE[k]) {
            return Ok(with_params(&a, &p));
        }
        let mut jac = Matrix3::zeros();
        for k in 0..3 {
            let mut dp = Vector3::zeros();
            dp[k] = STEPS[k];
            let fp = residuals(&with_params(&a, &(p + dp)).fly()?, target);
            jac.set_column(k, &((fp - f) / STEPS[k]));
        }
        let step = jac
            .lu()
            .solve(&(-f))
            .ok_or(TargetingError::NoConvergence(f.norm()))?;
        // Damp large steps (at most 5° of pitch or azimuth at once), and
        // halve a step whose trial flight fails or does not improve.
        let mut scale = (5.0 / step[0].abs().max(step[2].abs()).max(1e-12)).min(1.0);
        let mut accepted = None;
        for _ in 0..MAX_HALVINGS {
            let trial = p + step * scale;
            if let Ok(flight) = with_params(&a, &trial).fly() {
                let ft = residuals(&flight, target);
                if weighted(&ft) < weighted(&f) {
                    accepted = Some((trial, ft));
                    break;
                }
            }
            scale /= 2.0;
        }
        let (trial, ft) = accepted.ok_or(TargetingError::NoConvergence(f.norm()))?;
        p = trial;
        f = ft;
    }
    Err(TargetingError::NoConvergence(f.norm()))
}
