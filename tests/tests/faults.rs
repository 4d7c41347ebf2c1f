//! Fault scenarios (issue #10): a station lost mid-flight, all radar lost
//! for 60 s, GNSS lock lost for 20 s at each staging, a station with a 1 km
//! range bias, a 1 s time-tag error, duplicate and out-of-order time tags,
//! NaN in a field and a measurement from an unknown station.
//!
//! Each fault is injected into one simulated launch of the default scenario
//! (its own dropout and time-tag fault removed, its 1 % gross errors kept)
//! by editing the measurement list before tracking — the most direct way to
//! put exactly that fault in front of the pipeline. In each scenario:
//! - the run completes;
//! - every input measurement of a kind the mode fuses has exactly one
//!   record, in input order, with a disposition;
//! - the faulty measurements are rejected with the expected reason where
//!   one is expected;
//! - the estimate recovers: the first report at or after the fault's end
//!   from which the true deviation is inside 3σ on every NSSK position axis
//!   at ≥ 95 % of the later reports comes within the bound stated on each
//!   test (measured values and bounds: docs/reliability.md).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::{Launch, Prepared};
use ascent_sim::scenario::Scenario;
use ascent_track::records::{DeviationRow, DispositionKind, MeasurementRecord};
use ascent_track::{track, GnssMeasurement, Measurement, Mode, Payload, TrackConfig, TrackOutput};
use hifitime::Duration;
use std::sync::OnceLock;

/// The seed of every scenario's launch.
const SEED: u64 = 7;

/// Fraction of the reports after recovery that must have the truth inside
/// 3σ on all three axes (three axes at 99.73 % each give 99.2 %; the margin
/// covers the few reports a short tail holds).
const INSIDE_FRACTION: f64 = 0.95;

/// The default scenario without its own dropout and time-tag fault.
fn prepared() -> &'static Prepared {
    static P: OnceLock<Prepared> = OnceLock::new();
    P.get_or_init(|| {
        let mut s = Scenario::default();
        s.radar.dropouts.clear();
        s.radar.time_tag_faults.clear();
        Prepared::new(&s).unwrap()
    })
}

/// One launch with radar only (no GNSS simulated: faster).
fn radar_launch() -> &'static Launch {
    static L: OnceLock<Launch> = OnceLock::new();
    L.get_or_init(|| prepared().simulate_sensors(SEED, false).unwrap())
}

/// One launch with radar and GNSS.
fn full_launch() -> &'static Launch {
    static L: OnceLock<Launch> = OnceLock::new();
    L.get_or_init(|| prepared().simulate(SEED).unwrap())
}

fn t_of(m: &Measurement) -> f64 {
    prepared().nominal.t_s(m.epoch)
}

fn station_of(m: &Measurement) -> Option<&str> {
    match &m.payload {
        Payload::Radar(r) => Some(r.station.as_str()),
        _ => None,
    }
}

fn takes(mode: Mode, m: &Measurement) -> bool {
    matches!(
        (mode, &m.payload),
        (_, Payload::Radar(_))
            | (Mode::Loose, Payload::Gnss(GnssMeasurement::Pvt { .. }))
            | (
                Mode::Tight,
                Payload::Gnss(GnssMeasurement::Pseudorange { .. })
                    | Payload::Gnss(GnssMeasurement::PseudorangeRate { .. })
            )
    )
}

/// The scenario's filter set-up with a report every second, so that
/// recovery times are resolved to 1 s rather than the default 10 s.
fn config() -> &'static TrackConfig {
    static C: OnceLock<TrackConfig> = OnceLock::new();
    C.get_or_init(|| TrackConfig {
        report_interval_s: 1.0,
        ..prepared().scenario.filter
    })
}

/// A run's output and, for each input, the index of its record.
struct Run {
    out: TrackOutput,
    record_of: Vec<Option<usize>>,
}

impl Run {
    /// The record of input `i` (one the mode fuses).
    fn record(&self, i: usize) -> &MeasurementRecord {
        &self.out.measurements[self.record_of[i].unwrap()]
    }

