//! Closed-form checks of the orbit algorithms: velocities and clock rates
//! against central differences of positions and clocks, week handling, and
//! the choice of record.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::ephemeris::Record;
use ascent_gnss::nav::{parse_nav, read_nav};
use ascent_gnss::{Broadcast, SatId, SatelliteSource};
use common::*;
use hifitime::Duration;

fn central<F: Fn(f64) -> nalgebra::Vector3<f64>>(f: F, h: f64) -> nalgebra::Vector3<f64> {
    (f(h) - f(-h)) / (2.0 * h)
}

#[test]
fn velocities_and_clock_rates_are_derivatives() {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let t0 = ascent_core::time::parse_epoch("2020-06-25T06:07:00 GPST").unwrap();
    let mut checked = 0;
    for sat in b.sats().collect::<Vec<_>>() {
        let Some(rec) = b.select(sat, t0).copied() else {
            continue;
        };
        let at = |dt: f64| rec.state_at(t0 + Duration::from_seconds(dt));
        let s = at(0.0);
        let fd = central(|dt| at(dt).pos_m, 0.5);
        assert!(
            (s.vel_mps - fd).norm() < 1e-4,
            "{sat}: {} vs {}",
            s.vel_mps,
            fd
        );
        let clk_fd = (at(0.5).clock_s - at(-0.5).clock_s) / 1.0;
        assert!((s.clock_rate - clk_fd).abs() < 1e-15, "{sat}");
        checked += 1;
    }
    assert!(checked > 20, "{checked}");
}

/// A GLONASS record propagated to the next record's tb (30 min later) lands
/// near that record's broadcast position: the ICD integration checked
/// against the next upload's own state vector.
#[test]
fn glonass_propagation_meets_the_next_record() {
    let nav = read_nav(&data(NAV)).unwrap();
    let b = Broadcast::new(&nav);
    let mut n = 0;
    for sat in b
        .sats()
        .filter(|s| s.system == ascent_gnss::System::Glonass)
        .collect::<Vec<_>>()
    {
        for w in b.records(sat).windows(2) {
            let (Record::Glonass(a), Record::Glonass(c)) = (w[0], w[1]) else {
                continue;
            };
            if (c.tb - a.tb).to_seconds() != 1800.0 {
                continue;
            }
            let mid = a.tb + Duration::from_seconds(900.0);
            let err = (a.state_at(mid).pos_m - c.state_at(mid).pos_m).norm();
            assert!(err < 10.0, "{sat}: {err} m at the midpoint");
            n += 1;
        }
    }
    assert!(n > 300, "{n}");
}

/// A 10-bit week (2111 mod 1024 = 63) gives the same toe instant.
#[test]
fn week_rollover() {
    let text = text(NAV);
    let full = read_nav(&data(NAV)).unwrap();
    let rolled = text.replace("2.111000000000e+03", "6.300000000000e+01");
    let nav = parse_nav("rolled.rnx", &rolled).unwrap();
    assert_eq!(nav.gps.len(), full.gps.len());
    for (a, b) in nav.gps.iter().zip(&full.gps) {
        assert_eq!(a.orbit.toe, b.orbit.toe, "{}", a.sat);
    }
}

#[test]
fn newest_valid_record_and_gaps() {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let g01 = SatId::gps(1);
    // G01 has records with toe 04:00 and 06:00; at 05:30 both are valid.
    let t = ascent_core::time::parse_epoch("2020-06-25T05:30:00 GPST").unwrap();
    let rec = b.select(g01, t).unwrap();
    assert_eq!(
        ascent_core::time::format_gpst(rec.reference()),
        "2020-06-25T06:00:00 GPST"
    );
    // Long before the file: nothing.
    let early = ascent_core::time::parse_epoch("2020-06-20T00:00:00 GPST").unwrap();
    assert!(b.sat_state(g01, early).is_err());
    // GLONASS: at most 15 min from tb.
    let r01 = SatId::glonass(1);
    let t = ascent_core::time::parse_epoch("2020-06-25T00:15:18 GPST").unwrap();
    for r in b.records(r01) {
        let d = (t - r.reference()).to_seconds().abs();
        assert_eq!(r.is_valid_at(t), d <= 900.0);
    }
}

/// The record `select` picks is the newest valid one, as a search of every
/// record finds it (the satellite's span only skips that search where no
/// record is valid): over the whole day every 13 s, at each record's
/// validity edges ± 1 ns, in GPST and in UTC, for every satellite of the
/// real daily file (half of them have no record for hours at a time).
#[test]
fn select_is_the_newest_valid_record() {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let search = |sat, t| b.records(sat).iter().rev().find(|r| r.is_valid_at(t));
    let day = ascent_core::time::parse_epoch("2020-06-25T00:00:00 GPST").unwrap();
    let mut instants: Vec<hifitime::Epoch> = (0..6700)
        .map(|k| day + Duration::from_seconds(13.0 * k as f64 - 300.0))
        .collect();
    for sat in b.sats() {
        for r in b.records(sat) {
            let Some((from_s, to_s)) = r.validity_s() else {
                continue;
            };
            for edge in [from_s, to_s] {
                for ns in [-1.0, 0.0, 1.0] {
                    instants.push(r.reference() + Duration::from_seconds(edge + ns * 1e-9));
                }
            }
        }
    }
    let (mut found, mut none) = (0, 0);
    for t in instants {
        for t in [t, t.to_time_scale(hifitime::TimeScale::UTC)] {
            for sat in b.sats() {
                let chosen = b.select(sat, t);
                assert_eq!(chosen, search(sat, t), "{sat} at {t}");
                if chosen.is_some() {
                    found += 1;
                } else {
                    none += 1;
                }
            }
        }
    }
    assert!(
        found > 100_000 && none > 100_000,
        "{found} found, {none} none"
    );
}
