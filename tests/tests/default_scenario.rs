//! The default scenario end to end (issue 6's "done when"): the truth lies
//! within 3σ of the estimate at ≥ 97 % of the 10 s reports in every mode;
//! radar-only orbit errors are of the order of the paper's table 6 and
//! tight fusion's far smaller; every measurement has a disposition.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_sim::launch::simulate_and_track;
use ascent_sim::scenario::Scenario;
use ascent_track::{Mode, TrackOutput};
use std::sync::OnceLock;

fn outputs() -> &'static Vec<TrackOutput> {
    static OUT: OnceLock<Vec<TrackOutput>> = OnceLock::new();
    OUT.get_or_init(|| {
        simulate_and_track(&Scenario::default(), 1, &Mode::ALL)
            .unwrap()
            .2
    })
}

fn mode(m: Mode) -> &'static TrackOutput {
    outputs().iter().find(|o| o.mode == m).unwrap()
}

#[test]
fn truth_within_3_sigma_at_97_percent_of_reports_in_every_mode() {
    for o in outputs() {
        let inside = o
            .deviations
            .iter()
            .filter(|r| r.truth_within_sigmas(3.0).unwrap())
            .count();
        let n = o.deviations.len();
        assert!(n >= 50, "{}: {n} reports", o.mode);
        assert!(
            inside as f64 >= 0.97 * n as f64,
            "{}: {inside}/{n} inside 3σ",
            o.mode
        );
    }
}

#[test]
fn radar_orbit_errors_are_of_table_6_order_and_tight_far_smaller() {
    // Table 6: σ(H_max) = 11.3 km, σ(H_min) = 3.5 km over the real launches.
    let radar = mode(Mode::Radar).orbit.unwrap();
    let tight = mode(Mode::Tight).orbit.unwrap();
    assert!(
        (1.0..60.0).contains(&radar.sigma.hmax_km),
        "{:?}",
        radar.sigma
    );
    assert!(radar.error.unwrap().hmax_km.abs() < 3.0 * radar.sigma.hmax_km);
    assert!(
        tight.sigma.hmax_km * 20.0 < radar.sigma.hmax_km,
        "{:?} vs {:?}",
        tight.sigma,
        radar.sigma
    );
    assert!(tight.error.unwrap().hmax_km.abs() < 3.0 * tight.sigma.hmax_km);
}

#[test]
fn every_measurement_has_a_disposition_and_gross_errors_are_rejected() {
    for o in outputs() {
        let c = o.counts;
        assert_eq!(c.received, o.measurements.len());
        assert_eq!(c.received, c.used + c.rejected_stage1 + c.rejected_stage2);
        assert!(
            c.gross_injected > 0,
            "{}: the scenario injects gross errors",
            o.mode
        );
        assert_eq!(c.gross_rejected, c.gross_injected, "{}: {c:?}", o.mode);
        // Good data rejected at no more than twice the 3σ gate's rate.
        assert!(
            (c.good_rejected as f64) < 0.02 * c.received as f64,
            "{}: {c:?}",
            o.mode
        );
    }
    // Radar mode sees only radar; tight sees pseudoranges and rates too.
    assert!(mode(Mode::Radar)
        .measurements
        .iter()
        .all(|m| m.kind == "radar"));
    assert!(mode(Mode::Tight)
        .measurements
        .iter()
        .any(|m| m.kind == "pseudorange_rate"));
}

#[test]
fn the_station_dropout_leaves_a_gap() {
    let radar = mode(Mode::Radar);
    let semi = |t: f64| {
        radar
            .measurements
            .iter()
            .any(|m| m.channel == "radar:Semipalatinsk" && (m.t_s - t).abs() < 1.0)
    };
    assert!(!semi(375.0), "Semipalatinsk is out from 330 s to 420 s");
}

/// The instantaneous impact point at every report: at lift-off the pad
/// itself, then downrange; the true state's IIP inside the estimate's 3σ
/// ellipse (its major axis as the radius) at ≥ 95 % of the reports, and
/// none once the vehicle is in orbit.
#[test]
fn impact_points_follow_the_flight_and_their_ellipses_hold_the_truth() {
    for o in outputs() {
        assert_eq!(o.impacts.len(), o.deviations.len(), "{}", o.mode);
        let first = &o.impacts[0];
        let pad = Scenario::default().site;
        let (lat, lon) = (first.lat_deg.unwrap(), first.lon_deg.unwrap());
        assert!(
            (lat - pad.lat_deg).abs() < 0.01 && (lon - pad.lon_deg).abs() < 0.01,
            "{lat} {lon}"
        );
        let scored: Vec<_> = o.impacts.iter().filter(|r| r.miss_m.is_some()).collect();
        let inside = scored
            .iter()
            .filter(|r| r.miss_m.unwrap() <= 3.0 * r.sigma_major_m.unwrap())
            .count();
        assert!(scored.len() >= 40, "{}: {} scored", o.mode, scored.len());
        assert!(
            inside as f64 >= 0.95 * scored.len() as f64,
            "{}: {inside}/{}",
            o.mode,
            scored.len()
        );
        assert!(
            o.impacts.last().unwrap().lat_deg.is_none(),
            "{}: in orbit at the end",
            o.mode
        );
    }
}