    /// The records of the inputs `pick` selects among those the mode fuses.
    fn records<'a>(
        &'a self,
        inputs: &'a [Measurement],
        pick: impl Fn(usize, &Measurement) -> bool + 'a,
    ) -> impl Iterator<Item = &'a MeasurementRecord> + 'a {
        (0..inputs.len())
            .filter(move |&i| self.record_of[i].is_some() && pick(i, &inputs[i]))
            .map(|i| self.record(i))
    }
}

/// Tracks `inputs` against `launch`'s truth and checks that every input
/// the mode fuses has exactly one record (the records come in processing
/// order: each input is labelled to find its own).
fn track_run(mode: Mode, launch: &Launch, inputs: &[Measurement]) -> Run {
    let labelled: Vec<Measurement> = inputs
        .iter()
        .enumerate()
        .map(|(i, m)| Measurement {
            origin: format!("{}#{i}", m.origin),
            ..m.clone()
        })
        .collect();
    let mut setup = prepared().setup(Some(&launch.truth), true);
    setup.config = config();
    let out = track(mode, setup, &labelled).expect("the run completes");
    let mut record_of = vec![None; inputs.len()];
    for (k, r) in out.measurements.iter().enumerate() {
        let i: usize = r.origin.rsplit('#').next().unwrap().parse().unwrap();
        assert!(record_of[i].is_none(), "{mode}: two records for input {i}");
        record_of[i] = Some(k);
    }
    let taken = inputs.iter().filter(|m| takes(mode, m)).count();
    assert_eq!(out.measurements.len(), taken, "{mode}: one record each");
    assert_eq!(out.counts.received, taken);
    let c = out.counts;
    assert_eq!(c.received, c.used + c.rejected_stage1 + c.rejected_stage2);
    for (i, m) in inputs.iter().enumerate() {
        let Some(k) = record_of[i] else {
            assert!(!takes(mode, m), "{mode}: input {i} has no record");
            continue;
        };
        let r = &out.measurements[k];
        assert_eq!(r.kind, m.payload.kind());
        assert_eq!(r.t_s, t_of(m), "{mode}: input {i}");
        // The covariance never failed on the way.
        assert!(!r.reason.ends_with("not_spd"), "{mode}: {r:?}");
        match r.disposition {
            DispositionKind::Used => assert!(r.reason.is_empty()),
            _ => assert!(!r.reason.is_empty(), "a rejection has a reason: {r:?}"),
        }
    }
    Run { out, record_of }
}

fn inside_3_sigma(r: &DeviationRow) -> bool {
    r.truth_within_sigmas(3.0).unwrap()
}

/// Seconds from `from_s` to the first report at or after it that is
/// inside 3σ and from which ≥ [`INSIDE_FRACTION`] of the reports are;
/// `None` if there is none.
fn recovery_s(out: &TrackOutput, from_s: f64) -> Option<f64> {
    let rows: Vec<&DeviationRow> = out.deviations.iter().filter(|r| r.t_s >= from_s).collect();
    (0..rows.len()).find_map(|i| {
        let later = &rows[i..];
        let inside = later.iter().filter(|r| inside_3_sigma(r)).count();
        (inside_3_sigma(rows[i]) && inside as f64 >= INSIDE_FRACTION * later.len() as f64)
            .then(|| rows[i].t_s - from_s)
    })
}

/// Fraction of all reports with the truth inside 3σ.
fn inside_fraction(out: &TrackOutput) -> f64 {
    let n = out.deviations.len();
    out.deviations.iter().filter(|r| inside_3_sigma(r)).count() as f64 / n as f64
}

/// Asserts recovery from `from_s` within `bound_s` and prints what it was.
fn assert_recovers(name: &str, out: &TrackOutput, from_s: f64, bound_s: f64) -> f64 {
    let rec = recovery_s(out, from_s);
    eprintln!(
        "{name} ({}): recovered {rec:?} s after {from_s} s (bound {bound_s} s); {:.1} % of all \
         reports inside 3σ; {:?}; guard fired at {:?}",
        out.mode,
        100.0 * inside_fraction(out),
        out.counts,
        out.recoveries
    );
    let rec = rec.unwrap_or_else(|| panic!("{name}: no recovery after {from_s} s"));
    assert!(
        rec <= bound_s,
        "{name}: recovery {rec} s > {bound_s} s after {from_s} s"
    );
    assert_guard_recorded(out);
    rec
}

