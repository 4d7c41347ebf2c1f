//! Fusion studies: one scenario parameter varied over a list of values,
//! a Monte Carlo at each value in each mode (CONTRACT, "Studies").
//!
//! A parameter is named by its dotted path in the scenario's TOML (what
//! `ascent scenario default` prints), e.g. `gnss.pseudorange_sigma_m`,
//! `gnss.systems`, `gnss.lock_loss_s`, `receiver_model.pseudorange_sigma_m`
//! or, into an array of tables, `stations.3.sigma_range_m`. Each value
//! string is read as the type of the value already at that key (float,
//! integer, boolean or string); the derived key [`DROP_STATION`] removes
//! one station by name (`none` keeps them all). Every value is applied and
//! the scenario validated by [`plan`] before anything runs.
//!
//! Every value is run over the same seeds: common random numbers, so the
//! dispersed vehicles are the same at every value and differences between
//! values are not buried in sampling noise.
//!
//! ```
//! use ascent_sim::scenario::Scenario;
//! use ascent_study::sweep::{plan, SweepParam};
//!
//! let param: SweepParam = "gnss.pseudorange_sigma_m=0.5,2,10".parse()?;
//! let points = plan(&Scenario::default(), &[param])?;
//! assert_eq!(points.len(), 3);
//! assert_eq!(points[2].scenario.gnss.pseudorange_sigma_m, 10.0);
//! assert_eq!(points[2].values[0], serde_json::json!(10.0));
//!
//! // An unknown key is refused with the keys that exist at that level.
//! let bad: SweepParam = "gnss.pseudorange_sigma=1,2".parse()?;
//! let e = plan(&Scenario::default(), &[bad]).unwrap_err().to_string();
//! assert!(e.contains("pseudorange_sigma_m"), "{e}");
//! # Ok::<(), ascent_study::sweep::SweepError>(())
//! ```

// Input path (issue #10): `--param` arguments and shard files reach it; no
// indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::montecarlo::{self, Accumulators, MergeError};
use ascent_sim::launch::{LaunchError, Prepared};
use ascent_sim::scenario::Scenario;
use ascent_track::Mode;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::ops::Range;
use std::str::FromStr;
use thiserror::Error;

/// The derived key that removes one station (by name) from the scenario,
/// with its radar dropouts and time-tag faults; the value `none` keeps
/// every station.
pub const DROP_STATION: &str = "drop_station";

/// Format tag of `sweep_accumulators.json`.
pub const FORMAT: &str = "ascent-sweep-accumulators/2";

/// One swept key and its values as given, e.g. from
/// `gnss.pseudorange_sigma_m=0.5,1,2`.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct SweepParam {
    /// Dotted path in the scenario's TOML, or [`DROP_STATION`].
    pub key: String,
    /// The values, as strings, in the order given.
    pub values: Vec<String>,
}

impl FromStr for SweepParam {
    type Err = SweepError;

    /// Parses `KEY=V1,V2,...`.
    fn from_str(s: &str) -> Result<Self, SweepError> {
        let syntax = |m: &str| SweepError::Syntax(format!("{s:?}: {m}"));
        let (key, list) = s
            .split_once('=')
            .ok_or_else(|| syntax("expected KEY=V1,V2,..."))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(syntax("the key is empty"));
        }
        let values: Vec<String> = list.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(String::is_empty) {
            return Err(syntax("a value is empty"));
        }
        for (i, v) in values.iter().enumerate() {
            if values.iter().take(i).any(|earlier| earlier == v) {
                return Err(syntax(&format!("value {v:?} is given twice")));
            }
        }
        Ok(Self {
            key: key.to_string(),
            values,
        })
    }
}

