//! Measurements as the pipeline receives them, from files, streams or the
//! simulator.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use ascent_gnss::SatId;
use ascent_radar::measurement::RadarMeasurement;
use hifitime::Epoch;
use nalgebra::{Matrix3, Matrix6, Vector3};
use serde::{Deserialize, Serialize};

/// What was measured (serde: tagged by the contract's `kind`; vectors as
/// `[x, y, z]`, matrices as rows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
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
        #[serde(with = "vector3")]
        r_ecef_m: Vector3<f64>,
        /// Velocity, m/s.
        #[serde(with = "vector3")]
        v_ecef_mps: Vector3<f64>,
        /// 1σ per position axis, m, if the receiver gives it.
        sigma_pos_m: Option<f64>,
        /// 1σ per velocity axis, m/s, if the receiver gives it.
        sigma_vel_mps: Option<f64>,
        /// The fix's full covariance, if the receiver gives it (it then
        /// replaces the σ above: a fix's vertical error is larger than its
        /// horizontal, and its ECEF axes are correlated).
        covariance: Option<Box<FixCovariance>>,
    },
}

/// A receiver fix's covariance, ECEF, as receivers report it (e.g. u-blox
/// UBX-NAV-COV, there in NED): position and velocity blocks, their cross
/// terms taken as zero.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FixCovariance {
    /// Position covariance, m².
    #[serde(with = "matrix3")]
    pub pos_m2: Matrix3<f64>,
    /// Velocity covariance, m²/s².
    #[serde(with = "matrix3")]
    pub vel_m2ps2: Matrix3<f64>,
}

impl FixCovariance {
    /// The 6×6 covariance of (position, velocity).
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        m.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.pos_m2);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.vel_m2ps2);
        m
    }

    /// Whether both blocks are finite, symmetric and positive definite.
    pub fn is_valid(&self) -> bool {
        let ok = |m: &Matrix3<f64>| {
            m.iter().all(|v| v.is_finite())
                && (m - m.transpose()).abs().max() <= 1e-9 * m.abs().max()
                && m.cholesky().is_some()
        };
        ok(&self.pos_m2) && ok(&self.vel_m2ps2)
    }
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
        Self::new(epoch, Payload::Pseudorange { sat, pr_m }, origin)
    }

    /// A pseudorange-rate (−λ·D1C) of `sat`, m/s.
    pub fn pseudorange_rate(
        epoch: Epoch,
        sat: SatId,
        prr_mps: f64,
        origin: impl Into<String>,
    ) -> Self {
        Self::new(epoch, Payload::PseudorangeRate { sat, prr_mps }, origin)
    }

    /// A receiver fix (ECEF), with the σ the filter assumes for it.
    pub fn pvt(
        epoch: Epoch,
        r_ecef_m: Vector3<f64>,
        v_ecef_mps: Vector3<f64>,
        origin: impl Into<String>,
    ) -> Self {
        let payload = Payload::Pvt {
            r_ecef_m,
            v_ecef_mps,
            sigma_pos_m: None,
            sigma_vel_mps: None,
            covariance: None,
        };
        Self::new(epoch, payload, origin)
    }

    fn new(epoch: Epoch, payload: Payload, origin: impl Into<String>) -> Self {
        Self {
            epoch,
            payload,
            origin: origin.into(),
            fault: None,
        }
    }
}

/// A 3-vector as `[x, y, z]` (nalgebra's own serde is a feature Ascent
/// does not turn on).
mod vector3 {
    use nalgebra::Vector3;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &Vector3<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        serde::Serialize::serialize(&[v.x, v.y, v.z], serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Vector3<f64>, D::Error> {
        <[f64; 3]>::deserialize(deserializer).map(Vector3::from)
    }
}

/// A 3 × 3 matrix as its rows.
mod matrix3 {
    use nalgebra::Matrix3;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(m: &Matrix3<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        // nalgebra's arrays are columns: the transpose's are the rows.
        let rows: [[f64; 3]; 3] = m.transpose().into();
        serde::Serialize::serialize(&rows, serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(
        deserializer: D,
    ) -> Result<Matrix3<f64>, D::Error> {
        let rows = <[[f64; 3]; 3]>::deserialize(deserializer)?;
        Ok(Matrix3::from(rows).transpose())
    }
}
