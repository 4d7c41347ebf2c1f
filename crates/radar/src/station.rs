//! Tracking stations: where they are, what they measure and how well.
//!
//! Two forms: the contract's CSV (`name,lat_deg,lon_deg,alt_m` with optional
//! `sigma_range_m,sigma_az_rad,sigma_el_rad,min_el_deg`, and Ascent's own
//! optional `measures,max_range_m,rate_hz,range_bias_m`), read by
//! [`read_stations_csv`]; and a TOML array of `[[station]]` tables with the
//! same keys for scenarios, read by [`stations_from_toml`] (scenario files
//! may embed [`Station`] directly and call [`Station::validate`]).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::text::excerpt;
use ascent_core::earth::WGS84;
use ascent_core::frames::LocalFrame;
use ascent_core::geodetic::Geodetic;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

pub use crate::station_csv::{read_stations_csv, write_stations_csv};
pub use crate::station_toml::{stations_from_toml, stations_to_toml};

/// Default slant-range 1σ, m: an Ascent choice of the order of a
/// trajectory-measurement radar of the paper's era (the paper gives none).
pub const DEFAULT_SIGMA_RANGE_M: f64 = 20.0;
/// Default azimuth 1σ, rad (≈ 1 arc-minute); an Ascent choice, as above.
pub const DEFAULT_SIGMA_AZ_RAD: f64 = 3.0e-4;
/// Default elevation 1σ, rad (≈ 1 arc-minute); an Ascent choice, as above.
pub const DEFAULT_SIGMA_EL_RAD: f64 = 3.0e-4;
/// Default range-rate 1σ, m/s: an Ascent choice of the order of a pulse
/// or CW Doppler tracking radar's (the paper's radars measure no Doppler).
pub const DEFAULT_SIGMA_RANGE_RATE_MPS: f64 = 0.1;
/// Default elevation mask, degrees above the ellipsoid's tangent plane.
pub const DEFAULT_MIN_EL_DEG: f64 = 0.0;
/// Default measurement rate, Hz (one measurement vector a second).
pub const DEFAULT_RATE_HZ: f64 = 1.0;
/// Largest range σ a station may declare, m (100 km: a search radar's
/// coarsest is kilometres).
pub const MAX_SIGMA_RANGE_M: f64 = 1e5;
/// Largest angle σ a station may declare, rad (0.1 rad ≈ 6°, beyond any
/// tracking radar's beam).
pub const MAX_SIGMA_ANGLE_RAD: f64 = 0.1;
/// Largest range-rate σ a station may declare, m/s.
pub const MAX_SIGMA_RANGE_RATE_MPS: f64 = 1e3;
/// Highest measurement rate of a station, Hz: tracking radars output at
/// most 100 Hz, and a station at 1e9 Hz asked the simulator for terabytes.
pub const MAX_RATE_HZ: f64 = 100.0;
/// Lowest elevation a measurement may have (the documented range of
/// elevation, BRIEF stage 1: [−5°, 90°]); masks may not go below it.
pub const MIN_DOCUMENTED_EL_DEG: f64 = -5.0;

/// Which radar observables a station measures: the paper's three (eq. 7)
/// and a Doppler range-rate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Measures {
    /// Slant range D.
    pub range: bool,
    /// Azimuth A.
    pub azimuth: bool,
    /// Elevation γ.
    pub elevation: bool,
    /// Range-rate Ḋ (Doppler).
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub range_rate: bool,
}

impl Default for Measures {
    fn default() -> Self {
        Self::ALL
    }
}

impl Measures {
    /// Range, azimuth and elevation (the paper's three; no Doppler).
    pub const ALL: Self = Self {
        range: true,
        azimuth: true,
        elevation: true,
        range_rate: false,
    };

    /// Nothing.
    pub const NONE: Self = Self {
        range: false,
        azimuth: false,
        elevation: false,
        range_rate: false,
    };

    /// Bit mask in observation component order (bit 0 range, 1 azimuth,
    /// 2 elevation, 3 range-rate).
    pub fn mask(&self) -> u8 {
        self.range as u8
            | (self.azimuth as u8) << 1
            | (self.elevation as u8) << 2
            | (self.range_rate as u8) << 3
    }

