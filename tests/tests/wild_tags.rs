//! One wild time tag (issue #18, cases 4 and 5): a date typo or a tag of
//! 1e16 s is rejected alone, in the batch pipeline and in the stream; the
//! measurements after it are used as before.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::export::stream_record;
use ascent_track::stream::StreamSession;
use ascent_track::{merge_by_time, track, Measurement, Mode, Payload};
use hifitime::Duration;
use serde_json::{json, Value};

fn radar_of_one_launch(prepared: &Prepared) -> Vec<Measurement> {
    let launch = prepared.simulate(4).unwrap();
    launch
        .measurements
        .into_iter()
        .filter(|m| matches!(m.payload, Payload::Radar(_)))
        .collect()
}

fn station(m: &Measurement) -> &str {
    match &m.payload {
        Payload::Radar(r) => &r.station,
        _ => "",
    }
}

fn count(out: &ascent_track::TrackOutput, reason: &str) -> usize {
    out.measurements
        .iter()
        .filter(|r| r.reason == reason)
        .count()
}

#[test]
fn batch_a_far_ahead_tag_in_one_station_is_rejected_alone() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let radar = radar_of_one_launch(&prepared);
    let first = station(&radar[0]).to_string();
    let mut mine: Vec<Measurement> = Vec::new();
    let mut others: Vec<Measurement> = Vec::new();
    for m in radar {
        if station(&m) == first {
            mine.push(m);
        } else {
            others.push(m);
        }
    }
    let clean = track(
        Mode::Radar,
        setup,
        &merge_by_time(vec![mine.clone(), others.clone()]),
    );
    let clean = clean.unwrap();
    // One row of this station tagged a million seconds late, in its place
    // in the file (a CSV typo, or a TDM date in the wrong year).
    let k = mine.len() / 3;
    let wild = mine[k].epoch + Duration::from_seconds(1e6);
    mine[k].epoch = wild;
    if let Payload::Radar(r) = &mut mine[k].payload {
        r.epoch = wild;
    }
    let later = mine.len() - k - 1;
    assert!(later > 50);
    let out = track(Mode::Radar, setup, &merge_by_time(vec![mine, others])).unwrap();
    assert_eq!(count(&out, "outside_window"), 1);
    // Before the fix, all `later` rows of the station were time_reversed.
    assert_eq!(count(&out, "time_reversed"), count(&clean, "time_reversed"));
    assert_eq!(out.counts.used, clean.counts.used - 1);
}

#[test]
fn stream_a_line_at_1e16_s_or_150_s_ahead_is_rejected_alone() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let radar = radar_of_one_launch(&prepared);
    let liftoff = prepared.nominal.liftoff();
    let mut lines: Vec<Value> = radar.iter().map(|m| stream_record(m, liftoff)).collect();
    let mut wild = lines[100].clone();
    wild["t_s"] = json!(1e16);
    lines.insert(101, wild);
    let mut ahead = lines[300].clone();
    // Between the station's 0.5-Hz rows: a copy on a real row's time would
    // make that row a duplicate.
    ahead["t_s"] = json!(ahead["t_s"].as_f64().unwrap() + 151.0);
    lines.insert(301, ahead);
    let clean: Vec<Value> = lines
        .iter()
        .enumerate()
        .filter(|(i, _)| *i != 101 && *i != 301)
        .map(|(_, l)| l.clone())
        .collect();
    let out = stream(&setup, &lines);
    let dispositions: Vec<&Value> = out.iter().filter(|v| v["type"] == "disposition").collect();
    assert_eq!(dispositions.len(), lines.len());
    let reason = |line: usize| {
        dispositions
            .iter()
            .find(|v| v["line"] == line)
            .map(|v| v["reason"].as_str().unwrap_or("").to_string())
    };
    assert_eq!(reason(102).as_deref(), Some("outside_window"));
    // Before the fix, every line after the 1e16-s one was late (18,430 lost).
    let late = dispositions
        .iter()
        .filter(|v| v["reason"].as_str().unwrap_or("").starts_with("late"))
        .count();
    assert_eq!(late, 0);
    // Every other line is used or rejected as without the two.
    let used = |out: &[Value]| {
        out.iter()
            .filter(|v| v["type"] == "disposition" && v["disposition"] == "used")
            .count()
    };
    let clean_out = stream(&setup, &clean);
    assert_eq!(used(&out), used(&clean_out));
    assert!(used(&out) > radar.len() * 9 / 10);
}

/// The records a radar-mode stream session gives for `lines`.
fn stream(setup: &ascent_track::Setup<'_>, lines: &[Value]) -> Vec<Value> {
    let mut session = StreamSession::new(Mode::Radar, *setup, 2.0, 10.0).unwrap();
    let mut out: Vec<Value> = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        out.extend(session.line(&l.to_string(), i + 1));
    }
    out.extend(session.finish().unwrap());
    out
}

/// A radar measurement has one epoch (issue #19): one whose inner radar
/// epoch was skewed by 2 s, and not the measurement's, is refused alone at
/// stage 1 with `epoch_mismatch`; before, the skew silently made most of
/// the station's later rows `time_reversed` and left a 9.6 km error.
#[test]
fn a_radar_measurement_with_two_epochs_is_refused_alone() {
    let prepared = Prepared::new(&Scenario::default()).unwrap();
    let setup = prepared.setup(None, true);
    let mut radar = radar_of_one_launch(&prepared);
    let clean = track(Mode::Radar, setup, &radar).unwrap();
    let k = radar.len() / 3;
    if let Payload::Radar(r) = &mut radar[k].payload {
        r.epoch += Duration::from_seconds(2.0);
    }
    let out = track(Mode::Radar, setup, &radar).unwrap();
    assert_eq!(count(&out, "epoch_mismatch"), 1);
    // One vocabulary: a stable code, and the values in the detail.
    let refused = out
        .measurements
        .iter()
        .find(|r| r.reason == "epoch_mismatch")
        .unwrap();
    assert!(
        refused.detail.starts_with("radar epoch "),
        "{}",
        refused.detail
    );
    let gated = out
        .measurements
        .iter()
        .find(|r| r.reason == "innovation_gate")
        .unwrap();
    assert!(gated.detail.contains("|ν|/σ"), "{}", gated.detail);
    assert_eq!(count(&out, "time_reversed"), count(&clean, "time_reversed"));
    assert!(out.counts.used + 1 >= clean.counts.used);
    // The constructor cannot make the mismatch.
    let Payload::Radar(r) = &radar[k].payload else {
        unreachable!()
    };
    assert_eq!(Measurement::radar(r.clone()).epoch, r.epoch);
}
