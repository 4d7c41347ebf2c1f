//! The default launch at another hour of the same day: the navigation and
//! SP3 files are real (2020-06-25), so another launch time meets other
//! broadcast errors. At 10:00 UTC GLONASS R08 and R09 have broadcast
//! ranges 3–6 m off the precise orbits (σ 1.2 m), and the gate rejects
//! their pseudoranges. The other twenty satellites must refute the
//! shift those runs ask for, together, so that the lock-out guard does not
//! widen P again and again (before: 21 firings, the tight estimate 35 m
//! off at cutoff with σ 59 m; docs/fusion.md, "The others refute
//! together").
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::{track, Mode};

#[test]
fn tight_mode_at_10_utc_is_not_thrown_off_by_two_glonass_orbits() {
    let scenario = Scenario {
        liftoff: "2020-06-25T10:00:00 UTC".to_string(),
        ..Scenario::default()
    };
    let p = Prepared::new(&scenario).unwrap();
    let launch = p.simulate_sensors(1, true).unwrap();
    let out = track(
        Mode::Tight,
        p.setup(Some(&launch.truth), true),
        &launch.measurements,
    )
    .unwrap();
    let rejected = |sat: &str| {
        let of: Vec<_> = out
            .measurements
            .iter()
            .filter(|m| m.channel == sat)
            .collect();
        of.iter().filter(|m| !m.reason.is_empty()).count() as f64 / of.len() as f64
    };
    let (r08, r09) = (rejected("pr:R08"), rejected("pr:R09"));
    let error_m = out.cutoff.position_error_m.unwrap();
    eprintln!(
        "10:00 UTC, tight: R08 {:.0} % and R09 {:.0} % of pseudoranges rejected; guard {:?}; \
         cutoff error {error_m:.1} m, σ {:.1} m",
        100.0 * r08,
        100.0 * r09,
        out.recoveries
            .iter()
            .map(|r| (r.t_s, r.rule.as_str()))
            .collect::<Vec<_>>(),
        out.cutoff.position_sigma_m
    );
    // The premise: the two satellites' broadcast errors are what the gate sees.
    assert!(r08 > 0.2 && r09 > 0.3, "{r08} {r09}");
    assert!(out.recoveries.len() <= 3, "{:?}", out.recoveries);
    assert!(
        error_m < 15.0 && out.cutoff.position_sigma_m < 15.0,
        "{error_m}"
    );
}