/// Every firing of the guard is on the measurement that tripped it, with
/// its rule and channel.
fn assert_guard_recorded(out: &TrackOutput) {
    let marked: Vec<_> = out
        .measurements
        .iter()
        .filter(|m| m.recovery.is_some())
        .collect();
    assert_eq!(marked.len(), out.recoveries.len(), "{:?}", out.recoveries);
    for (m, r) in marked.iter().zip(&out.recoveries) {
        assert_eq!(m.recovery, Some(r.rule));
        assert_eq!(m.channel, r.channel);
        assert!((m.t_s - r.t_s).abs() < 1e-6, "{} vs {}", m.t_s, r.t_s);
    }
}

fn shift(m: &mut Measurement, s: f64) {
    m.epoch += Duration::from_seconds(s);
    if let Payload::Radar(r) = &mut m.payload {
        r.epoch = m.epoch;
    }
}

/// Radar measurements per station, for choosing whom to fault.
fn busiest_station(launch: &Launch, from_s: f64, to_s: f64) -> String {
    let mut counts: std::collections::BTreeMap<&str, usize> = Default::default();
    for m in &launch.measurements {
        let t = t_of(m);
        if let (Some(s), true) = (station_of(m), (from_s..to_s).contains(&t)) {
            *counts.entry(s).or_default() += 1;
        }
    }
    eprintln!("radar measurements per station in [{from_s}, {to_s}) s: {counts:?}");
    counts
        .into_iter()
        .max_by_key(|(_, n)| *n)
        .map(|(s, _)| s.to_string())
        .unwrap()
}

/// No fault injected: the reference for the others (recovery within 10 s
/// of lift-off asserted; measured 0 s).
#[test]
fn baseline_is_consistent() {
    let launch = radar_launch();
    let run = track_run(Mode::Radar, launch, &launch.measurements);
    let out = &run.out;
    assert_recovers("baseline", out, 0.0, 10.0);
}

/// Azimuth error of the gross first measurement, rad (50σ of the default
/// stations' 1.5 mrad: a gross error of the scenario's 30–100σ kind).
const GROSS_FIRST_AZ_RAD: f64 = 0.075;

/// The very first radar measurement carries a 50σ azimuth error. One
/// measurement cannot tell it from a wrong prior: acquisition takes it in
/// as the mixture of both explanations and says so in its record. Radar
/// mode. Asserted: the next 30 s lose no more good measurements than the
/// launch without the fault, and the estimate is inside 3σ from the first
/// report after the second measurement on (measured: recovery 0 s). Taken
/// in whole, as before, it cost the next four good rows and a report with
/// NEES 2004 (default launch, seed 16).
#[test]
fn a_gross_error_in_the_very_first_measurement() {
    let launch = radar_launch();
    let first = launch
        .measurements
        .iter()
        .position(|m| station_of(m).is_some())
        .unwrap();
    let mut inputs = launch.measurements.clone();
    if let Payload::Radar(r) = &mut inputs[first].payload {
        *r.az_rad.as_mut().unwrap() += GROSS_FIRST_AZ_RAD;
    }
    inputs[first].fault = Some(true);
    let t0 = t_of(&inputs[first]);
    let faulted = track_run(Mode::Radar, launch, &inputs);
    let clean = track_run(Mode::Radar, launch, &launch.measurements);
    let record = faulted.record(first);
    assert_eq!(record.disposition, DispositionKind::Used, "{record:?}");
    assert!(record.detail.starts_with("acquisition:"), "{record:?}");
    let good_lost = |run: &Run| {
        let later = |i: usize, m: &Measurement| i != first && (t0..t0 + 30.0).contains(&t_of(m));
        run.records(&inputs, later)
            .filter(|r| r.disposition != DispositionKind::Used && r.gross != Some(true))
            .count()
    };
    let (lost, lost_clean) = (good_lost(&faulted), good_lost(&clean));
    eprintln!(
        "good measurements rejected over the next 30 s: {lost} (without the fault {lost_clean})"
    );
    assert!(lost <= lost_clean, "{lost} > {lost_clean}");
    let second = inputs[first + 1..]
        .iter()
        .find(|m| station_of(m).is_some())
        .unwrap();
    assert_recovers("gross first measurement", &faulted.out, t_of(second), 1.0);
}

