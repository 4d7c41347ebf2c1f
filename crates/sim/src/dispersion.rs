//! Dispersions of a real flight: the truth is the nominal model with its
//! parameters drawn around their nominal values, so the deviations are
//! physical rather than an assumed shape.

use crate::ascent::{Ascent, SteeringOffsets};
use crate::vehicle::Stage;
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// 1σ of each dispersed parameter. Relative σ are fractions (0.01 = 1 %).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dispersion {
    /// Thrust of each stage, relative.
    pub thrust_rel: f64,
    /// Specific impulse of each stage, relative.
    pub isp_rel: f64,
    /// Propellant load of each stage, relative.
    pub propellant_rel: f64,
    /// Dry mass of each stage and the fairing, relative.
    pub dry_mass_rel: f64,
    /// Payload mass, kg.
    pub payload_kg: f64,
    /// Drag coefficient, relative.
    pub drag_cd_rel: f64,
    /// Constant pitch error of the steering, deg.
    pub pitch_deg: f64,
    /// Constant yaw (out-of-plane) error of the steering, deg.
    pub yaw_deg: f64,
}

impl Default for Dispersion {
    /// Typical 1σ of a flight-proven launcher: about 1 % thrust, 0.3 % Isp,
    /// 0.3 % loads, a few tenths of a degree of steering.
    fn default() -> Self {
        Self {
            thrust_rel: 0.01,
            isp_rel: 0.003,
            propellant_rel: 0.003,
            dry_mass_rel: 0.01,
            payload_kg: 30.0,
            drag_cd_rel: 0.1,
            pitch_deg: 0.2,
            yaw_deg: 0.15,
        }
    }
}

impl Dispersion {
    /// Whether every σ is finite and non-negative.
    pub fn is_valid(&self) -> bool {
        let s = [
            self.thrust_rel,
            self.isp_rel,
            self.propellant_rel,
            self.dry_mass_rel,
            self.payload_kg,
            self.drag_cd_rel,
            self.pitch_deg,
            self.yaw_deg,
        ];
        s.iter().all(|v| v.is_finite() && *v >= 0.0)
    }

    /// The truth: `nominal` with every parameter drawn from its σ. The
    /// steering law and cutoff rule stay those of the nominal (the
    /// guidance does not know the dispersions).
    pub fn apply(&self, nominal: &Ascent, rng: &mut impl Rng) -> Ascent {
        let mut a = *nominal;
        let mut draw = |sigma: f64| Normal::new(0.0, sigma).map_or(0.0, |n| n.sample(rng));
        for stage in [
            &mut a.vehicle.boosters,
            &mut a.vehicle.core,
            &mut a.vehicle.upper,
        ] {
            disperse_stage(stage, self, &mut draw);
        }
        a.vehicle.fairing_kg *= 1.0 + draw(self.dry_mass_rel);
        a.vehicle.payload_kg += draw(self.payload_kg);
        a.vehicle.drag_cd *= (1.0 + draw(self.drag_cd_rel)).max(0.1);
        a.offsets = SteeringOffsets {
            pitch_deg: draw(self.pitch_deg),
            yaw_deg: draw(self.yaw_deg),
        };
        a
    }
}

fn disperse_stage(stage: &mut Stage, d: &Dispersion, draw: &mut impl FnMut(f64) -> f64) {
    let thrust = 1.0 + draw(d.thrust_rel);
    stage.thrust_vac_n *= thrust;
    stage.thrust_sl_n *= thrust;
    stage.isp_vac_s *= 1.0 + draw(d.isp_rel);
    stage.propellant_kg *= 1.0 + draw(d.propellant_rel);
    stage.dry_kg *= 1.0 + draw(d.dry_mass_rel);
}
