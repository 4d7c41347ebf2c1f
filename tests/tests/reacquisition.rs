//! A gross pseudorange among the first measurements after a loss of lock:
//! flight-to-flight launch 48, whose receiver reacquires 21 s after MECO
//! with a prior of σ 40–65 m along the lines of sight. Alone, G03's gross
//! range (−107 m, 2.3σ of its predicted spread) passes the gate, and every
//! good satellite after it is rejected. The epoch's joint test excludes it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::dispersion::DispersionFamily;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::export::stream_record;
use ascent_track::records::DispositionKind;
use ascent_track::stream::StreamSession;
use ascent_track::{track, Mode, TrackOutput};
use serde_json::Value;

/// The worst of the six launches of the 200-launch flight-to-flight Monte
/// Carlo (seeds 1–200) whose tight run used a gross error (found by
/// running each seed alone).
const SEED: u64 = 48;
/// The reacquisition's time tag, s from lift-off.
const REACQUIRED_S: f64 = 140.0;

fn scenario(epoch_test: bool) -> Scenario {
    let mut scenario = Scenario::default();
    scenario.dispersion.family = DispersionFamily::FlightToFlight;
    scenario.filter.epoch_test = epoch_test;
    scenario
}

fn tight(epoch_test: bool) -> TrackOutput {
    let p = Prepared::new(&scenario(epoch_test)).unwrap();
    let launch = p.simulate_sensors(SEED, true).unwrap();
    let setup = p.setup(Some(&launch.truth), true);
    track(Mode::Tight, setup, &launch.measurements).unwrap()
}

fn gross_used(out: &TrackOutput) -> Vec<(f64, String)> {
    out.measurements
        .iter()
        .filter(|m| m.gross == Some(true) && m.disposition == DispositionKind::Used)
        .map(|m| (m.t_s, m.channel.clone()))
        .collect()
}

fn nees_at(out: &TrackOutput, t_s: f64) -> f64 {
    let row = out.deviations.iter().find(|r| r.t_s == t_s).unwrap();
    row.nees.unwrap()
}

#[test]
fn the_gross_range_at_reacquisition_is_excluded_by_its_epoch() {
    let paper = tight(false);
    let used = gross_used(&paper);
    assert_eq!(used, vec![(REACQUIRED_S, "pr:G03".to_string())]);
    assert!(nees_at(&paper, REACQUIRED_S) > 100.0);

    let screened = tight(true);
    assert!(gross_used(&screened).is_empty());
    let excluded: Vec<_> = screened
        .measurements
        .iter()
        .filter(|m| m.reason == "epoch_test")
        .collect();
    assert!(excluded
        .iter()
        .any(|m| m.t_s == REACQUIRED_S && m.channel == "pr:G03"));
    // Only gross errors are excluded on this flight.
    assert!(
        excluded.iter().all(|m| m.gross == Some(true)),
        "{excluded:?}"
    );
    assert!(nees_at(&screened, REACQUIRED_S) < 20.0);
    let mean = screened.consistency.nees_mean.unwrap();
    assert!(mean < 7.0, "NEES {mean:.2}");
}

#[test]
fn the_stream_excludes_it_as_the_batch_does() {
    let p = Prepared::new(&scenario(true)).unwrap();
    let launch = p.simulate_sensors(SEED, true).unwrap();
    let setup = p.setup(None, true);
    let batch = track(Mode::Tight, setup, &launch.measurements).unwrap();
    let liftoff = p.nominal.liftoff();
    let mut session = StreamSession::new(Mode::Tight, setup, 2.0, 10.0).unwrap();
    let mut out: Vec<Value> = Vec::new();
    for (i, m) in launch.measurements.iter().enumerate() {
        out.extend(session.line(&stream_record(m, liftoff).to_string(), i + 1));
    }
    out.extend(session.finish().unwrap());
    let excluded: Vec<(f64, &str)> = out
        .iter()
        .filter(|v| v["type"] == "disposition" && v["reason"] == "epoch_test")
        .map(|v| (v["t_s"].as_f64().unwrap(), v["channel"].as_str().unwrap()))
        .collect();
    let batch_excluded: Vec<(f64, &str)> = batch
        .measurements
        .iter()
        .filter(|m| m.reason == "epoch_test")
        .map(|m| (m.t_s, m.channel.as_str()))
        .collect();
    assert!(excluded.contains(&(REACQUIRED_S, "pr:G03")), "{excluded:?}");
    assert_eq!(excluded, batch_excluded);
    let last = out.iter().rev().find(|v| v["type"] == "report").unwrap();
    let b = batch.deviations.last().unwrap();
    for (key, want) in [("dx_m", b.dx_m), ("dy_m", b.dy_m), ("dz_m", b.dz_m)] {
        let got = last[key].as_f64().unwrap();
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{key}: {got} vs {want}"
        );
    }
}
