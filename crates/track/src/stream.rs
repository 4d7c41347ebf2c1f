//! Real-time mode (CONTRACT, "Stream records"): NDJSON measurement lines
//! in, in arrival order; out-of-order lines within a window put back in
//! time order, later ones rejected with a reason; an output record for every
//! line (a disposition or an error), a report every interval of flight
//! time, the first orbit at the end and a summary with the latency.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::config::Mode;
use crate::input::{GnssMeasurement, Measurement, Payload};
use crate::latency::LatencyHistogram;
use crate::pvt_csv::{covariance_of, PVT_COVARIANCE};
use crate::records::MeasurementRecord;
use crate::setup::Setup;
use crate::stage1::Reorder;
use crate::swap::{NominalSwap, SwapRecord};
use engine::Engine;

#[path = "stream_engine.rs"]
mod engine;
use crate::TrackError;
use ascent_core::nominal::Nominal;
use ascent_gnss::SatId;
use ascent_radar::measurement::{Origin, RadarMeasurement, COMPONENT_KEYS};
use hifitime::{Duration, Epoch};
use nalgebra::Vector3;
use serde_json::{json, Map, Value};
use std::sync::Arc;
use std::time::Instant;
use thiserror::Error;

/// Default reordering window, s of flight time.
pub const DEFAULT_WINDOW_S: f64 = 2.0;

