//! A scenario: everything one simulated launch depends on, as TOML
//! (`ascent scenario default` prints the default, to copy and edit).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::ascent::Guidance;
use crate::contingency::Contingency;
use crate::dispersion::Dispersion;
use crate::sensors::gnss::GnssSimConfig;
use crate::sensors::radar::{Dropout, RadarSimConfig, TimeTagFault};
use crate::sensors::SensorConfigError;
use crate::stations::default_stations;
use crate::targeting::TargetOrbit;
use crate::vehicle::Vehicle;
use ascent_radar::station::Station;
use ascent_track::{ReceiverModel, TrackConfig};
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// The launch site (geodetic WGS-84).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Site {
    /// Latitude, deg north.
    pub lat_deg: f64,
    /// Longitude, deg east.
    pub lon_deg: f64,
    /// Height above the ellipsoid, m.
    pub alt_m: f64,
}

/// Where the GNSS orbits come from.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GnssData {
    /// RINEX 3 navigation file the receiver uses (default: the built-in
    /// 2020-06-25 file of ESBC00DNK).
    pub nav_file: Option<String>,
    /// SP3 file of the true orbits (default: the built-in GRGS MGEX final
    /// of 2020-06-25).
    pub sp3_file: Option<String>,
}

/// One launch scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name, for reports.
    pub name: String,
    /// Lift-off epoch with its scale, e.g. `2020-06-25T06:00:00 UTC`.
    pub liftoff: String,
    /// Launch site.
    pub site: Site,
    /// The orbit the nominal aims at.
    pub target: TargetOrbit,
    /// The vehicle (nominal values).
    pub vehicle: Vehicle,
    /// Starting guess of the steering (solved by targeting).
    pub guidance: Guidance,
    /// Free flight kept after cutoff, s (the orbit epoch is the table's end).
    pub coast_s: f64,
    /// Dispersions of the real flight.
    #[serde(default)]
    pub dispersion: Dispersion,
    /// A stage's thrust changed in flight, on every launch's truth (none
    /// by default; `[contingency]` with `at_s`, `stage`, `thrust_rel`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contingency: Option<Contingency>,
    /// Tracking stations.
    pub stations: Vec<Station>,
    /// Radar simulation: faults, dropouts.
    #[serde(default)]
    pub radar: RadarSimConfig,
    /// Receiver simulation.
    #[serde(default)]
    pub gnss: GnssSimConfig,
    /// The filter's model of the receiver.
    #[serde(default)]
    pub receiver_model: ReceiverModel,
    /// GNSS data files.
    #[serde(default)]
    pub gnss_data: GnssData,
    /// Filter tuning.
    #[serde(default)]
    pub filter: TrackConfig,
}

/// A scenario file that cannot be used.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// TOML syntax or an unknown / mistyped key.
    #[error("{}: {message}", ascent_core::place::Place(source_name, *line))]
    Toml {
        /// The file.
        source_name: String,
        /// 1-based line of the problem (0 if unknown).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A value out of its physical range.
    #[error("{}: {problem}", ascent_core::place::Place(source_name, *line))]
    Invalid {
        /// The file.
        source_name: String,
        /// 1-based line of the value's key (0 if not found).
        line: usize,
        /// What is wrong.
        problem: ScenarioValueError,
    },
}

impl Default for Scenario {
    /// The default scenario of the brief: a Soyuz-type launch from
    /// Baikonur to 51.6°, about 200 × 240 km, with the KIK stations, GPS +
    /// GLONASS of 2020-06-25, gross errors and one station dropout.
    fn default() -> Self {
        Self {
            name: "default: Soyuz-type, Baikonur to 51.6°".into(),
            liftoff: "2020-06-25T06:00:00 UTC".into(),
            site: Site {
                lat_deg: 45.92,
                lon_deg: 63.34,
                alt_m: 90.0,
            },
            target: TargetOrbit::default(),
            vehicle: Vehicle::default(),
            guidance: Guidance {
                vertical_s: 10.0,
                pitch_at_staging_deg: 28.0,
                tangent_rate_per_s: 0.0015,
                azimuth_deg: 62.0,
            },
            coast_s: 30.0,
            dispersion: Dispersion::default(),
            contingency: None,
            stations: default_stations(),
            radar: default_radar_faults(),
            gnss: GnssSimConfig::default(),
            receiver_model: ReceiverModel::default(),
            gnss_data: GnssData::default(),
            filter: TrackConfig::default(),
        }
    }
}

