//! Single-point positioning of ESBC00DNK over the first 30 min of
//! 2020-06-25 against its IGb14 coordinate from dk_bernese54.CRD.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use ascent_gnss::nav::read_nav;
use ascent_gnss::obs::read_obs;
use ascent_gnss::spp::{solve_position, solve_velocity, SppConfig};
use ascent_gnss::{model::Corrections, Broadcast, SatId};
use common::*;
use nalgebra::Vector3;

/// ESBC marker, IGb14 at 2022-11-23 (dk_bernese54.CRD); plate motion to
/// 2020.48 is about 5 cm and the antenna reference point is 0.216 m up.
const ESBC_IGB14_M: [f64; 3] = [3582104.73011, 532590.21597, 5232755.16261];

fn setup() -> (Broadcast, ascent_gnss::obs::ObsData, SppConfig) {
    let nav = read_nav(&data(NAV)).unwrap();
    let b = Broadcast::new(&nav);
    let cfg = SppConfig {
        corrections: Corrections {
            klobuchar: b.klobuchar(),
            troposphere: true,
        },
        ..SppConfig::default()
    };
    (b, read_obs(&data(OBS)).unwrap(), cfg)
}

#[test]
fn every_epoch_within_10_m_of_the_published_coordinate() {
    let (b, obs, cfg) = setup();
    let truth = Vector3::from(ESBC_IGB14_M);
    assert_eq!(obs.epochs.len(), 60);
    for ep in &obs.epochs {
        // Start at the Earth's centre: no a-priori position.
        let sol = solve_position(&b, ep, &cfg, Vector3::zeros()).unwrap();
        let err = (sol.pos_m - truth).norm();
        assert!(err < 10.0, "{:?}: {err} m", ep.epoch);
        assert!(sol.used.len() >= 10, "{}", sol.used.len());
        assert!(sol.glonass_offset_m.is_some());
        let vel = solve_velocity(&b, ep, &cfg, &sol).unwrap();
        assert!(
            vel.vel_mps.norm() < 0.2,
            "{:?}: {} m/s",
            ep.epoch,
            vel.vel_mps.norm()
        );
    }
}

/// A 150 m error on one pseudorange is found by the χ² test and excluded.
#[test]
fn gross_error_is_excluded() {
    let (b, obs, cfg) = setup();
    let truth = Vector3::from(ESBC_IGB14_M);
    let mut ep = obs.epochs[10].clone();
    let victim = ep
        .sats
        .iter()
        .find(|s| s.sat.system == ascent_gnss::System::Gps)
        .map(|s| s.sat)
        .unwrap();
    for s in &mut ep.sats {
        if s.sat == victim {
            s.c1c_m = s.c1c_m.map(|p| p + 150.0);
        }
    }
    let sol = solve_position(&b, &ep, &cfg, Vector3::zeros()).unwrap();
    assert_eq!(sol.excluded, vec![victim]);
    assert!(sol.chi2_ok);
    assert!((sol.pos_m - truth).norm() < 10.0);
    assert!(
        !sol.used.contains(&SatId::gps(victim.prn)) || victim.system != ascent_gnss::System::Gps
    );
}

#[test]
fn chi2_quantiles_against_tables() {
    // χ²(0.999) from standard tables: 4 → 18.467, 10 → 29.588, 20 → 45.315.
    for (k, q) in [(4, 18.467), (10, 29.588), (20, 45.315)] {
        let a = ascent_gnss::spp::chi2_999(k);
        assert!((a - q).abs() / q < 0.02, "{k}: {a}");
    }
}
