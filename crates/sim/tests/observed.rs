//! A launch tracked while the receiver's own solutions are still being
//! computed (`simulate_and_track_each`, what `ascent demo` runs) against the
//! same launch tracked once it is complete.
#![allow(clippy::unwrap_used)]

use ascent_sim::launch::{simulate_and_track_each, Prepared};
use ascent_sim::scenario::Scenario;
use ascent_track::{GnssMeasurement, Measurement, Mode, Payload};

fn is_fix(m: &Measurement) -> bool {
    matches!(m.payload, Payload::Gnss(GnssMeasurement::Pvt { .. }))
}

#[test]
fn the_launch_without_fixes_is_the_complete_one_less_its_fixes_in_its_order() {
    let p = Prepared::new(&Scenario::default()).unwrap();
    let observed = p.observe(3, true).unwrap();
    let partial = observed.without_fixes();
    let full = observed.complete(&p);
    let fixes = full.measurements.iter().filter(|m| is_fix(m)).count();
    assert!(fixes > 400, "{fixes} receiver solutions");
    assert!(!partial.measurements.iter().any(is_fix));
    let rest: Vec<&Measurement> = full.measurements.iter().filter(|m| !is_fix(m)).collect();
    assert_eq!(rest.len(), partial.measurements.len());
    assert!(rest.iter().zip(&partial.measurements).all(|(a, b)| *a == b));
    assert_eq!(full.truth, partial.truth);
    // The completed launch is the one `simulate` draws.
    assert!(p.simulate(3).unwrap().measurements == full.measurements);
}

#[test]
fn each_mode_is_tracked_as_on_the_complete_launch_and_returned_in_order() {
    let scenario = Scenario::default();
    let modes = [Mode::Tight, Mode::Radar, Mode::Loose];
    let (p, launch, done) = simulate_and_track_each(&scenario, 5, &modes, |out| out.mode).unwrap();
    assert_eq!(done.len(), modes.len());
    for ((out, made), mode) in done.iter().zip(modes) {
        assert_eq!((out.mode, *made), (mode, mode));
        let mut again = p.track(&launch, mode, true).unwrap();
        // Only the timing may differ.
        again.timing = out.timing;
        assert!(*out == again, "{mode} differs");
    }
}
