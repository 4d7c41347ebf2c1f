//! Receiver models: partials against central finite differences of the full
//! model, pseudorange-rate against the time derivative of the pseudorange,
//! and the Sagnac rotation against its first-order closed form.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_core::earth::{SPEED_OF_LIGHT_MPS as C, WGS84};
use ascent_core::geodetic::Geodetic;
use ascent_gnss::model::{predict, predict_observables, Corrections, Prediction, Receiver};
use ascent_gnss::nav::read_nav;
use ascent_gnss::{Broadcast, SatId};
use common::*;
use hifitime::{Duration, Epoch};
use nalgebra::Vector3;

fn setup() -> (Broadcast, Epoch) {
    let nav = read_nav(&data(NAV)).unwrap();
    (
        Broadcast::new(&nav),
        ascent_core::time::parse_epoch("2020-06-25T00:10:00 GPST").unwrap(),
    )
}

// Epochs have a resolution of 1 ns, which moves a satellite by up to 2 µm:
// the finite-difference steps are chosen large enough not to see it.

/// A vehicle 200 km above Esbjerg, 7 km/s east-north-east, with a clock.
fn vehicle(alt_m: f64) -> Receiver {
    Receiver {
        pos_m: Geodetic::from_degrees(55.5, 8.5, alt_m).to_ecef(&WGS84),
        vel_mps: Vector3::new(-1500.0, 6500.0, 2000.0),
        clock_bias_m: 3.0e4,
        clock_drift_mps: 40.0,
        glonass_offset_m: 7.0,
        galileo_offset_m: -4.0,
    }
}

fn visible(b: &Broadcast, t: Epoch, rx: &Receiver) -> Vec<SatId> {
    let corr = Corrections::default();
    b.sats()
        .filter(|s| predict(b, *s, t, rx, &corr).is_ok_and(|p| p.elevation_rad > 0.0))
        .collect()
}

fn fd<F: Fn(&mut Receiver, f64)>(
    b: &Broadcast,
    sat: SatId,
    t: Epoch,
    rx: &Receiver,
    c: &Corrections,
    h: f64,
    set: F,
) -> (f64, f64) {
    let at = |d: f64| {
        let mut r = *rx;
        set(&mut r, d);
        predict(b, sat, t, &r, c).unwrap()
    };
    let (p, m) = (at(h), at(-h));
    (
        (p.pr_m - m.pr_m) / (2.0 * h),
        (p.prr_mps - m.prr_mps) / (2.0 * h),
    )
}

fn check_partials(alt_m: f64, corr: Corrections, tol_pos: f64) {
    let (b, t) = setup();
    let rx = vehicle(alt_m);
    let sats = visible(&b, t, &rx);
    assert!(sats.len() >= 8, "{}", sats.len());
    for sat in sats {
        let p: Prediction = predict(&b, sat, t, &rx, &corr).unwrap();
        for i in 0..3 {
            let (dpr, dprr) = fd(&b, sat, t, &rx, &corr, 100.0, |r, d| r.pos_m[i] += d);
            assert!(
                (p.dpr_dpos[i] - dpr).abs() < tol_pos,
                "{sat} pos {i}: {} vs {dpr}",
                p.dpr_dpos[i]
            );
            assert!(
                (p.dprr_dpos[i] - dprr).abs() < 1e-8,
                "{sat} prr/pos {i}: {} vs {dprr}",
                p.dprr_dpos[i]
            );
            let (dpr, dprr) = fd(&b, sat, t, &rx, &corr, 1000.0, |r, d| r.vel_mps[i] += d);
            assert!(
                (p.dpr_dvel[i] - dpr).abs() < 1e-9 + tol_pos * 2e-4,
                "{sat} pr/vel {i}: {} vs {dpr}",
                p.dpr_dvel[i]
            );
            assert!(
                (p.dprr_dvel[i] - dprr).abs() < 1e-9,
                "{sat} prr/vel {i}: {} vs {dprr}",
                p.dprr_dvel[i]
            );
        }
        let (dpr, dprr) = fd(&b, sat, t, &rx, &corr, 100.0, |r, d| r.clock_bias_m += d);
        assert!(
            (p.dpr_dbias - dpr).abs() < 1e-7,
            "{sat} bias: {} vs {dpr}",
            p.dpr_dbias
        );
        assert!(
            (p.dprr_dbias - dprr).abs() < 1e-11,
            "{sat} prr/bias {} vs {dprr}",
            p.dprr_dbias
        );
        let (dpr, dprr) = fd(&b, sat, t, &rx, &corr, 1.0, |r, d| r.clock_drift_mps += d);
        assert!(
            dpr.abs() < 1e-12 && (p.dprr_ddrift - dprr).abs() < 1e-12,
            "{sat} drift"
        );
        // Each satellite reads only its own system's offset.
        let (dpr, _) = fd(&b, sat, t, &rx, &corr, 1.0, |r, d| {
            r.glonass_offset_m += d;
            r.galileo_offset_m += d;
        });
        assert!((p.dpr_doffset - dpr).abs() < 1e-12, "{sat} offset");
    }
}

