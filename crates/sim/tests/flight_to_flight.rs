//! The flight-to-flight dispersion family against what it claims: flights
//! of one vehicle whose events spread by seconds (strap-on separation σ
//! ≈ 5 % of its 118 s, the issue's ±10 s), whose third-stage cutoff
//! spreads by tens of seconds, that all reach orbit, and whose thrust
//! changes within a stage; the parameter family is untouched by it.
#![allow(clippy::unwrap_used)]

use ascent_sim::dispersion::{Dispersion, DispersionFamily};
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;

fn event_s(events: &[ascent_sim::ascent::Event], name: &str) -> f64 {
    events.iter().find(|e| e.name.contains(name)).unwrap().t_s
}

fn spread(v: &[f64]) -> (f64, f64) {
    let mean = v.iter().sum::<f64>() / v.len() as f64;
    let var = v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (v.len() - 1) as f64;
    (mean, var.sqrt())
}

#[test]
fn flights_differ_as_real_flights_of_one_vehicle_do() {
    let mut scenario = Scenario::default();
    scenario.dispersion.family = DispersionFamily::FlightToFlight;
    let p = Prepared::new(&scenario).unwrap();
    let (mut separation, mut cutoff) = (Vec::new(), Vec::new());
    for seed in 1..=24 {
        let launch = p.simulate_sensors(seed, false).unwrap();
        separation.push(event_s(&launch.events, "strap-on separation"));
        cutoff.push(event_s(&launch.events, "third-stage cutoff"));
        let v = launch.ascent.variation;
        assert!(v.throttle_rel.iter().flatten().any(|a| a.abs() > 1e-3));
        assert!(v.period_s > 0.0);
    }
    let nominal_sep = event_s(&p.events, "strap-on separation");
    let (sep_mean, sep_sd) = spread(&separation);
    let (_, cut_sd) = spread(&cutoff);
    eprintln!("strap-on separation {sep_mean:.1} ± {sep_sd:.1} s (nominal {nominal_sep:.1}), third-stage cutoff ± {cut_sd:.1} s");
    // σ of the burn time: √(3 %² + 4 %² + 0.5 %²) ≈ 5 % of 118 s ≈ 6 s.
    assert!((3.0..10.0).contains(&sep_sd), "{sep_sd}");
    assert!((sep_mean - nominal_sep).abs() < 4.0);
    assert!(cut_sd > 10.0, "{cut_sd}");
}

/// The family's preset replaces the parameter keys; the parameter family
/// draws no variation, so its flights are what they were.
#[test]
fn the_parameter_family_has_no_variation() {
    let p = Prepared::new(&Scenario::default()).unwrap();
    let launch = p.simulate_sensors(7, false).unwrap();
    assert_eq!(launch.ascent.variation, Default::default());
    let mut d = Dispersion {
        family: DispersionFamily::FlightToFlight,
        ..Dispersion::default()
    };
    assert_eq!(d.effective(), Dispersion::flight_to_flight());
    d.family = DispersionFamily::Parameters;
    assert_eq!(d.effective(), d);
}