/// Why a sweep cannot be set up or run.
#[derive(Debug, Error)]
pub enum SweepError {
    /// `KEY=V1,V2,...` malformed.
    #[error("--param {0}")]
    Syntax(String),
    /// No parameter, or linked parameters with different value counts.
    #[error("--param: {0}")]
    Params(String),
    /// A key that the scenario does not have.
    #[error("--param {key}: no key {part:?} in {at}; valid keys there: {valid}")]
    UnknownKey {
        /// The whole key.
        key: String,
        /// The part of it not found.
        part: String,
        /// Where it was looked for (`the scenario`, or a dotted path).
        at: String,
        /// The keys (or index range) that exist there.
        valid: String,
    },
    /// A key that names a table or an array rather than a value.
    #[error("--param {key}: {at} is {what}, not a value; name one of its keys: {valid}")]
    NotAValue {
        /// The whole key.
        key: String,
        /// The path that was reached.
        at: String,
        /// `a table` or `an array`.
        what: &'static str,
        /// What can follow.
        valid: String,
    },
    /// A value of the wrong type for its key.
    #[error("--param {key}={value}: expected {expected}")]
    WrongType {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// The type of the value at the key, e.g. `a number (float)`.
        expected: String,
    },
    /// A value that the scenario's own checks refuse.
    #[error("--param {key}={value}: {message}")]
    Invalid {
        /// The key.
        key: String,
        /// The value as given.
        value: String,
        /// What the scenario check said.
        message: String,
    },
    /// The scenario could not be written as TOML.
    #[error("the scenario cannot be written as TOML: {0}")]
    Serialise(String),
    /// A value's nominal could not be prepared (targeting, GNSS data).
    #[error("{key}={value}: {source}")]
    Launch {
        /// The key.
        key: String,
        /// The value.
        value: String,
        /// Why.
        source: Box<LaunchError>,
    },
    /// Two sweep shards that do not belong together.
    #[error("cannot merge sweeps: {0}")]
    Merge(String),
}

/// One value of a sweep: the scenario to run there.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// The value of each parameter as a typed JSON value (as in
    /// `sweep.json`), in parameter order.
    pub values: Vec<Value>,
    /// The value of the first parameter as given, for labels.
    pub label: String,
    /// The scenario with the values applied and validated.
    pub scenario: Scenario,
}

/// Applies every value of `params` to `base` and validates each scenario,
/// before anything runs. Several parameters are varied together (linked):
/// point `i` takes value `i` of each, so they need as many values.
pub fn plan(base: &Scenario, params: &[SweepParam]) -> Result<Vec<SweepPoint>, SweepError> {
    let first = params
        .first()
        .ok_or_else(|| SweepError::Params("no parameter to sweep".into()))?;
    let n = first.values.len();
    for p in params {
        if p.values.len() != n {
            return Err(SweepError::Params(format!(
                "linked parameters need as many values: {} has {n}, {} has {}",
                first.key,
                p.key,
                p.values.len()
            )));
        }
        if params.iter().filter(|q| q.key == p.key).count() > 1 {
            return Err(SweepError::Params(format!("{} is given twice", p.key)));
        }
    }
    let text = base
        .to_toml()
        .map_err(|e| SweepError::Serialise(e.to_string()))?;
    let root: toml::Value =
        toml::from_str(&text).map_err(|e| SweepError::Serialise(e.to_string()))?;
    (0..n)
        .map(|i| {
            let mut doc = root.clone();
            let mut values = Vec::with_capacity(params.len());
            let mut drop = Vec::new();
            let mut described = Vec::with_capacity(params.len());
            for p in params {
                // Every parameter has n values (checked above).
                let v = p.values.get(i).ok_or_else(|| {
                    SweepError::Params(format!("{} has no value {}", p.key, i + 1))
                })?;
                if p.key == DROP_STATION {
                    values.push(json!(v));
                    drop.push(v.as_str());
                } else {
                    values.push(set_value(&mut doc, &p.key, v)?);
                }
                described.push(format!("{}={v}", p.key));
            }
            let described = described.join(", ");
            let label = first.values.get(i).cloned().unwrap_or_default();
            let mut scenario: Scenario =
                doc.try_into()
                    .map_err(|e: toml::de::Error| SweepError::Invalid {
                        key: first.key.clone(),
                        value: label.clone(),
                        message: format!("{described}: {}", e.message()),
                    })?;
            for name in drop {
                drop_station(&mut scenario, name)?;
            }
            scenario.validate().map_err(|message| SweepError::Invalid {
                key: first.key.clone(),
                value: label.clone(),
                message: format!("{described}: {message}"),
            })?;
            Ok(SweepPoint {
                values,
                label,
                scenario,
            })
        })
        .collect()
}

