//! Galileo in tight mode (issue #19): the default launch tracked with the
//! receiver on GPS, GPS+GLONASS, GPS+Galileo and all three (`gnss.systems`).
//! With Galileo the state carries a Galileo − GPS offset (16 states); the
//! filter stays consistent, finds the simulated offset, and more systems
//! make the cutoff state no less precise.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::simulate_and_track;
use ascent_sim::scenario::Scenario;
use ascent_track::{Mode, TrackOutput};

const SEEDS: std::ops::Range<u64> = 1..5;

fn tight(systems: &str) -> Vec<TrackOutput> {
    let mut scenario = Scenario::default();
    scenario.gnss.systems = systems.into();
    scenario.validate().unwrap();
    (SEEDS)
        .map(|seed| {
            let (_, _, mut out) = simulate_and_track(&scenario, seed, &[Mode::Tight]).unwrap();
            out.remove(0)
        })
        .collect()
}

fn mean(v: impl Iterator<Item = f64>) -> f64 {
    let v: Vec<f64> = v.collect();
    v.iter().sum::<f64>() / v.len() as f64
}

#[test]
fn tight_mode_with_any_mix_of_gps_glonass_and_galileo() {
    let mut sigma_m = Vec::new();
    for systems in ["G", "GR", "GE", "GRE"] {
        let runs = tight(systems);
        let nees = mean(runs.iter().map(|o| o.consistency.nees_mean.unwrap()));
        let error_m = mean(runs.iter().map(|o| o.cutoff.position_error_m.unwrap()));
        let sigma = mean(runs.iter().map(|o| o.cutoff.position_sigma_m));
        let used = mean(runs.iter().map(|o| o.counts.used as f64));
        println!(
            "{systems:>3}: mean NEES {nees:.2}, cutoff error {error_m:.2} m, σ {sigma:.2} m, {used:.0} used"
        );
        // Four launches: a loose band around 6 (6 dof per report).
        assert!((2.5..12.0).contains(&nees), "{systems}: NEES {nees}");
        assert!(
            error_m < 4.0 * sigma,
            "{systems}: {error_m} m against σ {sigma} m"
        );
        let galileo = runs[0]
            .trajectory
            .last()
            .unwrap()
            .clock
            .unwrap()
            .galileo_offset_m;
        assert_eq!(galileo.is_some(), systems.contains('E'), "{systems}");
        if let Some((offset_m, sigma_offset_m)) = galileo {
            let truth_m = ascent_sim::sensors::gnss::DEFAULT_GALILEO_OFFSET_M;
            assert!(
                (offset_m - truth_m).abs() < 4.0 * sigma_offset_m,
                "{systems}: offset {offset_m} ± {sigma_offset_m} m, simulated {truth_m}"
            );
        }
        sigma_m.push(sigma);
    }
    // More satellites, no less precision: G+E and G+R+E against GPS alone.
    assert!(
        sigma_m[2] <= sigma_m[0] && sigma_m[3] <= sigma_m[0],
        "{sigma_m:?}"
    );
}
