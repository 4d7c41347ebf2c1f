//! A contingency in flight: from a given time one stage's engines give a
//! different thrust (an engine out, an underperforming stage), with the
//! mass flow following (the Isp holds), so the stage burns longer or
//! shorter. The guidance knows nothing of it: the same steering law and
//! the same cutoff energy, reached later or not at all.
//!
//! `[contingency]` in a scenario applies it to the truth of every launch;
//! `ascent simulate` then also writes the contingency table (the nominal
//! flight with the same contingency) for `ascent process --swap`.

use crate::variation::Burner;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// Smallest thrust factor 1 + `thrust_rel` allowed: below a tenth of its
/// thrust a stage does not fly a trajectory a table could describe.
const MIN_THRUST_FACTOR: f64 = 0.1;
/// Largest thrust factor: an engine may run above its rating, not double.
const MAX_THRUST_FACTOR: f64 = 1.5;

/// One stage's thrust changed from a time of flight on.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Contingency {
    /// When it happens, s from lift-off.
    pub at_s: f64,
    /// The stage affected: `boosters`, `core` or `upper`.
    pub stage: Burner,
    /// Relative change of that stage's thrust and mass flow from then on
    /// (−0.25: a quarter lost, as one engine out of four).
    pub thrust_rel: f64,
}

/// A contingency the simulator cannot fly.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContingencyError {
    /// The time is not a finite time after lift-off.
    #[error("contingency: at_s must be finite and > 0 (is {0})")]
    Time(f64),
    /// The thrust factor is out of range.
    #[error("contingency: 1 + thrust_rel must lie in [{MIN_THRUST_FACTOR}, {MAX_THRUST_FACTOR}] (thrust_rel is {0})")]
    Thrust(f64),
}

impl Contingency {
    /// Checks the values.
    pub fn validate(&self) -> Result<(), ContingencyError> {
        if !(self.at_s.is_finite() && self.at_s > 0.0) {
            return Err(ContingencyError::Time(self.at_s));
        }
        if !(MIN_THRUST_FACTOR..=MAX_THRUST_FACTOR).contains(&(1.0 + self.thrust_rel)) {
            return Err(ContingencyError::Thrust(self.thrust_rel));
        }
        Ok(())
    }

    /// The factor on `burner`'s thrust and flow over a step starting at
    /// `t_s` (steps end on the contingency's time, so one factor holds
    /// over each).
    pub fn factor(&self, burner: Burner, t_s: f64) -> f64 {
        if burner == self.stage && t_s >= self.at_s {
            1.0 + self.thrust_rel
        } else {
            1.0
        }
    }

    /// When a stage that would burn from `start_s` to `end_s` burns out
    /// instead: its propellant left at the contingency goes at the new
    /// flow.
    pub fn burnout_s(&self, burner: Burner, start_s: f64, end_s: f64) -> f64 {
        if burner != self.stage || self.at_s >= end_s {
            return end_s;
        }
        let from = self.at_s.max(start_s);
        from + (end_s - from) / (1.0 + self.thrust_rel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A stage losing a quarter of its thrust halfway through its burn
    /// burns the second half in 4/3 of the time; a contingency of another
    /// stage, or after burnout, changes nothing.
    #[test]
    fn burnout_follows_the_propellant_left() {
        let c = Contingency {
            at_s: 200.0,
            stage: Burner::Upper,
            thrust_rel: -0.25,
        };
        assert!((c.burnout_s(Burner::Upper, 100.0, 300.0) - (200.0 + 100.0 / 0.75)).abs() < 1e-12);
        assert_eq!(c.burnout_s(Burner::Core, 0.0, 300.0), 300.0);
        assert_eq!(c.burnout_s(Burner::Upper, 100.0, 150.0), 150.0);
        // Before ignition: the whole burn at the new flow.
        let early = Contingency { at_s: 50.0, ..c };
        assert!(
            (early.burnout_s(Burner::Upper, 100.0, 300.0) - (100.0 + 200.0 / 0.75)).abs() < 1e-12
        );
        assert_eq!(c.factor(Burner::Upper, 199.999), 1.0);
        assert_eq!(c.factor(Burner::Upper, 200.0), 0.75);
        assert_eq!(c.factor(Burner::Core, 250.0), 1.0);
        assert!(c.validate().is_ok());
        assert!(Contingency {
            thrust_rel: -0.95,
            ..c
        }
        .validate()
        .is_err());
        assert!(Contingency {
            at_s: f64::NAN,
            ..c
        }
        .validate()
        .is_err());
    }
}
