//! Stagings that come well off the nominal's instant: the flight-to-flight
//! family's core burns out up to ±14 s off (propellant and thrust end it),
//! beyond the configured ±12 s window. The window is widened from the
//! thrust deviation the filter estimates before it (`Tuning::arm_event`),
//! so the truth stays within the estimate's σ around the staging.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::dispersion::DispersionFamily;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::{track, Mode};

const STAGING: &str = "core cutoff and separation";

#[test]
fn a_core_burnout_off_its_window_stays_consistent_with_fixes() {
    let mut scenario = Scenario::default();
    scenario.dispersion.family = DispersionFamily::FlightToFlight;
    let p = Prepared::new(&scenario).unwrap();
    let at = |events: &[ascent_sim::ascent::Event]| {
        events
            .iter()
            .find(|e| e.name.contains(STAGING))
            .unwrap()
            .t_s
    };
    let nominal_s = at(&p.events);
    let mut checked = 0;
    for seed in 1..=40 {
        let launch = p.simulate_sensors(seed, true).unwrap();
        let offset_s = at(&launch.events) - nominal_s;
        if offset_s.abs() <= scenario.filter.event_window_s {
            continue;
        }
        let setup = p.setup(Some(&launch.truth), false);
        let out = track(Mode::Loose, setup, &launch.measurements).unwrap();
        let near: Vec<f64> = out
            .deviations
            .iter()
            .filter(|r| (r.t_s - nominal_s).abs() <= 40.0)
            .filter_map(|r| r.nees)
            .collect();
        let mean = near.iter().sum::<f64>() / near.len() as f64;
        eprintln!("seed {seed}: core burnout {offset_s:+.1} s off, NEES {mean:.1} within 40 s");
        assert!(
            mean < 20.0,
            "seed {seed}: NEES {mean:.1}, burnout {offset_s:+.1} s off"
        );
        checked += 1;
    }
    assert!(
        checked >= 2,
        "only {checked} burnouts beyond the window in 40 launches"
    );
}