/// The default scenario's radar faults: 1 % gross errors, Semipalatinsk
/// lost for 90 s, and a 1 s time-tag error at Sary-Shagan.
fn default_radar_faults() -> RadarSimConfig {
    RadarSimConfig {
        dropouts: vec![Dropout {
            station: "Semipalatinsk".into(),
            from_s: 330.0,
            to_s: 420.0,
        }],
        time_tag_faults: vec![TimeTagFault {
            station: "Sary-Shagan".into(),
            t_s: 300.0,
            error_s: 1.0,
            duration_s: 0.0,
        }],
        ..RadarSimConfig::default()
    }
}

impl Scenario {
    /// Reads a scenario from TOML; `source` names the file in errors.
    pub fn from_toml(text: &str, source: &str) -> Result<Self, ScenarioError> {
        let scenario: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Toml {
            source_name: source.to_string(),
            // Counts bytes: no assumption that the span starts on a char boundary.
            line: e.span().map_or(0, |s| {
                1 + text.bytes().take(s.start).filter(|&b| b == b'\n').count()
            }),
            message: e.message().to_string(),
        })?;
        scenario
            .validate()
            .map_err(|problem| ScenarioError::Invalid {
                source_name: source.to_string(),
                line: problem.line_in(text),
                problem,
            })?;
        Ok(scenario)
    }

    /// The scenario as TOML.
    pub fn to_toml(&self) -> Result<String, toml::ser::Error> {
        toml::to_string_pretty(self)
    }

    /// Checks values that TOML types alone do not.
    pub fn validate(&self) -> Result<(), ScenarioValueError> {
        ascent_core::time::parse_epoch(&self.liftoff)
            .map_err(|e| ScenarioValueError::Liftoff(e.to_string()))?;
        if !(-90.0..=90.0).contains(&self.site.lat_deg)
            || !self.site.lon_deg.is_finite()
            || !self.site.alt_m.is_finite()
        {
            return Err(ScenarioValueError::Site);
        }
        if !self.dispersion.is_valid() {
            return Err(ScenarioValueError::Dispersion);
        }
        if let Some(c) = &self.contingency {
            c.validate().map_err(ScenarioValueError::Contingency)?;
        }
        if !(self.coast_s.is_finite() && self.coast_s > 0.0) {
            return Err(ScenarioValueError::Coast(self.coast_s));
        }
        let horizon_s = self.filter.white_acceleration_horizon_s;
        if !(horizon_s.is_finite() && horizon_s > 0.0) {
            return Err(ScenarioValueError::Horizon(horizon_s));
        }
        for (i, s) in self.stations.iter().enumerate() {
            s.validate()
                .map_err(|problem| ScenarioValueError::Station {
                    name: s.name.clone(),
                    problem,
                })?;
            // Measurements name their station: two of one name would be
            // one station to every reader (and `process` refuses the
            // stations file `simulate` would write).
            if self.stations.iter().take(i).any(|t| t.name == s.name) {
                return Err(ScenarioValueError::StationTwice(s.name.clone()));
            }
        }
        self.radar
            .validate(&self.stations)
            .map_err(ScenarioValueError::Radar)?;
        self.gnss.validate().map_err(ScenarioValueError::Gnss)?;
        Ok(())
    }
}

