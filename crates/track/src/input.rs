//! Measurements as the pipeline receives them, from files, streams or the
//! simulator.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use ascent_gnss::SatId;
pub use ascent_gnss::{FixCovariance, GnssMeasurement};
use ascent_radar::measurement::RadarMeasurement;
use hifitime::Epoch;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// What was measured, by the sensor that measured it: each sensor crate
/// owns its measurement type and everything the pipeline does with it
/// (`ascent_fusion::Sensor`), so a new observable is a change inside its
/// crate. Serde: tagged by `sensor` (`radar`, `gnss`); a GNSS measurement
/// carries the contract's `kind` too.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "sensor", rename_all = "snake_case")]
pub enum Payload {
    /// A radar station's range / azimuth / elevation (any subset).
    Radar(RadarMeasurement),
    /// The receiver's pseudorange, pseudorange-rate or own fix.
    Gnss(GnssMeasurement),
}

impl Payload {
    /// The contract's `kind` of the measurement.
    pub fn kind(&self) -> &'static str {
        match self {
            Payload::Radar(_) => ascent_radar::sensor::KIND,
            Payload::Gnss(g) => g.kind(),
        }
    }

    /// The receiver measurement, if it is one.
    pub fn gnss(&self) -> Option<&GnssMeasurement> {
        match self {
            Payload::Gnss(g) => Some(g),
            Payload::Radar(_) => None,
        }
    }
}

/// One measurement with its time tag and where it came from (serde: the
/// epoch as hifitime writes it, `"2020-06-25T06:00:18 GPST"`; the payload
/// as an object with its `kind`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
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

impl Measurement {
    /// A radar measurement, tagged with its own epoch and origin (the one
    /// epoch it has: stage 1 refuses a `Payload::Radar` whose inner epoch
    /// differs from the measurement's).
    pub fn radar(m: RadarMeasurement) -> Self {
        let origin = format!("{}:{}", m.origin.source_name, m.origin.line);
        Self {
            epoch: m.epoch,
            payload: Payload::Radar(m),
            origin,
            fault: None,
        }
    }

    /// A pseudorange (C1C) of `sat`, m.
    pub fn pseudorange(epoch: Epoch, sat: SatId, pr_m: f64, origin: impl Into<String>) -> Self {
        Self::gnss(epoch, GnssMeasurement::Pseudorange { sat, pr_m }, origin)
    }

    /// A pseudorange-rate (−λ·D1C) of `sat`, m/s.
    pub fn pseudorange_rate(
        epoch: Epoch,
        sat: SatId,
        prr_mps: f64,
        origin: impl Into<String>,
    ) -> Self {
        Self::gnss(
            epoch,
            GnssMeasurement::PseudorangeRate { sat, prr_mps },
            origin,
        )
    }

    /// A receiver fix (ECEF), with the σ the filter assumes for it.
    pub fn pvt(
        epoch: Epoch,
        r_ecef_m: Vector3<f64>,
        v_ecef_mps: Vector3<f64>,
        origin: impl Into<String>,
    ) -> Self {
        let fix = GnssMeasurement::fix(r_ecef_m, v_ecef_mps);
        Self::gnss(epoch, fix, origin)
    }

    /// A receiver measurement.
    pub fn gnss(epoch: Epoch, m: GnssMeasurement, origin: impl Into<String>) -> Self {
        Self {
            epoch,
            payload: Payload::Gnss(m),
            origin: origin.into(),
            fault: None,
        }
    }
}