    /// Parses `range+az+el`, `az+el`, `range+range_rate`, … (any order,
    /// `+` separated; `azimuth`/`elevation` spelled out, `rr` and `doppler`
    /// for the range-rate also accepted).
    pub fn parse(text: &str) -> Option<Self> {
        let mut m = Self::NONE;
        for part in text.split('+').map(str::trim) {
            match part.to_ascii_lowercase().as_str() {
                "range" | "r" => m.range = true,
                "az" | "azimuth" => m.azimuth = true,
                "el" | "elevation" => m.elevation = true,
                "range_rate" | "rr" | "doppler" => m.range_rate = true,
                _ => return None,
            }
        }
        Some(m)
    }

    /// The `range+az+el` form [`Measures::parse`] reads.
    pub fn to_text(&self) -> String {
        let parts = [
            (self.range, "range"),
            (self.azimuth, "az"),
            (self.elevation, "el"),
            (self.range_rate, "range_rate"),
        ];
        let names: Vec<&str> = parts.iter().filter(|p| p.0).map(|p| p.1).collect();
        names.join("+")
    }
}

fn default_sigma_range_m() -> f64 {
    DEFAULT_SIGMA_RANGE_M
}
fn default_sigma_az_rad() -> f64 {
    DEFAULT_SIGMA_AZ_RAD
}
fn default_sigma_el_rad() -> f64 {
    DEFAULT_SIGMA_EL_RAD
}
fn default_sigma_range_rate_mps() -> f64 {
    DEFAULT_SIGMA_RANGE_RATE_MPS
}
fn is_default_sigma_range_rate(sigma_mps: &f64) -> bool {
    *sigma_mps == DEFAULT_SIGMA_RANGE_RATE_MPS
}
fn default_min_el_deg() -> f64 {
    DEFAULT_MIN_EL_DEG
}
fn default_rate_hz() -> f64 {
    DEFAULT_RATE_HZ
}

/// One tracking station (antenna), geodetic WGS-84.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Station {
    /// Name, as measurement files refer to it (TDM: the participant).
    pub name: String,
    /// Geodetic latitude, degrees north.
    pub lat_deg: f64,
    /// Longitude, degrees east.
    pub lon_deg: f64,
    /// Height above the WGS-84 ellipsoid, m.
    pub alt_m: f64,
    /// Which observables the station measures.
    #[serde(default)]
    pub measures: Measures,
    /// Slant-range noise 1σ, m.
    #[serde(default = "default_sigma_range_m")]
    pub sigma_range_m: f64,
    /// Azimuth noise 1σ, rad.
    #[serde(default = "default_sigma_az_rad")]
    pub sigma_az_rad: f64,
    /// Elevation noise 1σ, rad.
    #[serde(default = "default_sigma_el_rad")]
    pub sigma_el_rad: f64,
    /// Range-rate noise 1σ, m/s (used when the station measures it; left
    /// out of a file at its default).
    #[serde(
        default = "default_sigma_range_rate_mps",
        skip_serializing_if = "is_default_sigma_range_rate"
    )]
    pub sigma_range_rate_mps: f64,
    /// Elevation mask, degrees: lower measurements are rejected at stage 1.
    #[serde(default = "default_min_el_deg")]
    pub min_el_deg: f64,
    /// Largest slant range the station can measure, m (none: no limit).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_range_m: Option<f64>,
    /// Measurement rate, Hz (for the simulator).
    #[serde(default = "default_rate_hz")]
    pub rate_hz: f64,
    /// Known range bias, m, added to the predicted range (none: no bias).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub range_bias_m: Option<f64>,
    /// Known azimuth bias, rad, added to the predicted azimuth
    /// (`ascent calibrate` estimates it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub az_bias_rad: Option<f64>,
    /// Known elevation bias, rad, added to the predicted elevation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub el_bias_rad: Option<f64>,
    /// Known time-tag bias, s: tag − true reception time (a clock running
    /// ahead is positive); the prediction is made at the tag minus it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_bias_s: Option<f64>,
}

