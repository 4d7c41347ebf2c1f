//! The default ascent against independent facts: the target orbit computed
//! by ascent-orbit, Soyuz event times, mass bookkeeping by hand, and the
//! free-flight coast against an independent J2 integrator.

#![allow(clippy::unwrap_used)]

use ascent_core::earth::WGS84;
use ascent_core::geodetic::Geodetic;
use ascent_orbit::FirstOrbit;
use ascent_sim::ascent::Ascent;
use ascent_sim::launch::targeted_ascent;
use ascent_sim::scenario::Scenario;
use std::sync::OnceLock;

fn targeted() -> &'static Ascent {
    static A: OnceLock<Ascent> = OnceLock::new();
    A.get_or_init(|| targeted_ascent(&Scenario::default()).unwrap())
}

#[test]
fn targeted_flight_reaches_200_by_240_at_51_6() {
    let flight = targeted().fly().unwrap();
    let (r, v) = flight.cutoff_inertial;
    let orbit = FirstOrbit::from_inertial(&r, &v, &WGS84).unwrap();
    assert!((orbit.hmin_km - 200.0).abs() < 0.05, "{orbit:?}");
    assert!((orbit.hmax_km - 240.0).abs() < 0.05, "{orbit:?}");
    assert!((orbit.incl_deg - 51.6).abs() < 1e-4, "{orbit:?}");
    // Earth-relative launch azimuth of the Soyuz to 51.6° from Baikonur ≈ 61–62°.
    assert!((targeted().guidance.azimuth_deg - 61.5).abs() < 1.0);
}

#[test]
fn events_fall_at_soyuz_times() {
    let flight = targeted().fly().unwrap();
    let at = |name: &str| {
        flight
            .events
            .iter()
            .find(|e| e.name.contains(name))
            .unwrap()
            .t_s
    };
    assert!((at("strap-on") - 118.0).abs() < 1.5);
    assert!((at("core cutoff") - 287.0).abs() < 2.0);
    assert!((at("third-stage cutoff") - 530.0).abs() < 5.0);
    assert!((flight.cutoff_s - at("third-stage cutoff")).abs() < 1e-12);
}

#[test]
fn altitude_and_speed_profile_is_that_of_a_launcher() {
    let a = targeted();
    let flight = a.fly().unwrap();
    let nominal = flight.to_nominal(a.launch_site()).unwrap();
    let height_km =
        |t: f64| Geodetic::from_ecef(&nominal.state_at_s(t).unwrap().r_ecef_m, &WGS84).alt_m / 1e3;
    let speed = |t: f64| nominal.state_at_s(t).unwrap().v_ecef_mps.norm();
    // Soyuz: ~40–50 km and ~1.5–2 km/s at strap-on separation; 150–200 km at core cutoff.
    assert!(
        (35.0..60.0).contains(&height_km(118.0)),
        "{}",
        height_km(118.0)
    );
    assert!((1300.0..2300.0).contains(&speed(118.0)), "{}", speed(118.0));
    assert!(
        (140.0..210.0).contains(&height_km(287.0)),
        "{}",
        height_km(287.0)
    );
    // A steady climb, then the last minutes level near the insertion
    // height (a flat-top profile: at most a couple of km above it).
    let mut last = -1.0;
    for t in (0..=400).step_by(10) {
        let h = height_km(t as f64);
        assert!(h > last, "t={t}");
        last = h;
    }
    for t in (400..=520).step_by(10) {
        assert!((195.0..203.0).contains(&height_km(t as f64)), "t={t}");
    }
}

#[test]
fn discontinuities_mark_every_mass_drop_and_cutoff() {
    let a = targeted();
    let nominal = a.fly().unwrap().to_nominal(a.launch_site()).unwrap();
    let jumps = nominal.discontinuities_s();
    assert_eq!(jumps.len(), 4, "{jumps:?}");
    // Across strap-on separation the acceleration drops (mass and thrust lost).
    let t = jumps[0];
    let before = nominal.state_ssk(t - 1e-6).unwrap().2.norm();
    let after = nominal.state_ssk(t).unwrap().2.norm();
    assert!(after < 0.7 * before, "{before} → {after}");
}

#[test]
fn the_coast_is_free_fall() {
    // After cutoff, position follows J2 gravity alone: compare the table's
    // end with ascent-orbit's independent RK4 propagation of the cutoff state.
    let a = targeted();
    let flight = a.fly().unwrap();
    let (r, v) = flight.cutoff_inertial;
    let mut x = nalgebra::Vector6::new(r.x, r.y, r.z, v.x, v.y, v.z);
    let steps = 300;
    for _ in 0..steps {
        x = ascent_orbit::propagate::rk4_step(&x, a.coast_s / steps as f64, &WGS84);
    }
    let end = flight.nodes_ecef.last().unwrap();
    let epoch = a.site.liftoff + hifitime::Duration::from_seconds(end.t_s);
    let inertial = ascent_core::frames::LiftoffInertial::new(a.site.liftoff, &WGS84);
    let (ri, _) = inertial.state_from_ecef(epoch, &end.r_m, &end.v_mps);
    assert!(
        (ri - x.fixed_rows::<3>(0)).norm() < 0.01,
        "{}",
        (ri - x.fixed_rows::<3>(0)).norm()
    );
}
