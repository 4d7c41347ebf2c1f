//! How the pipeline is set up: the mode, the filter's tuning and the gates.

use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// Which measurements a run fuses (CONTRACT, "Modes").
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Mode {
    /// Radar only.
    Radar,
    /// Radar plus the receiver's own position-velocity solutions.
    Loose,
    /// Radar plus pseudoranges and pseudorange-rates.
    Tight,
}

impl Mode {
    /// All modes, in report order.
    pub const ALL: [Mode; 3] = [Mode::Radar, Mode::Loose, Mode::Tight];

    /// The contract's name of the mode.
    pub fn as_str(&self) -> &'static str {
        match self {
            Mode::Radar => "radar",
            Mode::Loose => "loose",
            Mode::Tight => "tight",
        }
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "radar" => Ok(Mode::Radar),
            "loose" => Ok(Mode::Loose),
            "tight" => Ok(Mode::Tight),
            other => Err(format!(
                "unknown mode {other:?} (expected radar, loose or tight)"
            )),
        }
    }
}

/// The stage-2 test applied to every channel.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "rule")]
pub enum GateChoice {
    /// The paper's rule: every component within k σ.
    Component {
        /// Width in σ (the paper: 3).
        k: f64,
    },
    /// χ² on the whole innovation vector at a false-alarm rate.
    ChiSquare {
        /// Probability of rejecting a good measurement.
        false_alarm: f64,
    },
}

/// Filter tuning. Defaults are the ones the default scenario is validated with
/// (docs/tracking.md says why).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrackConfig {
    /// Report interval of the deviation, s (the paper: 10 s).
    pub report_interval_s: f64,
    /// Correlation time of the deviation acceleration, s.
    pub acceleration_tau_s: f64,
    /// Steady-state σ of the deviation acceleration in smooth flight, m/s².
    pub acceleration_sigma_mps2: f64,
    /// σ of the deviation acceleration within `event_window_s` of a
    /// discontinuity of the nominal (staging, cutoff), m/s²: the real
    /// vehicle stages at a slightly different instant.
    pub event_acceleration_sigma_mps2: f64,
    /// Half-width of the window around each nominal discontinuity, s.
    pub event_window_s: f64,
    /// Initial σ of the position deviation, m (at lift-off it is known).
    pub initial_sigma_pos_m: f64,
    /// Initial σ of the velocity deviation, m/s.
    pub initial_sigma_vel_mps: f64,
    /// Initial σ of the receiver clock bias, m.
    pub initial_sigma_clock_bias_m: f64,
    /// Initial σ of the receiver clock drift, m/s.
    pub initial_sigma_clock_drift_mps: f64,
    /// Initial σ of the GLONASS − GPS receiver offset, m.
    pub initial_sigma_glonass_offset_m: f64,
    /// Steady-state σ per axis of the GNSS position bias, m (broadcast
    /// orbit and clock errors seen through the geometry).
    pub gnss_bias_sigma_m: f64,
    /// Correlation time of the GNSS position bias, s.
    pub gnss_bias_tau_s: f64,
    /// The stage-2 test.
    pub gate: GateChoice,
    /// Model (c): gravity gradient and Earth-rotation terms in the prediction.
    pub gravity_gradient: bool,
}

impl Default for TrackConfig {
    fn default() -> Self {
        Self {
            report_interval_s: 10.0,
            acceleration_tau_s: 60.0,
            acceleration_sigma_mps2: 0.3,
            event_acceleration_sigma_mps2: 25.0,
            event_window_s: 12.0,
            initial_sigma_pos_m: 5.0,
            initial_sigma_vel_mps: 0.5,
            initial_sigma_clock_bias_m: 3.0e5,
            initial_sigma_clock_drift_mps: 100.0,
            initial_sigma_glonass_offset_m: 50.0,
            gnss_bias_sigma_m: 1.2,
            gnss_bias_tau_s: 3600.0,
            gate: GateChoice::Component { k: 3.0 },
            gravity_gradient: true,
        }
    }
}
