//! Single-point positioning of ESBC00DNK over the first 30 min of
//! 2020-06-25 against its IGb14 coordinate from dk_bernese54.CRD.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::nav::read_nav;
use ascent_gnss::obs::read_obs;
use ascent_gnss::spp::{solve_position, solve_velocity, SppConfig};
use ascent_gnss::{model::Corrections, Broadcast, SatId, System};
use common::*;
use nalgebra::Vector3;

/// ESBC marker, IGb14 at 2022-11-23 (dk_bernese54.CRD); plate motion to
/// 2020.48 is about 5 cm and the antenna reference point is 0.216 m up.
const ESBC_IGB14_M: [f64; 3] = [3582104.73011, 532590.21597, 5232755.16261];
/// IS-GPS-200 Earth rotation rate and speed of light.
const OMEGA_E_RADPS: f64 = 7.292_115_146_7e-5;
const C_MPS: f64 = 299_792_458.0;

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
        assert!(sol.glonass_offset_m.is_some() && sol.galileo_offset_m.is_some());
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

/// Uniform weights (`elevation_weighting` off, σ = a on every satellite):
/// the position covariance is a²·(HᵀH)⁻¹'s position block, H's rows the
/// unit vectors to the satellites, 1 for the clock and 1 for a GLONASS
/// satellite's offset: the classic PDOP, from the geometry alone. (Without
/// the troposphere, whose delay falls with height by about 3e-4 per metre
/// and so enters the vertical partials.)
#[test]
fn uniform_weights_give_the_geometry_covariance() {
    use ascent_gnss::{SatelliteSource, System};
    let (b, obs, cfg) = setup();
    let a_m = 1.7;
    let cfg = SppConfig {
        corrections: Corrections::default(),
        elevation_weighting: false,
        sigma_pr_m: a_m,
        glonass_factor: 1.0,
        ..cfg
    };
    let ep = &obs.epochs[5];
    let sol = solve_position(&b, ep, &cfg, Vector3::zeros()).unwrap();
    // GPS, GLONASS and Galileo: position, clock and two offsets.
    let mut hth = nalgebra::Matrix6::<f64>::zeros();
    for sat in &sol.used {
        // The satellite at transmission (light time, twice), in the ECEF
        // frame of reception (turned by the Earth's rotation meanwhile).
        let mut tau_s = 0.075;
        let mut pos = Vector3::zeros();
        for _ in 0..3 {
            let tx = ep.epoch - hifitime::Duration::from_seconds(tau_s);
            let s = b.sat_state(*sat, tx).unwrap().pos_m;
            let turn =
                nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), -OMEGA_E_RADPS * tau_s);
            pos = turn * s;
            tau_s = (pos - sol.pos_m).norm() / C_MPS;
        }
        let u = (pos - sol.pos_m).normalize();
        let is = |system| if sat.system == system { 1.0 } else { 0.0 };
        let h = nalgebra::Vector6::new(
            -u.x,
            -u.y,
            -u.z,
            1.0,
            is(System::Glonass),
            is(System::Galileo),
        );
        hth += h * h.transpose();
    }
    let cov = hth.try_inverse().unwrap() * (a_m * a_m);
    let geometry = cov.fixed_view::<3, 3>(0, 0).into_owned();
    let rel = (sol.pos_cov_m2 - geometry).norm() / geometry.norm();
    assert!(rel < 1e-4, "{rel:e}\n{}\n{geometry}", sol.pos_cov_m2);
    // With elevation weights the same epoch's covariance is another one.
    let weighted = solve_position(
        &b,
        ep,
        &SppConfig {
            elevation_weighting: true,
            ..cfg
        },
        Vector3::zeros(),
    )
    .unwrap();
    assert!((weighted.pos_cov_m2 - geometry).norm() > 0.1 * geometry.norm());
}

/// Galileo alone positions the station as well as GPS alone: the E1
/// pseudoranges, the Galileo broadcast orbits and clocks with their BGD,
/// and the Klobuchar ionosphere at E1 (= L1) are consistent with real
/// data. All three systems together solve two offsets and are the best.
#[test]
fn galileo_alone_and_all_three_systems_position_the_station() {
    let (b, obs, cfg) = setup();
    let truth = Vector3::from(ESBC_IGB14_M);
    let only = |ep: &ascent_gnss::obs::ObsEpoch, systems: &[System]| {
        let mut ep = ep.clone();
        ep.sats.retain(|s| systems.contains(&s.sat.system));
        ep
    };
    let rms = |systems: &[System]| {
        let mut sum = 0.0;
        let mut worst: f64 = 0.0;
        for ep in &obs.epochs {
            let sol = solve_position(&b, &only(ep, systems), &cfg, Vector3::zeros()).unwrap();
            let err = (sol.pos_m - truth).norm();
            sum += err * err;
            worst = worst.max(err);
        }
        ((sum / obs.epochs.len() as f64).sqrt(), worst)
    };
    let gal = rms(&[System::Galileo]);
    let gps = rms(&[System::Gps]);
    let gr = rms(&[System::Gps, System::Glonass]);
    let all = rms(&[System::Gps, System::Glonass, System::Galileo]);
    println!(
        "3-D RMS / worst over 60 epochs: E {gal:.2?} m, G {gps:.2?} m, G+R {gr:.2?} m, G+R+E {all:.2?} m"
    );
    // Measured: E 1.06 / 1.43 m, G 2.58 / 3.11 m, G+R+E 1.19 / 1.53 m.
    assert!(gal.0 < 2.0 && gal.1 < 3.0, "Galileo {gal:?}");
    assert!(
        all.0 < gr.0 && all.0 < gps.0,
        "all {all:?}, G+R {gr:?}, GPS {gps:?}"
    );
    let ep = only(&obs.epochs[0], &[System::Gps, System::Galileo]);
    let sol = solve_position(&b, &ep, &cfg, Vector3::zeros()).unwrap();
    assert!(sol.glonass_offset_m.is_none());
    // GGTO was 2.36 ns (0.71 m, `GAGP` in the header) plus the receiver's
    // inter-system bias: metres, not hundreds.
    let offset = sol.galileo_offset_m.unwrap();
    println!("Galileo − GPS offset {offset:.2} m");
    assert!(offset.abs() < 5.0, "Galileo − GPS {offset} m");
}
