//! Sensor simulation: radar stations and the onboard GNSS receiver observing
//! a truth trajectory.
//!
//! The truth is a [`Nominal`](ascent_core::nominal::Nominal) table (the
//! dispersed flight), so "the truth at t" is `truth.state_at_s(t)`. Every
//! simulated value is the exact model of the truth plus Gaussian noise;
//! faults (gross errors, time-tag errors) are injected on purpose and each
//! faulty measurement carries `fault: Some(true)` (all others
//! `Some(false)`). All randomness comes from the caller's seeded
//! [`ChaCha8Rng`]: the same seed and inputs give the
//! same measurements.
//!
//! - [`radar`]: [`simulate_radar`] with [`RadarSimConfig`].
//! - [`gnss`]: [`simulate_gnss`] with [`GnssSimConfig`]: pseudoranges,
//!   pseudorange-rates and the receiver's own solutions ([`pvt`]), with the
//!   receiver clock of [`clock`] and the visibility rules of [`visibility`].

pub mod clock;
pub mod gnss;
pub mod pvt;
pub mod radar;
pub mod visibility;

pub use gnss::{observe_gnss, simulate_gnss, Constellation, GnssSimConfig, Observed};
pub use radar::{simulate_radar, Dropout, RadarSimConfig, TimeTagFault};

use ascent_track::Measurement;
use rand::Rng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use thiserror::Error;

/// The `origin` of every simulated measurement.
pub const SIM_ORIGIN: &str = "sim";

/// A sensor-simulation setting that cannot be used.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{field}: {problem}")]
pub struct SensorConfigError {
    /// The setting, e.g. `radar.gross_probability`.
    pub field: String,
    /// What is wrong with it.
    pub problem: String,
}

impl SensorConfigError {
    /// An error about `field`.
    pub fn new(field: impl Into<String>, problem: impl Into<String>) -> Self {
        Self {
            field: field.into(),
            problem: problem.into(),
        }
    }
}

/// Gross-error settings shared by the sensors: probability per measurement
/// and size as a multiple of the component's σ (uniform in
/// [`min_sigma`, `max_sigma`], random sign).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GrossErrors {
    pub probability: f64,
    pub min_sigma: f64,
    pub max_sigma: f64,
}

impl GrossErrors {
    /// Draws whether this measurement gets a gross error, and its size in σ
    /// (signed). A probability outside [0, 1] (or NaN) is clamped (0 for NaN).
    pub fn draw(&self, rng: &mut ChaCha8Rng) -> Option<f64> {
        let p = if self.probability.is_nan() {
            0.0
        } else {
            self.probability.clamp(0.0, 1.0)
        };
        if !rng.random_bool(p) {
            return None;
        }
        let (lo, hi) = (
            self.min_sigma.min(self.max_sigma),
            self.max_sigma.max(self.min_sigma),
        );
        let size = lo + (hi - lo) * rng.random::<f64>();
        Some(if rng.random_bool(0.5) { size } else { -size })
    }

    /// Checks the settings; `prefix` names the config section in errors.
    pub fn validate(&self, prefix: &str) -> Result<(), SensorConfigError> {
        if !(0.0..=1.0).contains(&self.probability) {
            return Err(SensorConfigError::new(
                format!("{prefix}.gross_probability"),
                format!("{} is not in [0, 1]", self.probability),
            ));
        }
        let sizes_ok = self.min_sigma.is_finite()
            && self.max_sigma.is_finite()
            && self.min_sigma >= 0.0
            && self.max_sigma >= self.min_sigma;
        if !sizes_ok {
            return Err(SensorConfigError::new(
                format!("{prefix}.gross_min_sigma/gross_max_sigma"),
                format!(
                    "need 0 ≤ min ≤ max, finite; got {} and {}",
                    self.min_sigma, self.max_sigma
                ),
            ));
        }
        Ok(())
    }
}

/// A standard-normal draw times `sigma`.
pub(crate) fn gaussian(rng: &mut ChaCha8Rng, sigma: f64) -> f64 {
    let z: f64 = StandardNormal.sample(rng);
    z * sigma
}

/// Sample times k / rate_hz (k integer) inside [start_s, end_s]; none for a
/// rate that is not positive and finite.
pub(crate) fn sample_times_s(start_s: f64, end_s: f64, rate_hz: f64) -> Vec<f64> {
    if !(rate_hz.is_finite() && rate_hz > 0.0 && start_s.is_finite() && end_s.is_finite()) {
        return Vec::new();
    }
    let first = (start_s * rate_hz).ceil() as i64;
    let last = (end_s * rate_hz).floor() as i64;
    (first..=last).map(|k| k as f64 / rate_hz).collect()
}

/// Checks that `value` is finite and positive.
pub(crate) fn check_positive(field: &str, value: f64) -> Result<(), SensorConfigError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(SensorConfigError::new(
            field,
            format!("{value} is not a positive number"),
        ))
    }
}

/// Sorts measurements by time tag; ties keep their order (stable).
pub(crate) fn sort_by_epoch(measurements: &mut [Measurement]) {
    // Stable; compares TAI durations, as comparing epochs converts their
    // time scale at every comparison.
    measurements.sort_by_cached_key(|m| m.epoch.to_tai_duration());
}