/// The station with the most data between 200 and 300 s is lost at 200 s
/// for the rest of the flight. Radar mode; recovery within 30 s of the loss
/// asserted (measured: see docs/reliability.md).
#[test]
fn a_station_lost_mid_flight() {
    let launch = radar_launch();
    let lost = busiest_station(launch, 200.0, 300.0);
    let inputs: Vec<Measurement> = launch
        .measurements
        .iter()
        .filter(|m| !(station_of(m) == Some(lost.as_str()) && t_of(m) >= 200.0))
        .cloned()
        .collect();
    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    assert!(!out
        .measurements
        .iter()
        .any(|r| r.channel == format!("radar:{lost}") && r.t_s >= 200.0));
    assert_recovers("station lost", out, 200.0, 30.0);
}

/// Every radar measurement between 200 and 260 s is lost. Radar mode;
/// recovery within 30 s of the outage's end asserted.
#[test]
fn all_radar_lost_for_60_s() {
    let launch = radar_launch();
    let inputs: Vec<Measurement> = launch
        .measurements
        .iter()
        .filter(|m| !(200.0..260.0).contains(&t_of(m)))
        .cloned()
        .collect();
    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    // The σ grows over the outage and the truth stays inside it.
    let at = |t: f64| out.deviations.iter().find(|r| r.t_s == t).unwrap();
    assert!(at(250.0).sx_m > at(200.0).sx_m);
    assert_recovers("all radar lost", out, 260.0, 30.0);
}

/// The scenario's receiver loses lock for 20 s at each stage separation
/// (`gnss.lock_loss_s = 20`, the default): no GNSS measurement then. Tight
/// and loose modes; recovery within 20 s of each lock loss's end asserted.
#[test]
fn gnss_lock_lost_for_20_s_at_each_staging() {
    let launch = full_launch();
    let staging: Vec<f64> = launch
        .events
        .iter()
        .filter(|e| e.name.contains("separation"))
        .map(|e| e.t_s)
        .collect();
    assert!(!staging.is_empty());
    assert_eq!(prepared().scenario.gnss.lock_loss_s, 20.0);
    for &s in &staging {
        assert!(!launch
            .measurements
            .iter()
            .any(|m| station_of(m).is_none() && (s..s + 20.0).contains(&t_of(m))));
    }
    for mode in [Mode::Tight, Mode::Loose] {
        let run = track_run(mode, launch, &launch.measurements);
        let out = &run.out;
        for &s in &staging {
            assert_recovers(&format!("lock lost at {s:.1} s"), out, s + 20.0, 20.0);
        }
    }
}

/// `station`'s ranges carry 1 km more than the truth (17σ; the filter
/// does not know the bias). Radar mode. Returns the recovery time from
/// `from_s` and the fraction of the biased measurements rejected.
fn range_bias(station: &str, from_s: f64, bound_s: f64) -> (f64, f64) {
    let launch = radar_launch();
    let mut inputs = launch.measurements.clone();
    for m in &mut inputs {
        let t = t_of(m);
        if let Payload::Radar(r) = &mut m.payload {
            if r.station == station && t >= from_s {
                if let Some(range) = &mut r.range_m {
                    *range += 1000.0;
                }
            }
        }
    }
    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    let biased = |_: usize, m: &Measurement| station_of(m) == Some(station) && t_of(m) >= from_s;
    let recs: Vec<_> = run.records(&inputs, biased).collect();
    let rejected = recs
        .iter()
        .filter(|r| r.disposition == DispositionKind::RejectedStage2)
        .count() as f64
        / recs.len() as f64;
    eprintln!(
        "{station}: {:.1} % of {} biased rejected",
        100.0 * rejected,
        recs.len()
    );
    let rec = assert_recovers(&format!("range bias at {station}"), out, from_s, bound_s);
    (rec, rejected)
}

