//! RINEX 2 navigation files of two archives (CDDIS GPS daily merge,
//! UNAVCO GLONASS; testdata/gnss/README.md) checked by physics: each
//! satellite's consecutive broadcast records, uploaded independently, must
//! agree where their spans meet; and a RINEX 2 observation/navigation
//! pair must position its receiver.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::nav::read_nav;
use ascent_gnss::obs::read_obs;
use ascent_gnss::spp::{solve_position, SppConfig};
use ascent_gnss::{Broadcast, SatId, System};
use common::*;
use nalgebra::Vector3;

/// Distances between consecutive records' positions of each satellite at
/// the instant half-way between their reference times, sorted.
fn handover_gaps_m(b: &Broadcast, system: System) -> Vec<f64> {
    let mut gaps = Vec::new();
    for sat in b.sats().filter(|s| s.system == system) {
        for pair in b.records(sat).windows(2) {
            let [r0, r1] = pair else { continue };
            let dt = (r1.reference() - r0.reference()).to_seconds();
            if !(0.0..=7200.0).contains(&dt) || dt == 0.0 {
                continue; // a repeated upload or a gap
            }
            let mid = r0.reference() + hifitime::Duration::from_seconds(dt / 2.0);
            gaps.push((r0.state_at(mid).pos_m - r1.state_at(mid).pos_m).norm());
        }
    }
    gaps.sort_by(f64::total_cmp);
    gaps
}

#[test]
fn gps_rinex_2_records_meet_within_metres() {
    let nav = read_nav(&data("brdc2800.15n")).unwrap();
    assert_eq!(nav.header.version, 2.0);
    assert!(nav.header.klobuchar.is_some());
    assert!(nav.glonass.is_empty());
    let sats: std::collections::BTreeSet<_> = nav.gps.iter().map(|e| e.sat).collect();
    assert!(sats.len() >= 30, "{} satellites", sats.len());
    let gaps = handover_gaps_m(&Broadcast::new(&nav), System::Gps);
    assert!(gaps.len() > 300, "{} handovers", gaps.len());
    let median = gaps[gaps.len() / 2];
    let p95 = gaps[gaps.len() * 95 / 100];
    // Measured: median 0.29 m, 95 % 1.84 m over 362 handovers. Broadcast
    // GPS orbits are good to about 1 m; a field read from the wrong column
    // moves a satellite by kilometres.
    assert!(median < 1.0 && p95 < 3.0, "median {median} m, 95 % {p95} m");
}

#[test]
fn glonass_rinex_2_records_meet_within_metres() {
    let nav = read_nav(&data("p1462100.18g")).unwrap();
    assert_eq!(nav.header.system, 'R');
    assert!(nav.gps.is_empty());
    assert!(nav.glonass.len() > 100);
    let gaps = handover_gaps_m(&Broadcast::new(&nav), System::Glonass);
    assert!(gaps.len() > 50, "{} handovers", gaps.len());
    let median = gaps[gaps.len() / 2];
    let p95 = gaps[gaps.len() * 95 / 100];
    // Each record integrated 15 min out (GLONASS ICD). Measured: median
    // 0.84 m, 95 % 1.52 m over 127 handovers.
    assert!(median < 2.0 && p95 < 3.0, "median {median} m, 95 % {p95} m");
}

/// The Trimble file's GPS satellites against its own navigation file and
/// `APPROX POSITION`. G16, acquired during the file (2 pseudoranges, 1
/// phase in its `PRN / # OF OBS`), pulls the fix 16–59 m off and the χ²
/// test cannot single it out among six, so the five tracked throughout
/// are used: 1.7, 4.3 and 5.4 m, single-frequency with Klobuchar.
#[test]
fn a_rinex_2_pair_positions_its_receiver() {
    let nav = read_nav(&data("14601736.18n")).unwrap();
    let obs = read_obs(&data("14601736.18o")).unwrap();
    let b = Broadcast::new(&nav);
    let approx = obs.header.approx_pos_m.unwrap();
    let cfg = SppConfig {
        corrections: ascent_gnss::model::Corrections {
            klobuchar: b.klobuchar(),
            troposphere: true,
        },
        ..SppConfig::default()
    };
    assert!(
        cfg.corrections.klobuchar.is_some(),
        "ION ALPHA / ION BETA read"
    );
    for ep in &obs.epochs {
        let mut ep = ep.clone();
        ep.sats.retain(|s| s.sat != SatId::gps(16));
        // The GLONASS satellites have no ephemeris here: GPS only.
        let sol = solve_position(&b, &ep, &cfg, Vector3::zeros()).unwrap();
        assert_eq!(sol.used.len(), 5);
        assert!(sol.glonass_offset_m.is_none());
        let err = (sol.pos_m - approx).norm();
        assert!(err < 8.0, "{:?}: {err} m from APPROX POSITION", ep.epoch);
    }
}
