//! The real engine cutoff, placed by the estimate: flight-to-flight
//! launches whose third stage cuts off well before or well after the
//! nominal's (beyond its ±12 s event window), tracked by radar alone. Near
//! and after the cutoff the truth stays within the estimate's σ (the
//! window alone had position NEES of hundreds there, docs/fusion.md).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::dispersion::DispersionFamily;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::{track, Mode};

/// Mean position-velocity NEES of the reports from 20 s before the
/// earlier of the two cutoffs to the end, and how far the real cutoff was
/// from the nominal's.
fn around_cutoff(p: &Prepared, seed: u64, mode: Mode) -> (f64, f64) {
    let launch = p.simulate_sensors(seed, mode != Mode::Radar).unwrap();
    let cutoff = |events: &[ascent_sim::ascent::Event]| {
        events
            .iter()
            .find(|e| e.name.contains("third-stage cutoff"))
            .unwrap()
            .t_s
    };
    let (real, nominal) = (cutoff(&launch.events), cutoff(&p.events));
    let setup = p.setup(Some(&launch.truth), false);
    let out = track(mode, setup, &launch.measurements).unwrap();
    let from = real.min(nominal) - 20.0;
    let nees: Vec<f64> = out
        .deviations
        .iter()
        .filter(|r| r.t_s >= from)
        .filter_map(|r| r.nees)
        .collect();
    (nees.iter().sum::<f64>() / nees.len() as f64, real - nominal)
}

#[test]
fn early_and_late_cutoffs_stay_consistent() {
    cutoffs_stay_consistent(Mode::Radar);
}

fn cutoffs_stay_consistent(mode: Mode) {
    let mut scenario = Scenario::default();
    scenario.dispersion.family = DispersionFamily::FlightToFlight;
    let p = Prepared::new(&scenario).unwrap();
    let (mut early, mut late) = (0, 0);
    for seed in 1..=16 {
        let (nees, offset_s) = around_cutoff(&p, seed, mode);
        if offset_s.abs() < 20.0 {
            continue;
        }
        eprintln!("seed {seed}: real cutoff {offset_s:+.1} s from the nominal's, NEES {nees:.1}");
        if offset_s < 0.0 {
            early += 1;
        } else {
            late += 1;
        }
        assert!(
            nees < 20.0,
            "seed {seed}: NEES {nees:.1} around a cutoff {offset_s:+.1} s off"
        );
    }
    assert!(early > 0 && late > 0, "{early} early, {late} late");
}

#[test]
fn early_and_late_cutoffs_stay_consistent_with_fixes() {
    cutoffs_stay_consistent(Mode::Loose);
}

/// A flight whose third stage cuts off ~100 km below the nominal's coasts
/// through air the nominal never meets: the coast allows the drag at the
/// estimate's height (`coast_ballistic_kgpm2`), so the precise fixes that
/// follow the cutoff are not gated out by a micro-g coast model.
#[test]
fn a_low_coast_meets_drag_and_stays_consistent() {
    let mut scenario = Scenario::default();
    scenario.dispersion.family = DispersionFamily::FlightToFlight;
    let p = Prepared::new(&scenario).unwrap();
    // Seed 91: cutoff ~7 s late and ~110 km low. Worst NEES after 520 s:
    // 10.9 with the drag term, 35.6 without (3535 before the guard's
    // unrefuted rule).
    let launch = p.simulate_sensors(91, true).unwrap();
    let setup = p.setup(Some(&launch.truth), false);
    let out = track(Mode::Loose, setup, &launch.measurements).unwrap();
    let last = out.deviations.last().unwrap();
    assert!(
        last.true_dy_m.unwrap() < -50_000.0,
        "not a low coast: {last:?}"
    );
    let worst = out
        .deviations
        .iter()
        .filter(|r| r.t_s > 520.0)
        .filter_map(|r| r.nees)
        .fold(0.0, f64::max);
    eprintln!("worst NEES after 520 s: {worst:.1}");
    assert!(worst < 20.0, "NEES {worst:.1} on the low coast");
}