/// Sary-Shagan's ranges are 1 km long from 150 s on, when three other
/// stations see the vehicle: its ranges are rejected at stage 2 (≥ 90 %
/// asserted) and the estimate stays consistent (recovery within 10 s
/// asserted).
#[test]
fn a_station_with_a_1_km_range_bias_among_others() {
    let (_, rejected) = range_bias("Sary-Shagan", 150.0, 10.0);
    assert!(rejected >= 0.9, "{rejected}");
}

/// Baikonur's ranges are 1 km long over the whole flight. For the first
/// tens of seconds it alone sees the vehicle, and a bias along its line of
/// sight is unobservable: the estimate follows it outside 3σ until other
/// stations disagree. Measured 177 s with the isotropic 0.3 m/s², τ = 60 s
/// model, 264 s with the thrust-scaled one (less process noise: the wrong
/// estimate is held longer); recovery within 300 s of lift-off asserted.
#[test]
fn a_station_with_a_1_km_range_bias_alone_at_liftoff() {
    range_bias("Baikonur", 0.0, 300.0);
}

/// One station's time tags are 1 s late for 30 s (250–280 s): a station
/// clock error, each measurement arriving where it was taken, first among
/// the same-time measurements of the other stations (one source in arrival
/// order). Radar mode. The 2 s reordering window of stage 1 puts each one
/// after the others' (before this fix, each moved the filter 1 s ahead and
/// the four good measurements behind it were rejected as `time_reversed`:
/// 60 good ones lost, 2 faulty ones used, the lock-out guard fired twice).
/// Asserted: no good measurement rejected as `time_reversed`, the guard
/// never fires, ≥ 80 % of the faulty ones rejected at stage 2, recovery
/// within 10 s of the fault's end.
#[test]
fn a_1_s_time_tag_error() {
    let launch = radar_launch();
    busiest_station(launch, 250.0, 280.0);
    // The station heard first at each time tag: the others with that tag
    // arrive after its wrongly tagged measurement.
    let first = launch
        .measurements
        .iter()
        .find(|m| t_of(m) >= 250.0)
        .unwrap();
    let faulty = station_of(first).unwrap().to_string();
    let mut inputs = launch.measurements.clone();
    let mut faulted = Vec::new();
    for (i, m) in inputs.iter_mut().enumerate() {
        let t = t_of(m);
        if station_of(m) == Some(faulty.as_str()) && (250.0..280.0).contains(&t) {
            shift(m, 1.0);
            faulted.push(i);
        }
    }
    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    let is_fault = |i: usize, _: &Measurement| faulted.contains(&i);
    let bad: Vec<_> = run.records(&inputs, is_fault).collect();
    let good_reversed = run
        .records(&inputs, |i, _| !faulted.contains(&i))
        .filter(|r| r.reason == "time_reversed")
        .count();
    eprintln!(
        "time tag: {} faulty: {:?}; good rejected as time_reversed: {good_reversed}",
        bad.len(),
        bad.iter().map(|r| r.reason.as_str()).collect::<Vec<_>>()
    );
    assert_eq!(good_reversed, 0);
    assert!(out.recoveries.is_empty(), "{:?}", out.recoveries);
    let rejected = bad
        .iter()
        .filter(|r| r.disposition == DispositionKind::RejectedStage2)
        .count();
    assert!(rejected * 5 >= bad.len() * 4, "{rejected}/{}", bad.len());
    assert_recovers("time tag", out, 280.0, 10.0);
}