/// Largest known biases a stations file may state: far beyond any radar's
/// (a range bias of 10 km, 0.1 rad, a 10-s clock), so a typo in units is
/// caught, not applied.
pub const MAX_RANGE_BIAS_M: f64 = 1.0e4;
/// See [`MAX_RANGE_BIAS_M`].
pub const MAX_ANGLE_BIAS_RAD: f64 = 0.1;
/// See [`MAX_RANGE_BIAS_M`].
pub const MAX_TIME_BIAS_S: f64 = 10.0;

/// Longest station name, characters: names go into every stream line
/// (4096 bytes at most) and every measurement record.
pub const MAX_STATION_NAME_CHARS: usize = 64;

/// What is wrong with a station's values (see [`StationError`] for where).
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StationProblem {
    /// Empty name, longer than [`MAX_STATION_NAME_CHARS`], or one with a
    /// comma, a control character or leading/trailing blanks.
    #[error(
        "station name {0:?} is empty, longer than {MAX_STATION_NAME_CHARS} characters, \
         or has a comma, a control character or surrounding blanks"
    )]
    BadName(String),
    /// A value outside its allowed range.
    #[error("{field} = {value} is outside {allowed}")]
    OutOfRange {
        /// Field name, e.g. `lat_deg`.
        field: &'static str,
        /// The value given.
        value: f64,
        /// The allowed range, in words.
        allowed: &'static str,
    },
    /// The station measures nothing.
    #[error("the station measures none of range, azimuth, elevation, range-rate")]
    MeasuresNothing,
    /// Two stations with one name.
    #[error("station name {0:?} appears twice")]
    Duplicate(String),
}

/// A station file or table that cannot be used: where and why.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}: {}{kind}", ascent_core::place::Place(source_name, *line), station.as_ref().map(|s| format!("station {s:?}: ")).unwrap_or_default())]
pub struct StationError {
    /// The file (or other source) name.
    pub source_name: String,
    /// 1-based line (0 when no line applies).
    pub line: usize,
    /// The station concerned, when known.
    pub station: Option<String>,
    /// What is wrong.
    pub kind: StationErrorKind,
}

/// The kinds of [`StationError`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StationErrorKind {
    /// A value is invalid.
    #[error("{0}")]
    Invalid(StationProblem),
    /// The CSV header lacks a required column or has an unknown one.
    #[error("bad header: {0}")]
    Header(String),
    /// A row has the wrong number of cells.
    #[error("expected {expected} cells, found {found}")]
    CellCount {
        /// Cells in the header.
        expected: usize,
        /// Cells in the row.
        found: usize,
    },
    /// A cell that is not a number (or not a `measures` list).
    #[error("column {column}: cannot read {text:?}")]
    BadCell {
        /// Column name.
        column: String,
        /// The cell as given.
        text: String,
    },
    /// A TOML syntax or type error.
    #[error("{0}")]
    Toml(String),
    /// The file has no station.
    #[error("no station")]
    Empty,
}

fn check(
    field: &'static str,
    value: f64,
    ok: bool,
    allowed: &'static str,
) -> Result<(), StationProblem> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(StationProblem::OutOfRange {
            field,
            value,
            allowed,
        })
    }
}

impl Station {
    /// A station measuring everything, with the default noise and mask.
    pub fn new(name: &str, lat_deg: f64, lon_deg: f64, alt_m: f64) -> Self {
        Self {
            name: name.to_string(),
            lat_deg,
            lon_deg,
            alt_m,
            measures: Measures::ALL,
            sigma_range_m: DEFAULT_SIGMA_RANGE_M,
            sigma_az_rad: DEFAULT_SIGMA_AZ_RAD,
            sigma_el_rad: DEFAULT_SIGMA_EL_RAD,
            sigma_range_rate_mps: DEFAULT_SIGMA_RANGE_RATE_MPS,
            min_el_deg: DEFAULT_MIN_EL_DEG,
            max_range_m: None,
            rate_hz: DEFAULT_RATE_HZ,
            range_bias_m: None,
            az_bias_rad: None,
            el_bias_rad: None,
            time_bias_s: None,
        }
    }