/// Removes station `name` and the radar faults that refer to it; `none`
/// changes nothing.
fn drop_station(s: &mut Scenario, name: &str) -> Result<(), SweepError> {
    if name == "none" {
        return Ok(());
    }
    if !s.stations.iter().any(|st| st.name == name) {
        let names: Vec<&str> = s.stations.iter().map(|st| st.name.as_str()).collect();
        return Err(SweepError::WrongType {
            key: DROP_STATION.into(),
            value: name.into(),
            expected: format!("none or a station name: {}", names.join(", ")),
        });
    }
    s.stations.retain(|st| st.name != name);
    s.radar.dropouts.retain(|d| d.station != name);
    s.radar.time_tag_faults.retain(|f| f.station != name);
    Ok(())
}

/// The keys of a table, comma-separated, for messages.
fn keys_of(t: &toml::map::Map<String, toml::Value>) -> String {
    t.keys().map(String::as_str).collect::<Vec<_>>().join(", ")
}

/// Sets the value at dotted path `key` of `doc` from `text`, read as the
/// type already there; returns it as JSON.
pub fn set_value(doc: &mut toml::Value, key: &str, text: &str) -> Result<Value, SweepError> {
    let parts: Vec<&str> = key.split('.').collect();
    let mut at = doc;
    let mut path = String::new();
    for part in &parts {
        let here = if path.is_empty() {
            "the scenario".to_string()
        } else {
            path.clone()
        };
        at = match at {
            toml::Value::Table(t) => {
                let mut valid = keys_of(t);
                if path.is_empty() {
                    valid.push_str(&format!(" (or the derived key {DROP_STATION})"));
                }
                t.get_mut(*part).ok_or_else(|| SweepError::UnknownKey {
                    key: key.into(),
                    part: (*part).into(),
                    at: here,
                    valid,
                })?
            }
            toml::Value::Array(a) => {
                let len = a.len();
                let valid = if len == 0 {
                    "none (the array is empty)".to_string()
                } else {
                    format!("an index 0 to {}", len - 1)
                };
                match part.parse::<usize>().ok().and_then(|i| a.get_mut(i)) {
                    Some(v) => v,
                    None => {
                        return Err(SweepError::UnknownKey {
                            key: key.into(),
                            part: (*part).into(),
                            at: here,
                            valid,
                        })
                    }
                }
            }
            _ => {
                return Err(SweepError::UnknownKey {
                    key: key.into(),
                    part: (*part).into(),
                    at: here,
                    valid: "none (it is a value)".into(),
                })
            }
        };
        if !path.is_empty() {
            path.push('.');
        }
        path.push_str(part);
    }
    let wrong = |expected: &str| SweepError::WrongType {
        key: key.into(),
        value: text.into(),
        expected: expected.into(),
    };
    let (new, out) = match at {
        toml::Value::Float(_) => {
            let x: f64 = text
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| wrong("a finite number (float)"))?;
            (toml::Value::Float(x), json!(x))
        }
        toml::Value::Integer(_) => {
            let x: i64 = text.parse().map_err(|_| wrong("an integer"))?;
            (toml::Value::Integer(x), json!(x))
        }
        toml::Value::Boolean(_) => {
            let x: bool = text.parse().map_err(|_| wrong("true or false"))?;
            (toml::Value::Boolean(x), json!(x))
        }
        toml::Value::String(_) => (toml::Value::String(text.into()), json!(text)),
        toml::Value::Datetime(_) => {
            let d = text.parse().map_err(|_| wrong("a TOML date-time"))?;
            (toml::Value::Datetime(d), json!(text))
        }
        toml::Value::Table(t) => {
            return Err(SweepError::NotAValue {
                key: key.into(),
                at: path,
                what: "a table",
                valid: keys_of(t),
            })
        }
        toml::Value::Array(a) => {
            return Err(SweepError::NotAValue {
                key: key.into(),
                at: path,
                what: "an array",
                valid: if a.is_empty() {
                    "none (the array is empty)".into()
                } else {
                    format!("an index 0 to {}", a.len() - 1)
                },
            })
        }
    };
    *at = new;
    Ok(out)
}

