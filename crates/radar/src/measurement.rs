//! Radar measurements as read from a file, before any editing, and the
//! error type of every measurement-file reader ([`ReadError`]).

use ascent_fusion::channel::{Observation, MAX_OBS_DIM};
use hifitime::Epoch;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use thiserror::Error;

/// Observation component of the slant range (m).
pub const RANGE: usize = 0;
/// Observation component of the azimuth (rad).
pub const AZIMUTH: usize = 1;
/// Observation component of the elevation (rad).
pub const ELEVATION: usize = 2;
/// Observation component of the range-rate (m/s): the Doppler of a
/// tracking radar, positive when the vehicle recedes.
pub const RANGE_RATE: usize = 3;
/// Components a radar measurement may have.
pub const COMPONENTS: usize = 4;
/// Each component's name in files and streams, in component order.
pub const COMPONENT_KEYS: [&str; COMPONENTS] = ["range_m", "az_rad", "el_rad", "range_rate_mps"];

/// Where a measurement came from, for dispositions and messages.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Origin {
    /// File (or stream) name.
    #[serde(with = "arc_str")]
    pub source_name: Arc<str>,
    /// 1-based line of the measurement (its first line in a TDM).
    pub line: usize,
}

/// One radar measurement vector: any of range, azimuth, elevation and
/// range-rate (serde: the epoch as hifitime writes it,
/// `"2020-06-25T06:00:18 GPST"`; an absent component is `null`, an absent
/// range-rate left out). Made with [`RadarMeasurement::new`] and the
/// `with_*` methods: a new component is not a breaking change.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct RadarMeasurement {
    /// Time tag (reception), GPST.
    pub epoch: Epoch,
    /// Station name.
    pub station: String,
    /// Two-way slant range, m.
    pub range_m: Option<f64>,
    /// Azimuth, rad, from north towards east.
    pub az_rad: Option<f64>,
    /// Elevation, rad.
    pub el_rad: Option<f64>,
    /// Range-rate, m/s ([`RANGE_RATE`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_rate_mps: Option<f64>,
    /// Where it was read.
    pub origin: Origin,
}

impl RadarMeasurement {
    /// A measurement of `station` at `epoch` with no component yet.
    pub fn new(epoch: Epoch, station: impl Into<String>, origin: Origin) -> Self {
        Self {
            epoch,
            station: station.into(),
            range_m: None,
            az_rad: None,
            el_rad: None,
            range_rate_mps: None,
            origin,
        }
    }

    /// With the slant range, m.
    pub fn with_range_m(self, range_m: f64) -> Self {
        Self {
            range_m: Some(range_m),
            ..self
        }
    }

    /// With the azimuth, rad.
    pub fn with_az_rad(self, az_rad: f64) -> Self {
        Self {
            az_rad: Some(az_rad),
            ..self
        }
    }

    /// With the elevation, rad.
    pub fn with_el_rad(self, el_rad: f64) -> Self {
        Self {
            el_rad: Some(el_rad),
            ..self
        }
    }

    /// With the range-rate, m/s.
    pub fn with_range_rate_mps(self, range_rate_mps: f64) -> Self {
        Self {
            range_rate_mps: Some(range_rate_mps),
            ..self
        }
    }

    /// The values in component order (range, azimuth, elevation,
    /// range-rate).
    pub fn values(&self) -> [Option<f64>; COMPONENTS] {
        [self.range_m, self.az_rad, self.el_rad, self.range_rate_mps]
    }

    /// Sets component `k` ([`COMPONENT_KEYS`] order); another `k` is
    /// ignored.
    pub fn set(&mut self, k: usize, value: Option<f64>) {
        let slot = match k {
            RANGE => &mut self.range_m,
            AZIMUTH => &mut self.az_rad,
            ELEVATION => &mut self.el_rad,
            RANGE_RATE => &mut self.range_rate_mps,
            _ => return,
        };
        *slot = value;
    }