/// Why a stream line is not a measurement: the `reason` of its `error`
/// record is this error's text.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LineError {
    /// The line is not JSON.
    #[error("not JSON: {0}")]
    NotJson(String),
    /// The line is JSON but not an object.
    #[error("not a JSON object")]
    NotObject,
    /// A required key is absent (or null).
    #[error("missing `{0}`")]
    Missing(&'static str),
    /// A number that is not one, or not finite.
    #[error("`{0}` is not a finite number")]
    NotFinite(&'static str),
    /// A key this kind of line does not have.
    #[error("unknown key `{0}`")]
    UnknownKey(String),
    /// A satellite that is not a RINEX id.
    #[error("unknown satellite {0:?}")]
    UnknownSatellite(String),
    /// A `kind` other than radar, pseudorange, pseudorange_rate, pvt.
    #[error("unknown kind {0:?}")]
    UnknownKind(String),
    /// A receiver fix's covariance given in part.
    #[error(transparent)]
    Covariance(#[from] crate::pvt_csv::PartialCovariance),
}

fn number(obj: &Map<String, Value>, key: &'static str) -> Result<Option<f64>, LineError> {
    match obj.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(v) => v
            .as_f64()
            .filter(|x| x.is_finite())
            .map(Some)
            .ok_or(LineError::NotFinite(key)),
    }
}

fn required(obj: &Map<String, Value>, key: &'static str) -> Result<f64, LineError> {
    number(obj, key)?.ok_or(LineError::Missing(key))
}

fn check_keys(obj: &Map<String, Value>, allowed: &[&str]) -> Result<(), LineError> {
    check_keys_of(obj, &[allowed])
}

/// As [`check_keys`], with the allowed keys in several lists.
fn check_keys_of(obj: &Map<String, Value>, allowed: &[&[&str]]) -> Result<(), LineError> {
    let known = |k: &str| allowed.iter().any(|list| list.contains(&k));
    match obj.keys().find(|k| !known(k)) {
        Some(k) => Err(LineError::UnknownKey(k.clone())),
        None => Ok(()),
    }
}

/// The `kind` of the stream's control record: a contingency table takes
/// over (`{"kind":"swap_nominal","t_s":..,"table":"NAME"}`, NAME one of
/// the tables the session was given).
pub const SWAP_KIND: &str = "swap_nominal";

/// A stream line: a measurement, or a nominal swap.
#[derive(Debug, Clone)]
pub enum StreamLine {
    /// A measurement.
    Measurement(Measurement),
    /// A contingency table to take over at `t_s`.
    Swap {
        /// When, s from lift-off.
        t_s: f64,
        /// The table's name.
        table: String,
    },
}

/// A line as a JSON object, with its `kind`.
fn object_of(line: &str) -> Result<(Map<String, Value>, String), LineError> {
    let value: Value = serde_json::from_str(line).map_err(|e| LineError::NotJson(e.to_string()))?;
    let Value::Object(obj) = value else {
        return Err(LineError::NotObject);
    };
    let kind = obj
        .get("kind")
        .and_then(Value::as_str)
        .ok_or(LineError::Missing("kind"))?
        .to_string();
    Ok((obj, kind))
}

/// Parses one stream line, a measurement or a swap; `t_s` is seconds from
/// `liftoff`.
pub fn parse_stream_line(
    line: &str,
    line_no: usize,
    liftoff: Epoch,
) -> Result<StreamLine, LineError> {
    let (obj, kind) = object_of(line)?;
    if kind != SWAP_KIND {
        return measurement_of(&obj, &kind, line_no, liftoff).map(StreamLine::Measurement);
    }
    check_keys(&obj, &["kind", "t_s", "table"])?;
    let table = obj
        .get("table")
        .and_then(Value::as_str)
        .ok_or(LineError::Missing("table"))?;
    Ok(StreamLine::Swap {
        t_s: required(&obj, "t_s")?,
        table: table.to_string(),
    })
}

/// Parses one stream measurement line; `t_s` is seconds from `liftoff`.
pub fn parse_line(line: &str, line_no: usize, liftoff: Epoch) -> Result<Measurement, LineError> {
    let (obj, kind) = object_of(line)?;
    measurement_of(&obj, &kind, line_no, liftoff)
}

fn measurement_of(
    obj: &Map<String, Value>,
    kind: &str,
    line_no: usize,
    liftoff: Epoch,
) -> Result<Measurement, LineError> {
    let t_s = required(obj, "t_s")?;
    let epoch = liftoff + Duration::from_seconds(t_s);
    let sat = || -> Result<SatId, LineError> {
        let text = obj
            .get("sat")
            .and_then(Value::as_str)
            .ok_or(LineError::Missing("sat"))?;
        SatId::parse(text).ok_or_else(|| LineError::UnknownSatellite(text.to_string()))
    };
    let payload = match kind {
        "radar" => {
            check_keys_of(obj, &[&["kind", "t_s", "station"], &COMPONENT_KEYS])?;
            let station = obj
                .get("station")
                .and_then(Value::as_str)
                .ok_or(LineError::Missing("station"))?;
            let origin = Origin {
                source_name: Arc::from("stream"),
                line: line_no,
            };
            let mut r = RadarMeasurement::new(epoch, station, origin);
            for (k, key) in COMPONENT_KEYS.iter().enumerate() {
                r.set(k, number(obj, key)?);
            }
            Payload::Radar(r)
        }
        "pseudorange" => {
            check_keys(obj, &["kind", "t_s", "sat", "pr_m"])?;
            Payload::Gnss(GnssMeasurement::Pseudorange {
                sat: sat()?,
                pr_m: required(obj, "pr_m")?,
            })
        }
        "pseudorange_rate" => {
            check_keys(obj, &["kind", "t_s", "sat", "prr_mps"])?;
            Payload::Gnss(GnssMeasurement::PseudorangeRate {
                sat: sat()?,
                prr_mps: required(obj, "prr_mps")?,
            })
        }
        "pvt" => {
            let keys = [
                "kind",
                "t_s",
                "x_m",
                "y_m",
                "z_m",
                "vx_mps",
                "vy_mps",
                "vz_mps",
                "sigma_pos_m",
                "sigma_vel_mps",
            ];
            let allowed: Vec<&str> = keys.iter().chain(&PVT_COVARIANCE).copied().collect();
            check_keys(obj, &allowed)?;
            let v = |k: &'static str| required(obj, k);
            let mut cov = [None; 12];
            for (slot, key) in cov.iter_mut().zip(PVT_COVARIANCE) {
                *slot = number(obj, key)?;
            }
            Payload::Gnss(GnssMeasurement::Pvt {
                r_ecef_m: Vector3::new(v("x_m")?, v("y_m")?, v("z_m")?),
                v_ecef_mps: Vector3::new(v("vx_mps")?, v("vy_mps")?, v("vz_mps")?),
                sigma_pos_m: number(obj, "sigma_pos_m")?,
                sigma_vel_mps: number(obj, "sigma_vel_mps")?,
                covariance: covariance_of(cov).map_err(LineError::Covariance)?,
            })
        }
        other => return Err(LineError::UnknownKind(other.to_string())),
    };
    Ok(Measurement {
        epoch,
        payload,
        origin: format!("stream:{line_no}"),
        fault: None,
    })
}

/// A line waiting in the reordering window.
struct Pending {
    measurement: Measurement,
    arrived: Instant,
}

impl std::borrow::Borrow<Measurement> for Pending {
    fn borrow(&self) -> &Measurement {
        &self.measurement
    }
}

/// The stream session of one mode.
pub struct StreamSession<'a> {
    tracker: Engine<'a>,
    liftoff: Epoch,
    window_s: f64,
    every_s: f64,
    /// The reordering window, the batch pipeline's own.
    order: Reorder<Pending>,
    /// Lines refused before the tracker (late, or of a kind the mode does
    /// not fuse): counted as received and rejected at stage 1.
    refused_here: usize,
    reports_sent: usize,
    next_report_s: f64,
    latencies: LatencyHistogram,
    /// From a line's release out of the reordering window to its
    /// disposition: what the line itself costs.
    processing: LatencyHistogram,
    /// The contingency tables a `swap_nominal` line may name.
    tables: &'a [(String, Nominal)],
    swaps_sent: usize,
    switches_sent: usize,
}