/// A scenario value that the TOML types allow but a launch cannot use.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ScenarioValueError {
    /// The lift-off epoch does not parse.
    #[error("liftoff: {0}")]
    Liftoff(String),
    /// The launch site is not a place on Earth.
    #[error("site: latitude must be within ±90° and values finite")]
    Site,
    /// A dispersion σ is negative or not finite.
    #[error("dispersion: every σ must be finite and ≥ 0")]
    Dispersion,
    /// The coast after cutoff is not a positive duration.
    #[error("coast_s must be > 0 (is {0})")]
    Coast(f64),
    /// The white-acceleration model's horizon is not a positive duration.
    #[error("filter.white_acceleration_horizon_s must be > 0 (is {0})")]
    Horizon(f64),
    /// Two stations of one name.
    #[error("station {0} appears twice")]
    StationTwice(String),
    /// A station's values.
    #[error("station {name}: {problem}")]
    Station {
        /// The station.
        name: String,
        /// What is wrong.
        problem: ascent_radar::station::StationProblem,
    },
    /// A radar simulation setting.
    #[error("radar: {0}")]
    Radar(SensorConfigError),
    /// A GNSS simulation setting.
    #[error("gnss: {0}")]
    Gnss(SensorConfigError),
    /// The contingency's values.
    #[error(transparent)]
    Contingency(crate::contingency::ContingencyError),
}

impl ScenarioValueError {
    /// The line of `text` that holds the value (0 when not found): the
    /// key's line within its table, a station's `name` line, a table's
    /// header.
    pub fn line_in(&self, text: &str) -> usize {
        let station = |name: &str, nth: usize| {
            let quoted = format!("\"{name}\"");
            let mut found = text.lines().enumerate().filter(|(_, l)| {
                let l = l.trim_start();
                l.starts_with("name") && l.contains(&quoted)
            });
            found.nth(nth).map_or(0, |(i, _)| i + 1)
        };
        match self {
            Self::Liftoff(_) => key_line(text, "", "liftoff"),
            Self::Site => key_line(text, "site", ""),
            Self::Dispersion => key_line(text, "dispersion", ""),
            Self::Coast(_) => key_line(text, "", "coast_s"),
            Self::Horizon(_) => key_line(text, "filter", "white_acceleration_horizon_s"),
            Self::Station { name, .. } => station(name, 0),
            Self::StationTwice(name) => station(name, 1),
            Self::Radar(e) => sensor_line(text, "radar", &e.field),
            Self::Gnss(e) => sensor_line(text, "gnss", &e.field),
            Self::Contingency(_) => key_line(text, "contingency", ""),
        }
    }
}

/// The line of a sensor setting `field` (`gnss.rate_hz`, or a bare key of
/// `[table]`).
fn sensor_line(text: &str, table: &str, field: &str) -> usize {
    match field.rsplit_once('.') {
        Some((t, key)) => key_line(text, t, key),
        None => key_line(text, table, field),
    }
}