/// At 150 s one radar measurement is sent twice; at 200 s a station's
/// two consecutive measurements (2 s apart) arrive swapped; at 300 s one
/// measurement arrives 10 s late; a station's last measurement arrives 10 s
/// late. Radar mode: the copy is rejected as `duplicate_time`; the swapped
/// pair, inside the 2 s reordering window, is put back in order and used;
/// the late one is rejected as `time_not_increasing` (its station has sent
/// later ones), the station's last one as `time_reversed` (the filter has
/// moved on). Recovery within 10 s of lift-off asserted.
#[test]
fn duplicate_and_out_of_order_time_tags() {
    let launch = radar_launch();
    let mut inputs = launch.measurements.clone();
    let first_after = |ms: &[Measurement], t: f64| ms.iter().position(|m| t_of(m) >= t).unwrap();
    // Moves input `i` to just after the first input tagged `delay_s` later.
    let hold_back = |ms: &mut Vec<Measurement>, i: usize, delay_s: f64| {
        let m = ms.remove(i);
        let at = first_after(ms, t_of(&m) + delay_s);
        ms.insert(at + 1, m);
    };
    let mark = |m: &mut Measurement, label: &str| m.origin = label.to_string();
    // A duplicate, right after its original.
    let i = first_after(&inputs, 150.0);
    inputs.insert(i + 1, inputs[i].clone());
    mark(&mut inputs[i + 1], "duplicate");
    // Two consecutive measurements of one station swapped.
    let j = first_after(&inputs, 200.0);
    let station = station_of(&inputs[j]).unwrap().to_string();
    let k = (j + 1..inputs.len())
        .find(|&k| station_of(&inputs[k]) == Some(station.as_str()))
        .unwrap();
    inputs.swap(j, k);
    mark(&mut inputs[j], "swapped");
    mark(&mut inputs[k], "swapped");
    // One measurement 10 s late.
    let l = first_after(&inputs, 300.0);
    mark(&mut inputs[l], "late");
    hold_back(&mut inputs, l, 10.0);
    // The last measurement of the station that sets first, 10 s late.
    let last_of =
        |ms: &[Measurement], s: &str| ms.iter().rposition(|m| station_of(m) == Some(s)).unwrap();
    let setting = ["Baikonur", "Dzhezkazgan", "Karaganda", "Sary-Shagan"]
        .into_iter()
        .min_by(|a, b| {
            let t = |s: &str| t_of(&inputs[last_of(&inputs, s)]);
            t(a).total_cmp(&t(b))
        })
        .unwrap();
    let l = last_of(&inputs, setting);
    mark(&mut inputs[l], "last");
    hold_back(&mut inputs, l, 10.0);

    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    let outcomes = |label: &str| -> Vec<(DispositionKind, String)> {
        run.records(&inputs, |_, m| m.origin == label)
            .map(|r| (r.disposition, r.reason.clone()))
            .collect()
    };
    let rejected = |reason: &str| vec![(DispositionKind::RejectedStage1, reason.to_string())];
    assert_eq!(outcomes("duplicate"), rejected("duplicate_time"));
    assert_eq!(
        outcomes("swapped"),
        vec![(DispositionKind::Used, String::new()); 2]
    );
    assert_eq!(outcomes("late"), rejected("time_not_increasing"));
    assert_eq!(outcomes("last"), rejected("time_reversed"), "{setting}");
    assert_recovers("duplicates and out of order", out, 0.0, 10.0);
}