    /// Checks every value's range.
    pub fn validate(&self) -> Result<(), StationProblem> {
        let n = &self.name;
        let bad_char = |c: char| c == ',' || c.is_control();
        let too_long = n.chars().nth(MAX_STATION_NAME_CHARS).is_some();
        if n.is_empty() || too_long || n.contains(bad_char) || n.trim() != n {
            return Err(StationProblem::BadName(excerpt(n, MAX_STATION_NAME_CHARS)));
        }
        check(
            "lat_deg",
            self.lat_deg,
            self.lat_deg.abs() <= 90.0,
            "[-90, 90]",
        )?;
        let lon = self.lon_deg;
        check(
            "lon_deg",
            lon,
            (-180.0..=360.0).contains(&lon),
            "[-180, 360]",
        )?;
        let alt = self.alt_m;
        check(
            "alt_m",
            alt,
            (-12_000.0..=100_000.0).contains(&alt),
            "[-12000, 100000]",
        )?;
        // Above these a station measures nothing (σ 1e308 m had had
        // every measurement rejected as not finite, 30 rad been taken).
        let sigmas = [
            (
                "sigma_range_m",
                self.sigma_range_m,
                MAX_SIGMA_RANGE_M,
                "(0, 1e5]",
            ),
            (
                "sigma_az_rad",
                self.sigma_az_rad,
                MAX_SIGMA_ANGLE_RAD,
                "(0, 0.1]",
            ),
            (
                "sigma_el_rad",
                self.sigma_el_rad,
                MAX_SIGMA_ANGLE_RAD,
                "(0, 0.1]",
            ),
            (
                "sigma_range_rate_mps",
                self.sigma_range_rate_mps,
                MAX_SIGMA_RANGE_RATE_MPS,
                "(0, 1e3]",
            ),
        ];
        for (field, sigma, most, allowed) in sigmas {
            check(field, sigma, sigma > 0.0 && sigma <= most, allowed)?;
        }
        let mask = self.min_el_deg;
        check(
            "min_el_deg",
            mask,
            (MIN_DOCUMENTED_EL_DEG..90.0).contains(&mask),
            "[-5, 90)",
        )?;
        if let Some(r) = self.max_range_m {
            check("max_range_m", r, r > 0.0, "(0, ∞)")?;
        }
        let rate_hz = self.rate_hz;
        let within = rate_hz > 0.0 && rate_hz <= MAX_RATE_HZ;
        check("rate_hz", rate_hz, within, "(0, 100]")?;
        let biases = [
            ("range_bias_m", self.range_bias_m, MAX_RANGE_BIAS_M),
            ("az_bias_rad", self.az_bias_rad, MAX_ANGLE_BIAS_RAD),
            ("el_bias_rad", self.el_bias_rad, MAX_ANGLE_BIAS_RAD),
            ("time_bias_s", self.time_bias_s, MAX_TIME_BIAS_S),
        ];
        for (field, bias, limit) in biases {
            if let Some(b) = bias {
                check(field, b, b.abs() <= limit, "the calibration limits")?;
            }
        }
        if self.measures.mask() == 0 {
            return Err(StationProblem::MeasuresNothing);
        }
        Ok(())
    }

    /// The antenna's geodetic position.
    pub fn geodetic(&self) -> Geodetic {
        Geodetic::from_degrees(self.lat_deg, self.lon_deg, self.alt_m)
    }

    /// The antenna's ECEF position, m.
    pub fn ecef_m(&self) -> Vector3<f64> {
        self.geodetic().to_ecef(&WGS84)
    }

    /// The station frame SKIP (X north, Y up, Z east).
    pub fn frame(&self) -> LocalFrame {
        LocalFrame::station(&self.geodetic(), &WGS84)
    }

    /// 1σ of observation component k (0 range m, 1 azimuth rad, 2
    /// elevation rad, 3 range-rate m/s).
    pub fn sigma(&self, k: usize) -> f64 {
        let sigmas = [
            self.sigma_range_m,
            self.sigma_az_rad,
            self.sigma_el_rad,
            self.sigma_range_rate_mps,
        ];
        sigmas.get(k).copied().unwrap_or(f64::NAN)
    }
}

/// Checks that no two stations share a name; the error names the second.
pub(crate) fn first_duplicate(stations: &[Station]) -> Option<usize> {
    let mut seen = std::collections::HashSet::new();
    stations.iter().position(|s| !seen.insert(s.name.as_str()))
}

#[cfg(test)]
#[allow(clippy::indexing_slicing)]
#[path = "station_tests.rs"]
mod tests;