/// The line of `key` in `[table]` ("" for the top level), or of the
/// table's header when `key` is "" (0 when not found). Plain TOML as
/// `ascent scenario default` writes it: one key per line.
fn key_line(text: &str, table: &str, key: &str) -> usize {
    let mut current = String::new();
    for (i, line) in text.lines().enumerate() {
        let l = line.trim();
        if let Some(name) = l.strip_prefix('[').and_then(|r| r.strip_suffix(']')) {
            current = name
                .trim_matches(|c| c == '[' || c == ']')
                .trim()
                .to_string();
            if key.is_empty() && current == table {
                return i + 1;
            }
            continue;
        }
        let is_key = l
            .split_once('=')
            .is_some_and(|(k, _)| k.trim() == key && !key.is_empty());
        if current == table && is_key {
            return i + 1;
        }
    }
    0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_scenario_round_trips_through_toml() {
        let s = Scenario::default();
        let text = s.to_toml().unwrap();
        assert_eq!(Scenario::from_toml(&text, "default.toml").unwrap(), s);
    }

    /// A value the types allow but a launch cannot use is refused at its
    /// key's line (before: the file alone).
    #[test]
    fn value_errors_name_their_line() {
        let text = Scenario::default().to_toml().unwrap();
        let line_of = |needle: &str| text.lines().position(|l| l.starts_with(needle)).unwrap() + 1;
        let coast = text.replacen("coast_s = 30.0", "coast_s = -30.0", 1);
        let e = Scenario::from_toml(&coast, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with(&format!("s.toml:{}: coast_s", line_of("coast_s"))),
            "{e}"
        );
        let rate = text.replacen("rate_hz = 1.0", "rate_hz = 0.0", 1);
        assert_ne!(rate, text);
        let e = Scenario::from_toml(&rate, "s.toml")
            .unwrap_err()
            .to_string();
        let at = format!("s.toml:{}: gnss: gnss.rate_hz", line_of("rate_hz = 1.0"));
        assert!(e.starts_with(&at), "{e}");
    }

    /// Two stations of one name are refused (simulate had written a
    /// stations file that process refuses).
    #[test]
    fn two_stations_of_one_name_are_refused() {
        let mut s = Scenario::default();
        let first = s.stations.first().unwrap().name.clone();
        s.stations.get_mut(1).unwrap().name = first.clone();
        let e = s.validate().unwrap_err();
        assert_eq!(e, ScenarioValueError::StationTwice(first));
    }

    /// An array of three given four values, and a key the gate does not
    /// know, are refused with their line (both had been taken silently).
    #[test]
    fn extra_array_values_and_unknown_gate_keys_are_refused() {
        let text = Scenario::default().to_toml().unwrap();
        let four = text.replacen(
            "acceleration_sigma_rel = [",
            "acceleration_sigma_rel = [0.5, ",
            1,
        );
        let e = Scenario::from_toml(&four, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("invalid length 4") && e.starts_with("s.toml:"),
            "{e}"
        );
        let gate = text.replacen("k = 3.0", "k = 3.0\nkk = 4.0", 1);
        assert_ne!(gate, text);
        let e = Scenario::from_toml(&gate, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("kk") && e.starts_with("s.toml:"), "{e}");
    }

    /// Scenarios written before session 25 give the GNSS bias one τ.
    #[test]
    fn the_gnss_bias_takes_one_correlation_time_or_three() {
        let text = Scenario::default().to_toml().unwrap();
        let (head, rest) = text.split_once("gnss_bias_tau_s = [").unwrap();
        let (_, tail) = rest.split_once(']').unwrap();
        let with = |value: &str| format!("{head}gnss_bias_tau_s = {value}{tail}");
        let s = Scenario::from_toml(&with("3600.0"), "s.toml").unwrap();
        assert_eq!(s.filter.gnss_bias_tau_s, [3600.0; 3]);
        let s = Scenario::from_toml(&with("[1.0, 2.0, 3.0]"), "s.toml").unwrap();
        assert_eq!(s.filter.gnss_bias_tau_s, [1.0, 2.0, 3.0]);
        let e = Scenario::from_toml(&with("[1.0, 2.0]"), "s.toml").unwrap_err();
        assert!(e.to_string().contains("three"), "{e}");
    }

    #[test]
    fn unknown_keys_and_bad_values_name_the_line() {
        let text = Scenario::default()
            .to_toml()
            .unwrap()
            .replacen("coast_s", "coast_seconds", 1);
        let e = Scenario::from_toml(&text, "s.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("s.toml:") && e.contains("coast"), "{e}");
        let line = text
            .lines()
            .position(|l| l.starts_with("coast_seconds"))
            .unwrap()
            + 1;
        assert!(
            e.starts_with(&format!("s.toml:{line}:")),
            "{e} (expected line {line})"
        );
        // Lines are counted in bytes, past multi-byte text.
        let text = format!("# Байконур, 1998\n{text}");
        let e = Scenario::from_toml(&text, "s.toml").unwrap_err();
        let next = line + 1;
        assert!(e.to_string().starts_with(&format!("s.toml:{next}:")), "{e}");
        let text = Scenario::default()
            .to_toml()
            .unwrap()
            .replace("coast_s = 30.0", "coast_s = -1.0");
        assert!(Scenario::from_toml(&text, "s.toml")
            .unwrap_err()
            .to_string()
            .contains("coast_s"));
    }
}