#[test]
fn partials_in_vacuum_match_finite_differences() {
    check_partials(200e3, Corrections::default(), 1e-8);
}

#[test]
fn partials_with_atmosphere_match_finite_differences() {
    let (b, _) = setup();
    let corr = Corrections {
        klobuchar: b.klobuchar(),
        troposphere: true,
    };
    // The azimuth dependence of Klobuchar is left out of the partials, and
    // the turn of the vertical along the meridian is approximate (1 %).
    check_partials(100.0, corr, 2e-6);
    check_partials(5_000.0, corr, 2e-6);
    check_partials(250e3, corr, 2e-7);
}

/// The simulator's values without partials are predict's, to the bit.
#[test]
fn observables_are_the_predicted_values_to_the_bit() {
    let (b, t) = setup();
    let corr = Corrections {
        klobuchar: b.klobuchar(),
        troposphere: true,
    };
    let rx = vehicle(1_000.0);
    let sats = visible(&b, t, &rx);
    assert!(sats.len() >= 8, "{} satellites", sats.len());
    for sat in sats {
        let p = predict(&b, sat, t, &rx, &corr).unwrap();
        let o = predict_observables(&b, sat, t, &rx, &corr).unwrap();
        let bits = |v: [f64; 6]| v.map(f64::to_bits);
        assert_eq!(
            bits([
                o.pr_m,
                o.prr_mps,
                o.elevation_rad,
                o.azimuth_rad,
                o.iono_m,
                o.tropo_m
            ]),
            bits([
                p.pr_m,
                p.prr_mps,
                p.elevation_rad,
                p.azimuth_rad,
                p.iono_m,
                p.tropo_m
            ]),
            "{sat}"
        );
        assert!(
            o.iono_m > 0.0 && o.tropo_m > 0.0,
            "{sat}: the atmosphere applied"
        );
        assert!(
            o.dpr_dpos.x.is_nan() && o.dprr_dbias.is_nan(),
            "{sat}: no partials"
        );
        assert_eq!(
            (o.transmit, o.light_time_s, o.sat),
            (p.transmit, p.light_time_s, p.sat)
        );
    }
}

/// prr is the time derivative of pr along the receiver's motion.
#[test]
fn rate_is_the_derivative_of_the_range() {
    let (b, t) = setup();
    let rx = vehicle(200e3);
    let corr = Corrections::default();
    for sat in visible(&b, t, &rx) {
        let at = |h: f64| {
            let r = Receiver {
                pos_m: rx.pos_m + rx.vel_mps * h,
                clock_bias_m: rx.clock_bias_m + rx.clock_drift_mps * h,
                ..rx
            };
            predict(&b, sat, t + Duration::from_seconds(h), &r, &corr)
                .unwrap()
                .pr_m
        };
        let fd = (at(0.05) - at(-0.05)) / 0.1;
        let p = predict(&b, sat, t, &rx, &corr).unwrap();
        assert!(
            (p.prr_mps - fd).abs() < 5e-3,
            "{sat}: {} vs {fd}",
            p.prr_mps
        );
    }
}