impl<'a> StreamSession<'a> {
    /// A session for `mode`; reports every `every_s` of flight time.
    pub fn new(
        mode: Mode,
        setup: Setup<'a>,
        window_s: f64,
        every_s: f64,
    ) -> Result<Self, TrackError> {
        let engine = Engine::one(mode, setup)?;
        Ok(Self::on(engine, setup.nominal.liftoff(), window_s, every_s))
    }

    /// A session on `tracker`, nothing received yet.
    fn on(tracker: Engine<'a>, liftoff: Epoch, window_s: f64, every_s: f64) -> Self {
        Self {
            tracker,
            liftoff,
            window_s,
            every_s,
            order: Reorder::new(window_s),
            refused_here: 0,
            reports_sent: 0,
            next_report_s: 0.0,
            latencies: LatencyHistogram::default(),
            processing: LatencyHistogram::default(),
            tables: &[],
            swaps_sent: 0,
            switches_sent: 0,
        }
    }

    /// A session whose `tables` (by name) are tracked beside the nominal
    /// as a bank ([`crate::bank`]): the reports are the table in use's, a
    /// `table_switch` record marks each change, and `swap_nominal` lines
    /// are refused.
    pub fn with_bank(
        mode: Mode,
        setup: Setup<'a>,
        tables: &'a [(String, Nominal)],
        window_s: f64,
        every_s: f64,
    ) -> Result<Self, TrackError> {
        let named: Vec<(&str, &'a Nominal)> = std::iter::once(("nominal", setup.nominal))
            .chain(tables.iter().map(|(n, t)| (n.as_str(), t)))
            .collect();
        let engine = Engine::bank(mode, setup, &named)?;
        let session = Self::on(engine, setup.nominal.liftoff(), window_s, every_s);
        Ok(Self { tables, ..session })
    }

    /// With contingency tables, by name, for `swap_nominal` lines.
    pub fn with_tables(self, tables: &'a [(String, Nominal)]) -> Self {
        Self { tables, ..self }
    }

    /// A `swap_nominal` line: the table scheduled at its time (a
    /// `swap_scheduled` record; the `swap` record follows when it is
    /// taken), or an `error` record naming the line.
    fn swap_line(&mut self, t_s: f64, name: &str, line_no: usize) -> Vec<Value> {
        let Some((name, nominal)) = self.tables.iter().find(|(n, _)| n == name) else {
            let known: Vec<&str> = self.tables.iter().map(|(n, _)| n.as_str()).collect();
            let reason = format!("no table {name:?} (known: {})", known.join(", "));
            return vec![json!({ "type": "error", "line": line_no, "reason": reason })];
        };
        let swap = NominalSwap { t_s, nominal, name };
        match self.tracker.schedule_swap(swap) {
            Ok(()) => vec![
                json!({ "type": "swap_scheduled", "line": line_no, "t_s": t_s, "table": name }),
            ],
            Err(e) => vec![json!({ "type": "error", "line": line_no, "reason": e.to_string() })],
        }
    }

    /// Takes one input line; returns the output records it gives rise to.
    pub fn line(&mut self, text: &str, line_no: usize) -> Vec<Value> {
        let arrived = Instant::now();
        let trimmed = text.trim();
        if trimmed.is_empty() {
            return Vec::new();
        }
        let m = match parse_stream_line(trimmed, line_no, self.liftoff) {
            Ok(StreamLine::Measurement(m)) => m,
            Ok(StreamLine::Swap { t_s, table }) => return self.swap_line(t_s, &table, line_no),
            Err(reason) => {
                let reason = reason.to_string();
                return vec![json!({ "type": "error", "line": line_no, "reason": reason })];
            }
        };
        let pending = Pending {
            measurement: m,
            arrived,
        };
        if !self.tracker.in_window(pending.measurement.epoch) {
            return self.handle(vec![pending]);
        }
        let mut due = Vec::new();
        if let Some(late) = self
            .order
            .push(pending.measurement.epoch, pending, &mut due)
        {
            let reason = format!(
                "late: more than {} s behind the newest time tag",
                self.window_s
            );
            let t_s = (late.measurement.epoch - self.liftoff).to_seconds();
            self.refused_here += 1;
            return vec![json!({ "type": "disposition", "line": line_no, "t_s": t_s,
                "disposition": "rejected_stage1", "reason": reason })];
        }
        self.handle(due)
    }

    /// Processes released lines, in the order given.
    fn handle(&mut self, due: Vec<Pending>) -> Vec<Value> {
        let mut out = Vec::new();
        for group in due.chunk_by(|a, b| a.measurement.epoch == b.measurement.epoch) {
            self.tracker.screen_epoch(group);
            for p in group {
                self.handle_one(p, &mut out);
            }
        }
        out
    }

    /// Processes one released line, its records appended to `out`.
    fn handle_one(&mut self, p: &Pending, out: &mut Vec<Value>) {
        let released = Instant::now();
        match self.tracker.push(&p.measurement) {
            Some(record) => {
                self.latencies.add(p.arrived.elapsed().as_secs_f64());
                self.processing.add(released.elapsed().as_secs_f64());
                out.push(disposition(&record, &p.measurement));
            }
            None => {
                self.refused_here += 1;
                out.push(not_used(&p.measurement, self.liftoff));
            }
        }
        out.extend(swap_records(self.tracker.swaps(), &mut self.swaps_sent));
        out.extend(self.new_switches());
        out.extend(self.new_reports());
    }

    /// The bank's switches since the last call, as `table_switch` records.
    fn new_switches(&mut self) -> Vec<Value> {
        let switches = self.tracker.switches();
        let out = switches
            .iter()
            .skip(self.switches_sent)
            .map(|w| json!({ "type": "table_switch", "t_s": w.t_s, "from": w.from, "to": w.to }))
            .collect();
        self.switches_sent = switches.len();
        out
    }

    fn new_reports(&mut self) -> Vec<Value> {
        let rows = self.tracker.deviations();
        let mut out = Vec::new();
        for (i, row) in rows.iter().enumerate().skip(self.reports_sent) {
            if row.t_s + 1e-9 >= self.next_report_s {
                let mut v = serde_json::to_value(row).unwrap_or(Value::Null);
                set(&mut v, "type", json!("report"));
                if let Some(impact) = self.tracker.impacts().get(i) {
                    set(&mut v, "impact", impact_json(impact));
                }
                if let Some(state) = self.tracker.latest_state() {
                    set(
                        &mut v,
                        "state",
                        serde_json::to_value(state).unwrap_or(Value::Null),
                    );
                }
                let channels = self
                    .tracker
                    .channel_health()
                    .iter()
                    .filter(|(_, st)| st.used + st.rejected + st.failed > 0)
                    .map(|(name, st)| {
                        json!({ "channel": name, "used": st.used, "rejected": st.rejected, "failed": st.failed,
                            "consecutive_rejections": st.consecutive_rejections })
                    })
                    .collect();
                set(&mut v, "channels", channels);
                out.push(v);
                self.next_report_s = row.t_s + self.every_s;
            }
        }
        self.reports_sent = rows.len();
        out
    }

    /// Ends the stream: the remaining lines, the last reports, the first
    /// orbit and the summary.
    pub fn finish(mut self) -> Result<Vec<Value>, TrackError> {
        let mut due = Vec::new();
        self.order.finish(&mut due);
        let mut out = self.handle(due);
        let sent = self.reports_sent;
        let output = self.tracker.finish()?;
        out.extend(swap_records(&output.swaps, &mut self.swaps_sent));
        for (i, row) in output.deviations.iter().enumerate().skip(sent) {
            let mut v = serde_json::to_value(row).unwrap_or(Value::Null);
            set(&mut v, "type", json!("report"));
            if let Some(impact) = output.impacts.get(i) {
                set(&mut v, "impact", impact_json(impact));
            }
            out.push(v);
        }
        if let Some(orbit) = &output.orbit {
            let mut v = serde_json::to_value(orbit).unwrap_or(Value::Null);
            set(&mut v, "type", json!("orbit"));
            out.push(v);
        }
        // Every measurement line is received, those refused before the
        // tracker too (before, `received` left them out).
        let mut counts = output.counts;
        counts.received += self.refused_here;
        counts.rejected_stage1 += self.refused_here;
        out.push(json!({
            "type": "summary", "mode": output.mode.as_str(), "measurements": counts,
            "latency_p50_ms": self.latencies.quantile_s(0.5) * 1e3,
            "latency_p99_ms": self.latencies.quantile_s(0.99) * 1e3,
            "processing_p50_ms": self.processing.quantile_s(0.5) * 1e3,
            "processing_p99_ms": self.processing.quantile_s(0.99) * 1e3,
        }));
        Ok(out)
    }
}

/// Sets `key` of a serialised record, as `v[key] = x` would (a null
/// becomes an object) but without its panic on any other value.
fn set(v: &mut Value, key: &str, x: Value) {
    if v.is_null() {
        *v = Value::Object(Map::new());
    }
    if let Some(obj) = v.as_object_mut() {
        obj.insert(key.to_string(), x);
    }
}

/// The input line a stream measurement came from.
fn line_of(m: &Measurement) -> usize {
    m.origin
        .trim_start_matches("stream:")
        .parse::<usize>()
        .unwrap_or(0)
}

/// A report's instantaneous impact point, without its repeated `t_s`.
fn impact_json(impact: &crate::impact::ImpactRow) -> Value {
    let mut v = serde_json::to_value(impact).unwrap_or(Value::Null);
    if let Value::Object(map) = &mut v {
        map.remove("t_s");
    }
    v
}

/// The swaps taken since `sent` of them were sent, as `swap` records.
fn swap_records(taken: &[SwapRecord], sent: &mut usize) -> Vec<Value> {
    let out = taken
        .iter()
        .skip(*sent)
        .map(|w| {
            let mut v = serde_json::to_value(w).unwrap_or(Value::Null);
            set(&mut v, "type", json!("swap"));
            v
        })
        .collect();
    *sent = (*sent).max(taken.len());
    out
}

/// The record of a line of a kind this mode does not fuse.
fn not_used(m: &Measurement, liftoff: Epoch) -> Value {
    json!({ "type": "disposition", "line": line_of(m), "t_s": (m.epoch - liftoff).to_seconds(),
        "kind": m.payload.kind(), "disposition": "rejected_stage1", "reason": "not_used_in_mode" })
}

fn disposition(r: &MeasurementRecord, m: &Measurement) -> Value {
    json!({ "type": "disposition", "line": line_of(m),
        "t_s": r.t_s, "channel": r.channel, "kind": r.kind, "disposition": r.disposition.as_str(),
        "reason": r.reason, "detail": r.detail, "innovation": r.innovation,
        "innovation_sigma": r.innovation_sigma, "recovery": r.recovery.map(|rule| rule.as_str()) })
}
