//! The launch vehicle: stages, fairing, payload and drag, Soyuz-type by
//! default.
//!
//! The default numbers are public approximate figures for the Soyuz-U/FG
//! family (RD-107 strap-ons, RD-108 core, RD-0110 third stage) carrying a
//! Progress-class payload; they are chosen to reproduce the flight's event
//! times (strap-on separation ≈ 118 s, core cutoff ≈ 287 s, third-stage
//! cutoff ≈ 530 s), not to model a specific vehicle exactly.

use serde::{Deserialize, Serialize};

/// Standard gravity for specific impulse, m/s² (CGPM 1901).
pub const G0_MPS2: f64 = 9.806_65;

/// One propulsive stage (for the strap-ons, the four together).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// Vacuum thrust, N.
    pub thrust_vac_n: f64,
    /// Sea-level thrust, N (the nozzle exit pressure term sets the loss).
    pub thrust_sl_n: f64,
    /// Vacuum specific impulse, s.
    pub isp_vac_s: f64,
    /// Usable propellant, kg.
    pub propellant_kg: f64,
    /// Mass dropped at separation, kg.
    pub dry_kg: f64,
}

impl Stage {
    /// Propellant mass flow, kg/s.
    pub fn mass_flow_kgps(&self) -> f64 {
        self.thrust_vac_n / (self.isp_vac_s * G0_MPS2)
    }

    /// Time to burn all usable propellant, s.
    pub fn burn_time_s(&self) -> f64 {
        self.propellant_kg / self.mass_flow_kgps()
    }

    /// Thrust at ambient pressure `p_pa`, N.
    pub fn thrust_n(&self, p_pa: f64) -> f64 {
        let loss = (self.thrust_vac_n - self.thrust_sl_n) * p_pa
            / crate::atmosphere::SEA_LEVEL_PRESSURE_PA;
        self.thrust_vac_n - loss
    }
}

/// A three-stage vehicle of the Soyuz arrangement: strap-ons and core light
/// at lift-off, the strap-ons separate at their burnout, the core burns on,
/// and the third stage lights at core burnout.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// The four strap-on boosters together (first stage).
    pub boosters: Stage,
    /// The core (second stage), burning from lift-off.
    pub core: Stage,
    /// The third stage.
    pub upper: Stage,
    /// Payload fairing, kg.
    pub fairing_kg: f64,
    /// Fairing jettison time, s from lift-off.
    pub fairing_jettison_s: f64,
    /// Payload (spacecraft), kg.
    pub payload_kg: f64,
    /// Drag reference area, m².
    pub drag_area_m2: f64,
    /// Drag coefficient.
    pub drag_cd: f64,
}

impl Default for Vehicle {
    fn default() -> Self {
        Self {
            boosters: Stage {
                thrust_vac_n: 4.0 * 1_020e3,
                thrust_sl_n: 4.0 * 838e3,
                isp_vac_s: 310.0,
                propellant_kg: 158_400.0,
                dry_kg: 4.0 * 3_800.0,
            },
            core: Stage {
                thrust_vac_n: 990e3,
                thrust_sl_n: 792e3,
                isp_vac_s: 315.0,
                propellant_kg: 92_000.0,
                dry_kg: 6_500.0,
            },
            upper: Stage {
                thrust_vac_n: 298e3,
                thrust_sl_n: 298e3,
                isp_vac_s: 326.0,
                propellant_kg: 23_500.0,
                dry_kg: 2_400.0,
            },
            fairing_kg: 4_500.0,
            fairing_jettison_s: 160.0,
            payload_kg: 7_200.0,
            drag_area_m2: 30.0,
            drag_cd: 0.4,
        }
    }
}

impl Vehicle {
    /// Lift-off mass, kg.
    pub fn liftoff_mass_kg(&self) -> f64 {
        let stage = |s: &Stage| s.propellant_kg + s.dry_kg;
        stage(&self.boosters)
            + stage(&self.core)
            + stage(&self.upper)
            + self.fairing_kg
            + self.payload_kg
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_event_times_are_soyuz_like() {
        let v = Vehicle::default();
        assert!((v.boosters.burn_time_s() - 118.0).abs() < 1.5);
        assert!((v.core.burn_time_s() - 287.0).abs() < 6.0);
        // Lift-off thrust-to-weight of the Soyuz family is about 1.35–1.4.
        let tw = (v.boosters.thrust_sl_n + v.core.thrust_sl_n) / (v.liftoff_mass_kg() * G0_MPS2);
        assert!((1.3..1.45).contains(&tw), "{tw}");
    }
}