/// The Earth-rotation correction against its first-order closed form
/// ω (x_s y_r − y_s x_r) / c (IS-GPS-200N 20.3.3.4.3.4; Ashby 2003), and the
/// light-time equation c (t_r − t_s) = geometric range.
#[test]
fn sagnac_and_light_time_closed_forms() {
    let (b, t) = setup();
    let rx = Receiver {
        vel_mps: Vector3::zeros(),
        ..vehicle(100.0)
    };
    let corr = Corrections::default();
    let w = ascent_gnss::gps::GPS_OMEGA_E_RADPS;
    for sat in visible(&b, t, &rx) {
        let p = predict(&b, sat, t, &rx, &corr).unwrap();
        let (rs, rr) = (p.sat.pos_m, rx.pos_m);
        let clock_m = rx.clock_bias_m - C * (p.sat.clock_s - p.sat.group_delay_s)
            + rx.offset_m(sat.system).unwrap_or(0.0);
        let geometric = p.pr_m - clock_m;
        let closed = (rs - rr).norm() + w * (rs.x * rr.y - rs.y * rr.x) / C;
        assert!(
            (geometric - closed).abs() < 2e-3,
            "{sat}: {geometric} vs {closed}"
        );
        assert!((p.light_time_s * C - geometric).abs() < 1e-6, "{sat}");
        // Epochs carry whole nanoseconds.
        let t_r = t - Duration::from_seconds(rx.clock_bias_m / C);
        assert!(
            ((t_r - p.transmit).to_seconds() - p.light_time_s).abs() <= 1.5e-9,
            "{sat}"
        );
    }
}

/// Each correction's own partials, against central differences of its
/// own delay, on real satellites at three heights of the climb.
#[test]
fn each_delay_modifier_has_its_own_partials() {
    use ascent_gnss::model::{Ionosphere, Path, PathDelay, Troposphere};
    let (b, t) = setup();
    let klobuchar = b.klobuchar().expect("the file's header has Klobuchar");
    let modifiers: [(&str, &dyn PathDelay); 2] = [
        ("ionosphere", &Ionosphere { klobuchar }),
        ("troposphere", &Troposphere),
    ];
    let sats = visible(&b, t, &vehicle(1_000.0));
    for alt_m in [500.0, 8_000.0, 300e3] {
        let antenna = Geodetic::from_degrees(55.5, 8.5, alt_m);
        for (name, modifier) in modifiers {
            for &sat in &sats {
                let at = |alt_m: f64, elevation_rad: f64| {
                    let antenna = Geodetic { alt_m, ..antenna };
                    let path = Path {
                        sat,
                        source: &b,
                        antenna: &antenna,
                        elevation_rad,
                        azimuth_rad: 1.0,
                        t,
                    };
                    modifier.delay(&path, true)
                };
                let el = 0.4;
                let d = at(alt_m, el);
                let (dh, de) = (1.0, 1e-4);
                let fd_h = (at(alt_m + dh, el).m - at(alt_m - dh, el).m) / (2.0 * dh);
                let fd_e = (at(alt_m, el + de).m - at(alt_m, el - de).m) / (2.0 * de);
                let scale = d.m.abs().max(1e-3);
                assert!(
                    (d.d_height - fd_h).abs() < 1e-6 * scale,
                    "{name} {sat} {alt_m}: ∂h"
                );
                assert!(
                    (d.d_elevation - fd_e).abs() < 1e-4 * scale,
                    "{name} {sat} {alt_m}: ∂E"
                );
                assert!(d.m >= 0.0, "{name}: a delay");
            }
        }
    }
}

/// The model applies what the modifiers give and nothing else: with both
/// corrections the pseudorange is the vacuum one plus the two delays, and
/// the prediction reports each.
#[test]
fn the_range_model_sums_its_modifiers() {
    let (b, t) = setup();
    let rx = vehicle(2_000.0);
    let both = Corrections {
        klobuchar: b.klobuchar(),
        troposphere: true,
    };
    for sat in visible(&b, t, &rx) {
        let vacuum = predict(&b, sat, t, &rx, &Corrections::default()).unwrap();
        let p = predict(&b, sat, t, &rx, &both).unwrap();
        let kinds: Vec<_> = both.delays().iter().map(|(k, _)| k).collect();
        assert_eq!(kinds.len(), 2);
        assert!(
            (p.pr_m - vacuum.pr_m - p.iono_m - p.tropo_m).abs() < 1e-6,
            "{sat}"
        );
        assert!(p.iono_m > 0.0 && p.tropo_m > 0.0, "{sat}");
        assert_eq!((vacuum.iono_m, vacuum.tropo_m), (0.0, 0.0));
    }
    assert!(Corrections::default().delays().is_empty());
}
