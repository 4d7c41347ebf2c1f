//! A gross pseudorange among the first measurements after a loss of lock:
//! flight-to-flight launch 48, whose receiver reacquires 21 s after MECO
//! with a prior of σ 40–65 m along the lines of sight. Alone, G03's gross
//! range (−107 m, 2.3σ of its predicted spread) passes the gate, and every
//! good satellite after it is rejected. The epoch's joint test excludes it.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::dispersion::DispersionFamily;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::records::DispositionKind;
use ascent_track::{track, Mode, TrackOutput};

/// The launch of the 200-launch flight-to-flight Monte Carlo (seeds 1–200)
/// whose tight run used a gross error (found by running each seed alone).
const SEED: u64 = 48;
/// The reacquisition's time tag, s from lift-off.
const REACQUIRED_S: f64 = 140.0;

fn tight(epoch_test: bool) -> TrackOutput {
    let mut scenario = Scenario::default();
    scenario.dispersion.family = DispersionFamily::FlightToFlight;
    scenario.filter.epoch_test = epoch_test;
    let p = Prepared::new(&scenario).unwrap();
    let launch = p.simulate_sensors(SEED, true).unwrap();
    track(
        Mode::Tight,
        p.setup(Some(&launch.truth), true),
        &launch.measurements,
    )
    .unwrap()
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