    /// Bit k set when component k is present.
    pub fn present_mask(&self) -> u8 {
        (self.values().iter().enumerate())
            .filter(|(_, v)| v.is_some())
            .fold(0, |m, (k, _)| m | 1 << k)
    }

    /// The filter's observation: components 0 range, 1 azimuth, 2
    /// elevation, 3 range-rate; only those in `mask` (e.g. what the station
    /// measures).
    pub fn to_observation(&self, mask: u8) -> Observation {
        let mut value = SVector::<f64, MAX_OBS_DIM>::zeros();
        let mut present = 0;
        for (k, v) in self.values().iter().enumerate() {
            if let Some(v) = v {
                if mask & (1 << k) != 0 {
                    value[k] = *v;
                    present |= 1 << k;
                }
            }
        }
        Observation {
            epoch: self.epoch,
            value,
            present,
            sigma: None,
            covariance: None,
        }
    }
}

/// A measurement file that cannot be read: where and why.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}: {kind}", ascent_core::place::Place(source_name, *line))]
pub struct ReadError {
    /// The file name as given.
    pub source_name: String,
    /// 1-based line (0 when no line applies).
    pub line: usize,
    /// What is wrong.
    pub kind: ReadErrorKind,
}

/// The kinds of [`ReadError`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ReadErrorKind {
    /// No epoch in the file and none given.
    #[error("no `# epoch:` line and no --epoch given")]
    MissingEpoch,
    /// An epoch or date that cannot be read.
    #[error("cannot read epoch {text:?}: {reason}")]
    BadEpoch {
        /// The text as given.
        text: String,
        /// Why.
        reason: String,
    },
    /// A CSV header without a required column, or with an unknown one.
    #[error("bad header: {0}")]
    Header(String),
    /// A CSV row with the wrong number of cells.
    #[error("expected {expected} cells, found {found}")]
    CellCount {
        /// Cells in the header.
        expected: usize,
        /// Cells in the row.
        found: usize,
    },
    /// A value that is not a number.
    #[error("{field}: {text:?} is not a number")]
    BadNumber {
        /// Column or keyword.
        field: String,
        /// The text as given.
        text: String,
    },
    /// A value that is a number but not a usable one (e.g. a NaN time).
    #[error("{field}: {reason}")]
    BadValue {
        /// Column or keyword.
        field: String,
        /// Why.
        reason: String,
    },
    /// A keyword or element the format does not define.
    #[error("unknown keyword {0:?}")]
    UnknownKeyword(String),
    /// A required keyword that is missing.
    #[error("missing {0}")]
    Missing(String),
    /// A line or element out of place.
    #[error("{0}")]
    Structure(String),
    /// A time system Ascent cannot convert.
    #[error("unsupported TIME_SYSTEM {0:?} (supported: UTC, GPS, TAI, TT)")]
    TimeSystem(String),
    /// Malformed XML.
    #[error("XML: {0}")]
    Xml(String),
    /// The bytes are not UTF-8 text.
    #[error("not UTF-8 text")]
    NotText,
}

impl ReadError {
    /// An error at `line` of `source_name`.
    pub fn new(source_name: &str, line: usize, kind: ReadErrorKind) -> Self {
        Self {
            source_name: source_name.to_string(),
            line,
            kind,
        }
    }
}

/// Bytes as text, or [`ReadErrorKind::NotText`] at the line of the first bad byte.
pub fn as_text<'a>(bytes: &'a [u8], source_name: &str) -> Result<&'a str, ReadError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        ReadError::new(source_name, line, ReadErrorKind::NotText)
    })
}

/// A shared file name as a plain string.
mod arc_str {
    use serde::{Deserialize, Deserializer, Serializer};
    use std::sync::Arc;

    pub fn serialize<S: Serializer>(name: &Arc<str>, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(name)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Arc<str>, D::Error> {
        String::deserialize(deserializer).map(Arc::from)
    }
}