/// A sweep's result, whole or one shard's (`sweep_accumulators.json`):
/// the Monte Carlo accumulators of every value.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepAccumulators {
    /// [`FORMAT`].
    pub format: String,
    /// The swept parameters (the first names the sweep).
    pub params: Vec<SweepParam>,
    /// Per value, the typed value of each parameter.
    pub values: Vec<Vec<Value>>,
    /// Per value, its Monte Carlo accumulators.
    pub points: Vec<Accumulators>,
}

/// Runs a Monte Carlo over `seeds` in `modes` at every point, the same
/// seeds at each (common random numbers). Every point's nominal is
/// prepared before the first launch, so a value whose nominal cannot be
/// targeted fails the sweep before any run. `on_done` is called after
/// each launch, `points.len() · seeds.len()` times in all.
pub fn run(
    params: &[SweepParam],
    points: &[SweepPoint],
    seeds: Range<u64>,
    modes: &[Mode],
    on_done: &(dyn Fn() + Sync),
) -> Result<SweepAccumulators, SweepError> {
    let key = params.first().map_or(String::new(), |p| p.key.clone());
    let prepared = points
        .iter()
        .map(|p| {
            Prepared::new(&p.scenario).map_err(|source| SweepError::Launch {
                key: key.clone(),
                value: p.label.clone(),
                source: Box::new(source),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let accs = prepared
        .iter()
        .map(|p| montecarlo::run(p, seeds.clone(), modes, on_done))
        .collect();
    Ok(SweepAccumulators {
        format: FORMAT.to_string(),
        params: params.to_vec(),
        values: points.iter().map(|p| p.values.clone()).collect(),
        points: accs,
    })
}

/// Merges two shards of one sweep (same parameters and values): the
/// statistics of both seed sets at every value.
pub fn merge(
    a: &SweepAccumulators,
    b: &SweepAccumulators,
) -> Result<SweepAccumulators, SweepError> {
    for x in [a, b] {
        if x.format != FORMAT {
            return Err(SweepError::Merge(format!(
                "not a sweep accumulator file of format {FORMAT} (found {:?})",
                x.format
            )));
        }
    }
    if a.params != b.params || a.values != b.values || a.points.len() != b.points.len() {
        return Err(SweepError::Merge(
            "the shards sweep different parameters or values".into(),
        ));
    }
    let points = a
        .points
        .iter()
        .zip(&b.points)
        .map(|(x, y)| montecarlo::merge(x, y))
        .collect::<Result<Vec<_>, MergeError>>()
        .map_err(|e| SweepError::Merge(e.to_string()))?;
    Ok(SweepAccumulators {
        points,
        ..a.clone()
    })
}

impl SweepAccumulators {
    /// The first parameter's key.
    pub fn key(&self) -> &str {
        self.params.first().map_or("", |p| p.key.as_str())
    }

    /// The first parameter's values as given, for labels.
    pub fn labels(&self) -> Vec<String> {
        self.params.first().map_or(Vec::new(), |p| p.values.clone())
    }

    /// The first parameter's values as numbers, when every one is a number.
    pub fn numeric_values(&self) -> Option<Vec<f64>> {
        self.values
            .iter()
            .map(|v| v.first().and_then(Value::as_f64))
            .collect()
    }

    /// The modes, in the order run.
    pub fn modes(&self) -> Vec<Mode> {
        self.points
            .first()
            .map_or(Vec::new(), |a| a.modes.iter().map(|m| m.mode).collect())
    }

    /// Launches per value.
    pub fn runs(&self) -> u64 {
        self.points.first().map_or(0, Accumulators::seed_count)
    }

    /// Per value, one mode's cutoff position RMS (m) and σ of the apogee
    /// height error (km) over runs; `None` where not defined.
    pub fn curve(&self, mode: Mode) -> Curve {
        let mut c = Curve::default();
        for acc in &self.points {
            let s = montecarlo::stats(acc);
            let m = s.mode(mode);
            c.position_rms_m
                .push(m.and_then(|m| m.cutoff.position_rms_m));
            c.velocity_rms_mps
                .push(m.and_then(|m| m.cutoff.velocity_rms_mps));
            c.sigma_hmax_km.push(m.and_then(|m| m.table6.std.hmax_km));
            c.position_bound_m
                .push(m.and_then(|m| m.cutoff.position_bound_m));
        }
        c
    }

    /// The contract's `sweep.json`: `param`, `values` (typed), and under
    /// `modes`, per mode, the `stats.json` object of that mode at each
    /// value; also `runs` (per value), `seeds`, and `linked` (the other
    /// parameters varied together, if any).
    pub fn to_json(&self) -> Value {
        let mut modes = serde_json::Map::new();
        let stats: Vec<_> = self.points.iter().map(montecarlo::stats).collect();
        for mode in self.modes() {
            let per_value: Vec<Value> = stats
                .iter()
                .map(|s| {
                    let m = s.mode(mode).map(serde_json::to_value);
                    m.and_then(Result::ok).unwrap_or(Value::Null)
                })
                .collect();
            modes.insert(mode.as_str().to_string(), Value::Array(per_value));
        }
        let column = |k: usize| -> Vec<Value> {
            self.values
                .iter()
                .map(|v| v.get(k).cloned().unwrap_or(Value::Null))
                .collect()
        };
        let linked: Vec<Value> = self
            .params
            .iter()
            .enumerate()
            .skip(1)
            .map(|(k, p)| json!({ "param": p.key, "values": column(k) }))
            .collect();
        json!({
            "param": self.key(),
            "values": column(0),
            "linked": linked,
            "scenario": self.points.first().map(|a| a.scenario.clone()),
            "runs": self.runs(),
            "seeds": self.points.first().map(|a| a.seeds.clone()),
            "modes": modes,
        })
    }
}

/// One mode's accuracy against the swept value.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Curve {
    /// RMS over runs of the position error at cutoff, m.
    pub position_rms_m: Vec<Option<f64>>,
    /// RMS over runs of the velocity error at cutoff, m/s.
    pub velocity_rms_mps: Vec<Option<f64>>,
    /// Standard deviation over runs of the apogee height error, km.
    pub sigma_hmax_km: Vec<Option<f64>>,
    /// √ of the mean posterior Cramér–Rao bound of the cutoff position, m,
    /// where computed.
    pub position_bound_m: Vec<Option<f64>>,
}

#[cfg(test)]
#[allow(clippy::indexing_slicing)]
mod tests {
    use super::*;

    fn one(s: &str) -> Result<Vec<SweepPoint>, SweepError> {
        plan(&Scenario::default(), &[s.parse()?])
    }

    #[test]
    fn parses_key_and_values() {
        let p: SweepParam = "gnss.systems = G, GR".parse().unwrap();
        assert_eq!(p.key, "gnss.systems");
        assert_eq!(p.values, ["G", "GR"]);
        for bad in ["gnss.systems", "=1,2", "a=1,,2", "a=1,1"] {
            assert!(matches!(
                bad.parse::<SweepParam>(),
                Err(SweepError::Syntax(_))
            ));
        }
    }

    #[test]
    fn floats_strings_booleans_and_nested_keys() {
        let pts = one("gnss.pseudorange_sigma_m=0.5,1,10").unwrap();
        let v: Vec<f64> = pts
            .iter()
            .map(|p| p.scenario.gnss.pseudorange_sigma_m)
            .collect();
        assert_eq!(v, [0.5, 1.0, 10.0]);
        // Everything else unchanged.
        let mut back = pts[1].scenario.clone();
        back.gnss.pseudorange_sigma_m = Scenario::default().gnss.pseudorange_sigma_m;
        assert_eq!(back, Scenario::default());
        assert_eq!(pts[1].values, [json!(1.0)]);

        let pts = one("gnss.systems=G,GR").unwrap();
        assert_eq!(pts[0].scenario.gnss.systems, "G");
        assert_eq!(pts[0].values, [json!("G")]);

        let pts = one("gnss.ionosphere=false,true").unwrap();
        assert!(!pts[0].scenario.gnss.ionosphere);
        assert_eq!(pts[0].values, [json!(false)]);

        // Two levels down, and into an array of tables.
        let pts = one("gnss.clock.initial_bias_m=0,100").unwrap();
        assert_eq!(pts[1].scenario.gnss.clock.initial_bias_m, 100.0);
        let pts = one("stations.2.sigma_range_m=20,200").unwrap();
        assert_eq!(pts[1].scenario.stations[2].sigma_range_m, 200.0);
        assert_eq!(pts[1].scenario.stations[1].sigma_range_m, 60.0);
        let pts = one("stations.0.measures.range=false").unwrap();
        assert!(!pts[0].scenario.stations[0].measures.range);
    }

    #[test]
    fn unknown_keys_name_the_valid_ones() {
        let e = one("gnss.pseudorange_sigma=1").unwrap_err().to_string();
        assert!(
            e.contains("\"pseudorange_sigma\"")
                && e.contains("in gnss")
                && e.contains("pseudorange_sigma_m"),
            "{e}"
        );
        let e = one("gnsss.systems=G").unwrap_err().to_string();
        assert!(e.contains("the scenario") && e.contains("gnss, "), "{e}");
        assert!(e.contains(DROP_STATION), "{e}");
        let e = one("stations.8.rate_hz=1").unwrap_err().to_string();
        assert!(e.contains("index 0 to 7"), "{e}");
        let e = one("stations.x.rate_hz=1").unwrap_err().to_string();
        assert!(e.contains("index 0 to 7"), "{e}");
        let e = one("gnss.clock=1").unwrap_err().to_string();
        assert!(
            e.contains("gnss.clock is a table") && e.contains("initial_bias_m"),
            "{e}"
        );
        let e = one("stations=1").unwrap_err().to_string();
        assert!(e.contains("is an array"), "{e}");
        let e = one("coast_s.x=1").unwrap_err().to_string();
        assert!(e.contains("it is a value"), "{e}");
    }

    #[test]
    fn wrong_types_and_invalid_values_are_refused() {
        let e = one("gnss.pseudorange_sigma_m=1,two")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "--param gnss.pseudorange_sigma_m=two: expected a finite number (float)"
        );
        let e = one("gnss.ionosphere=yes").unwrap_err().to_string();
        assert!(e.contains("true or false"), "{e}");
        let e = one("coast_s=nan").unwrap_err().to_string();
        assert!(e.contains("finite"), "{e}");
        // Typed right, but the scenario's own checks refuse it.
        let e = one("coast_s=10,-1").unwrap_err().to_string();
        assert!(e.contains("coast_s=-1") && e.contains("> 0"), "{e}");
    }

    #[test]
    fn drop_station_removes_it_and_its_faults() {
        let pts = one("drop_station=none,Semipalatinsk").unwrap();
        assert_eq!(pts[0].scenario, Scenario::default());
        let s = &pts[1].scenario;
        assert_eq!(s.stations.len(), 7);
        assert!(s.stations.iter().all(|st| st.name != "Semipalatinsk"));
        assert!(s.radar.dropouts.is_empty());
        let e = one("drop_station=Moscow").unwrap_err().to_string();
        assert!(e.contains("Baikonur"), "{e}");
    }

    #[test]
    fn linked_parameters_vary_together() {
        let params: Vec<SweepParam> = [
            "gnss.pseudorange_sigma_m=1,5",
            "receiver_model.pseudorange_sigma_m=2,6",
        ]
        .iter()
        .map(|s| s.parse().unwrap())
        .collect();
        let pts = plan(&Scenario::default(), &params).unwrap();
        assert_eq!(pts[1].scenario.gnss.pseudorange_sigma_m, 5.0);
        assert_eq!(pts[1].scenario.receiver_model.pseudorange_sigma_m, 6.0);
        assert_eq!(pts[1].values, [json!(5.0), json!(6.0)]);
        let params: Vec<SweepParam> = ["coast_s=1,5", "gnss.rate_hz=1"]
            .iter()
            .map(|s| s.parse().unwrap())
            .collect();
        assert!(matches!(
            plan(&Scenario::default(), &params),
            Err(SweepError::Params(_))
        ));
    }
}