/// NaN in one field of ten radar measurements (range, azimuth or
/// elevation) and, in the GNSS modes, of ten pseudoranges, ten
/// pseudorange-rates and ten receiver solutions, spread over the flight.
/// Each is rejected at stage 1 as `not_finite`; the rest of the run is
/// unaffected (recovery within 10 s of lift-off asserted).
#[test]
fn nan_in_a_field() {
    let launch = full_launch();
    let mut inputs = launch.measurements.clone();
    let n = inputs.len();
    let mut nan_at = Vec::new();
    let mut seen = [0usize; 4];
    for (i, m) in inputs.iter_mut().enumerate() {
        let slot = match &m.payload {
            Payload::Radar(_) => 0,
            Payload::Gnss(GnssMeasurement::Pseudorange { .. }) => 1,
            Payload::Gnss(GnssMeasurement::PseudorangeRate { .. }) => 2,
            Payload::Gnss(GnssMeasurement::Pvt { .. }) => 3,
        };
        seen[slot] += 1;
        // Every 97th of a kind, ten of each at most.
        if seen[slot] % 97 != 0 || nan_at.iter().filter(|&&(_, s)| s == slot).count() >= 10 {
            continue;
        }
        match &mut m.payload {
            Payload::Radar(r) => {
                let field = [&mut r.range_m, &mut r.az_rad, &mut r.el_rad]
                    .into_iter()
                    .filter(|v| v.is_some())
                    .nth(seen[slot] % 2);
                match field {
                    Some(v) => *v = Some(f64::NAN),
                    None => continue,
                }
            }
            Payload::Gnss(GnssMeasurement::Pseudorange { pr_m, .. }) => *pr_m = f64::NAN,
            Payload::Gnss(GnssMeasurement::PseudorangeRate { prr_mps, .. }) => *prr_mps = f64::NAN,
            Payload::Gnss(GnssMeasurement::Pvt { v_ecef_mps, .. }) => v_ecef_mps.y = f64::NAN,
        }
        nan_at.push((i, slot));
    }
    assert_eq!(inputs.len(), n);
    for mode in Mode::ALL {
        let run = track_run(mode, launch, &inputs);
        let out = &run.out;
        let is_nan = |i: usize, _: &Measurement| nan_at.iter().any(|&(j, _)| j == i);
        let recs: Vec<_> = run.records(&inputs, is_nan).collect();
        assert!(recs.len() >= 10, "{mode}: {} NaN records", recs.len());
        for r in recs {
            assert_eq!(
                (r.disposition, r.reason.as_str()),
                (DispositionKind::RejectedStage1, "not_finite"),
                "{mode}: {r:?}"
            );
        }
        assert_recovers("NaN", out, 0.0, 10.0);
    }
}

/// Every 20th radar measurement is renamed to a station not in the list.
/// Radar mode: each is rejected at stage 1 as `unknown_station`; recovery
/// within 10 s of lift-off asserted.
#[test]
fn a_measurement_from_an_unknown_station() {
    let launch = radar_launch();
    let mut inputs = launch.measurements.clone();
    let mut renamed = Vec::new();
    for (i, m) in inputs.iter_mut().enumerate() {
        if let Payload::Radar(r) = &mut m.payload {
            if i % 20 == 0 {
                r.station = "Atlantis".into();
                renamed.push(i);
            }
        }
    }
    assert!(renamed.len() > 10);
    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    let recs: Vec<_> = run.records(&inputs, |i, _| renamed.contains(&i)).collect();
    assert_eq!(recs.len(), renamed.len());
    for r in recs {
        assert_eq!(
            (r.disposition, r.reason.as_str()),
            (DispositionKind::RejectedStage1, "unknown_station"),
            "{r:?}"
        );
    }
    assert_recovers("unknown station", out, 0.0, 10.0);
}

/// One measurement at 200 s tagged 100 s late (inside the flight window),
/// left where it arrived: the known limitation of a tag far ahead. Radar
/// mode. It waits in the reordering window at its tag's place while the
/// good measurements go on, and is then rejected on its content (measured:
/// `innovation_gate`, 317 km off in range). Its station's own good
/// measurement at 300 s then has the same tag and is rejected as
/// `duplicate_time` (measured; one good measurement lost). Asserted: the
/// faulty one rejected, no good measurement rejected as `time_reversed`,
/// the guard never fires, recovery within 10 s of lift-off.
#[test]
fn a_single_tag_far_ahead() {
    let launch = radar_launch();
    let mut inputs = launch.measurements.clone();
    let i = inputs.iter().position(|m| t_of(m) >= 200.0).unwrap();
    shift(&mut inputs[i], 100.0);
    let run = track_run(Mode::Radar, launch, &inputs);
    let out = &run.out;
    let bad = run.record(i);
    eprintln!("tag far ahead: {bad:?}");
    assert_ne!(bad.disposition, DispositionKind::Used);
    let reversed = run
        .records(&inputs, |j, _| j != i)
        .filter(|r| r.reason == "time_reversed")
        .count();
    assert_eq!(reversed, 0);
    assert!(out.recoveries.is_empty(), "{:?}", out.recoveries);
    assert_recovers("tag far ahead", out, 0.0, 10.0);
}
