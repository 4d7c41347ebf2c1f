//! The receiver clock: bias and drift (both in metres, c·δt and c·δṫ) as a
//! two-state random walk driven by the oscillator's Allan-variance
//! coefficients.
//!
//! With white frequency noise h₀ and random-walk frequency noise h₋₂ the
//! continuous noise densities are S_f = h₀/2 (on the bias) and
//! S_g = 2π² h₋₂ (on the drift), and over a step Δt the discrete noise has
//! covariance c² [[S_f Δt + S_g Δt³/3, S_g Δt²/2], [S_g Δt²/2, S_g Δt]]
//! (Brown & Hwang, "Introduction to Random Signals and Applied Kalman
//! Filtering", 4th ed., 2012, section 9.3; flicker h₋₁ left out).

use super::{gaussian, SensorConfigError};
use ascent_core::earth::SPEED_OF_LIGHT_MPS as C;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// TCXO white-frequency coefficient h₀, s (Brown & Hwang 2012, table 9.1).
pub const TCXO_H0_S: f64 = 2.0e-19;
/// TCXO random-walk-frequency coefficient h₋₂, 1/s (Brown & Hwang 2012,
/// table 9.1).
pub const TCXO_H_MINUS2_PER_S: f64 = 2.0e-20;
/// Default initial clock bias, m: 0.1 ms × c (a receiver that steers its
/// clock to within a millisecond; Ascent choice).
pub const DEFAULT_INITIAL_BIAS_M: f64 = 1.0e-4 * C;
/// Default initial clock drift, m/s: 1e-8 s/s × c, a TCXO's frequency
/// offset of 10 ppb (Ascent choice).
pub const DEFAULT_INITIAL_DRIFT_MPS: f64 = 1.0e-8 * C;

/// Receiver clock settings.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ClockConfig {
    /// Bias c·δt at lift-off, m.
    pub initial_bias_m: f64,
    /// Drift c·δṫ at lift-off, m/s.
    pub initial_drift_mps: f64,
    /// White-frequency coefficient h₀, s.
    pub h0_s: f64,
    /// Random-walk-frequency coefficient h₋₂, 1/s.
    pub h_minus2_per_s: f64,
}

impl Default for ClockConfig {
    fn default() -> Self {
        Self {
            initial_bias_m: DEFAULT_INITIAL_BIAS_M,
            initial_drift_mps: DEFAULT_INITIAL_DRIFT_MPS,
            h0_s: TCXO_H0_S,
            h_minus2_per_s: TCXO_H_MINUS2_PER_S,
        }
    }
}

impl ClockConfig {
    /// Checks the settings.
    pub fn validate(&self) -> Result<(), SensorConfigError> {
        let finite = self.initial_bias_m.is_finite() && self.initial_drift_mps.is_finite();
        if !finite {
            return Err(SensorConfigError::new(
                "gnss.clock",
                "initial_bias_m and initial_drift_mps must be finite",
            ));
        }
        for (name, v) in [("h0_s", self.h0_s), ("h_minus2_per_s", self.h_minus2_per_s)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(SensorConfigError::new(
                    format!("gnss.clock.{name}"),
                    format!("{v} is not a number ≥ 0"),
                ));
            }
        }
        Ok(())
    }
}

/// A running receiver clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReceiverClock {
    cfg: ClockConfig,
    t_s: f64,
    bias_m: f64,
    drift_mps: f64,
}

impl ReceiverClock {
    /// The clock at `t_s` with its initial bias and drift.
    pub fn new(cfg: &ClockConfig, t_s: f64) -> Self {
        Self {
            cfg: *cfg,
            t_s,
            bias_m: cfg.initial_bias_m,
            drift_mps: cfg.initial_drift_mps,
        }
    }

    /// Bias c·δt, m.
    pub fn bias_m(&self) -> f64 {
        self.bias_m
    }

    /// Drift c·δṫ, m/s.
    pub fn drift_mps(&self) -> f64 {
        self.drift_mps
    }

    /// Moves the clock on to `t_s` (no change for a time not after now).
    pub fn advance_to(&mut self, t_s: f64, rng: &mut ChaCha8Rng) {
        let dt = t_s - self.t_s;
        if dt.is_nan() || dt <= 0.0 {
            return;
        }
        let s_f = 0.5 * self.cfg.h0_s.max(0.0) * C * C;
        let s_g = 2.0 * std::f64::consts::PI.powi(2) * self.cfg.h_minus2_per_s.max(0.0) * C * C;
        let q11 = s_f * dt + s_g * dt.powi(3) / 3.0;
        let q12 = s_g * dt * dt / 2.0;
        let q22 = s_g * dt;
        // Cholesky of the 2×2 covariance.
        let l11 = q11.sqrt();
        let l21 = if l11 > 0.0 { q12 / l11 } else { 0.0 };
        let l22 = (q22 - l21 * l21).max(0.0).sqrt();
        let (z1, z2) = (gaussian(rng, 1.0), gaussian(rng, 1.0));
        self.bias_m += self.drift_mps * dt + l11 * z1;
        self.drift_mps += l21 * z1 + l22 * z2;
        self.t_s = t_s;
    }
}
