//! Measurements as the pipeline receives them, from files, streams or the
//! simulator.

use ascent_gnss::SatId;
use ascent_radar::measurement::RadarMeasurement;
use hifitime::Epoch;
use nalgebra::Vector3;

/// What was measured.
#[derive(Debug, Clone, PartialEq)]
pub enum Payload {
    /// A radar station's range / azimuth / elevation (any subset).
    Radar(RadarMeasurement),
    /// A pseudorange (C1C), m.
    Pseudorange {
        /// Satellite.
        sat: SatId,
        /// Pseudorange, m.
        pr_m: f64,
    },
    /// A pseudorange-rate (−λ·D1C), m/s.
    PseudorangeRate {
        /// Satellite.
        sat: SatId,
        /// Pseudorange-rate, m/s.
        prr_mps: f64,
    },
    /// The receiver's own position-velocity solution, ECEF.
    Pvt {
        /// Position, m.
        r_ecef_m: Vector3<f64>,
        /// Velocity, m/s.
        v_ecef_mps: Vector3<f64>,
        /// 1σ per position axis, m, if the receiver gives it.
        sigma_pos_m: Option<f64>,
        /// 1σ per velocity axis, m/s, if the receiver gives it.
        sigma_vel_mps: Option<f64>,
    },
}

impl Payload {
    /// The contract's `kind` of the measurement.
    pub fn kind(&self) -> &'static str {
        match self {
            Payload::Radar(_) => "radar",
            Payload::Pseudorange { .. } => "pseudorange",
            Payload::PseudorangeRate { .. } => "pseudorange_rate",
            Payload::Pvt { .. } => "pvt",
        }
    }
}

/// One measurement with its time tag and where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Measurement {
    /// Time tag (GPST).
    pub epoch: Epoch,
    /// The measured values.
    pub payload: Payload,
    /// `file:line`, `stream:line` or `sim`.
    pub origin: String,
    /// In simulation: whether a fault (gross error, time-tag error) was
    /// injected into it; `None` for real data.
    pub fault: Option<bool>,
}
