//! Dispersions of a real flight: the truth is the nominal model with its
//! parameters drawn around their nominal values, so the deviations are
//! physical rather than an assumed shape.

use crate::ascent::{Ascent, SteeringOffsets};
use crate::vehicle::Stage;
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// Which flight-to-flight differences the truth is drawn with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DispersionFamily {
    /// The σ given in the other keys: a flight-proven launcher flying its
    /// own nominal (the filter's process model was built from these).
    #[default]
    Parameters,
    /// What real flights of one vehicle and mission do
    /// ([`Dispersion::flight_to_flight`]); the other keys are ignored.
    FlightToFlight,
}

/// 1σ of each dispersed parameter. Relative σ are fractions (0.01 = 1 %).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Dispersion {
    /// The family: these σ, or the flight-to-flight preset.
    pub family: DispersionFamily,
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
    /// σ of the amplitudes of the throttle's variation within each stage
    /// (two harmonics over the burn), relative.
    pub throttle_rel: f64,
    /// σ of the amplitudes of the steering's variation over the flight
    /// (two harmonics in pitch and in yaw), deg.
    pub steering_drift_deg: f64,
    /// Further σ of the third stage's thrust level, relative (the upper
    /// stage of another mission flies another throttle schedule).
    pub upper_thrust_rel: f64,
}

impl Default for Dispersion {
    /// Typical 1σ of a flight-proven launcher: about 1 % thrust, 0.3 % Isp,
    /// 0.3 % loads, a few tenths of a degree of steering.
    fn default() -> Self {
        Self {
            family: DispersionFamily::Parameters,
            thrust_rel: 0.01,
            isp_rel: 0.003,
            propellant_rel: 0.003,
            dry_mass_rel: 0.01,
            payload_kg: 30.0,
            drag_cd_rel: 0.1,
            pitch_deg: 0.2,
            yaw_deg: 0.15,
            throttle_rel: 0.0,
            steering_drift_deg: 0.0,
            upper_thrust_rel: 0.0,
        }
    }
}

/// Draws beyond this many σ are clipped: a 3σ short third stage would not
/// reach orbit, and a real one that could not would not have flown.
const CLIP_SIGMA: f64 = 2.5;

impl Dispersion {
    /// The differences between real flights of one vehicle and mission,
    /// from two Falcon 9 flights to the ISS (CRS-8 and CRS-9,
    /// testdata/realascent) and the three: thrust 3–8 % in stage 1
    /// (σ 4 %), 12–36 % in stage 2 (σ 4 % ⊕ 15 % on the upper stage here),
    /// a throttle that changes within the stage (σ 3 % per harmonic),
    /// thrust direction 1–13° (1.5° constant pitch, 0.5° yaw, 2° per
    /// harmonic of drift), event times ±10 s (propellant σ 3 % with the
    /// thrust: ≈ 5 % of each burn, 6 s at strap-on separation), payloads
    /// hundreds of kg apart.
    pub fn flight_to_flight() -> Self {
        Self {
            family: DispersionFamily::FlightToFlight,
            thrust_rel: 0.04,
            isp_rel: 0.005,
            propellant_rel: 0.03,
            dry_mass_rel: 0.03,
            payload_kg: 300.0,
            drag_cd_rel: 0.15,
            pitch_deg: 1.5,
            yaw_deg: 0.5,
            throttle_rel: 0.03,
            steering_drift_deg: 2.0,
            upper_thrust_rel: 0.15,
        }
    }

    /// The σ in force: the family's preset, or these.
    pub fn effective(&self) -> Self {
        match self.family {
            DispersionFamily::Parameters => *self,
            DispersionFamily::FlightToFlight => Self::flight_to_flight(),
        }
    }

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
            self.throttle_rel,
            self.steering_drift_deg,
            self.upper_thrust_rel,
        ];
        s.iter().all(|v| v.is_finite() && *v >= 0.0)
    }

    /// The truth: `nominal` with every parameter drawn from its σ. The
    /// steering law and cutoff rule stay those of the nominal (the
    /// guidance does not know the dispersions).
    pub fn apply(&self, nominal: &Ascent, rng: &mut impl Rng) -> Ascent {
        let d = self.effective();
        let mut a = *nominal;
        let clip = d.family == DispersionFamily::FlightToFlight;
        let mut draw = |sigma: f64| {
            let x = Normal::new(0.0, sigma).map_or(0.0, |n| n.sample(rng));
            if clip {
                x.clamp(-CLIP_SIGMA * sigma, CLIP_SIGMA * sigma)
            } else {
                x
            }
        };
        for stage in [
            &mut a.vehicle.boosters,
            &mut a.vehicle.core,
            &mut a.vehicle.upper,
        ] {
            disperse_stage(stage, &d, &mut draw);
        }
        a.vehicle.fairing_kg *= 1.0 + draw(d.dry_mass_rel);
        a.vehicle.payload_kg += draw(d.payload_kg);
        a.vehicle.drag_cd *= (1.0 + draw(d.drag_cd_rel)).max(0.1);
        a.offsets = SteeringOffsets {
            pitch_deg: draw(d.pitch_deg),
            yaw_deg: draw(d.yaw_deg),
        };
        // Drawn only when asked for: the parameter family's random stream,
        // and so its flights, stay what they were.
        if d.upper_thrust_rel > 0.0 {
            let k = 1.0 + draw(d.upper_thrust_rel);
            a.vehicle.upper.thrust_vac_n *= k;
            a.vehicle.upper.thrust_sl_n *= k;
        }
        if d.throttle_rel > 0.0 {
            a.variation.throttle_rel =
                std::array::from_fn(|_| [draw(d.throttle_rel), draw(d.throttle_rel)]);
        }
        if d.steering_drift_deg > 0.0 {
            a.variation.steering_deg =
                std::array::from_fn(|_| [draw(d.steering_drift_deg), draw(d.steering_drift_deg)]);
            a.variation.period_s =
                nominal.vehicle.core.burn_time_s() + nominal.vehicle.upper.burn_time_s();
        }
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
