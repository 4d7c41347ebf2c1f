//! Broadcast orbits against the GRGS MGEX final precise orbit of the same
//! day (SP3-c, IGb14): every GPS, GLONASS and Galileo satellite at every
//! SP3 epoch where its broadcast record is valid.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::nav::read_nav;
use ascent_gnss::sp3::read_sp3;
use ascent_gnss::{Broadcast, SatelliteSource, System};
use common::*;
use std::collections::BTreeMap;

const C: f64 = ascent_core::earth::SPEED_OF_LIGHT_MPS;

#[derive(Default)]
struct Stats {
    n: usize,
    sum_sq: f64,
    max_m: f64,
}

impl Stats {
    fn rms_m(&self) -> f64 {
        (self.sum_sq / self.n as f64).sqrt()
    }
}

/// Orbit errors by system, and clock residuals (s) by system once each
/// epoch's clock datum is removed.
fn compare() -> (BTreeMap<System, Stats>, BTreeMap<System, Vec<f64>>) {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let sp3 = read_sp3(&data(SP3)).unwrap();
    let mut orbits = BTreeMap::<System, Stats>::new();
    let mut clocks = BTreeMap::<System, Vec<f64>>::new();
    for ep in &sp3.epochs {
        let mut clk = BTreeMap::<System, Vec<f64>>::new();
        for p in &ep.positions {
            let Ok(s) = b.sat_state(p.sat, ep.epoch) else {
                continue;
            };
            let err = (s.pos_m - p.pos_m).norm();
            let stats = orbits.entry(p.sat.system).or_default();
            stats.n += 1;
            stats.sum_sq += err * err;
            stats.max_m = stats.max_m.max(err);
            if let (System::Gps | System::Galileo, Some(c)) = (p.sat.system, p.clock_s) {
                let rel_s = -2.0 * s.pos_m.dot(&s.vel_mps) / (C * C);
                clk.entry(p.sat.system)
                    .or_default()
                    .push(s.clock_s - rel_s - c);
            }
        }
        // SP3 clocks have their own datum per system: remove the epoch's median.
        for (system, mut c) in clk {
            c.sort_by(f64::total_cmp);
            if let Some(&med) = c.get(c.len() / 2) {
                clocks
                    .entry(system)
                    .or_default()
                    .extend(c.iter().map(|x| x - med));
            }
        }
    }
    (orbits, clocks)
}

fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|r| r * r).sum::<f64>() / v.len() as f64).sqrt()
}

#[test]
fn broadcast_orbits_match_the_precise_orbit() {
    let (orbits, _) = compare();
    let (gps, glo) = (&orbits[&System::Gps], &orbits[&System::Glonass]);
    // The independent check of the shared README had n = 2079 and 877.
    assert!(gps.n >= 2000, "GPS samples {}", gps.n);
    assert!(glo.n >= 800, "GLONASS samples {}", glo.n);
    assert!(gps.rms_m() <= 2.5, "GPS RMS {} m", gps.rms_m());
    assert!(glo.rms_m() <= 5.0, "GLONASS RMS {} m", glo.rms_m());
    assert!(
        gps.max_m <= 10.0 && glo.max_m <= 10.0,
        "max {} / {} m",
        gps.max_m,
        glo.max_m
    );
}

/// Galileo's broadcast orbits are the best of the three (its SISE is
/// specified at 7 m at 95 % but is a few decimetres in orbit): the bound is
/// the one issue #19 set, 3-D RMS ≤ 1.5 m and max ≤ 6 m over the day,
/// without correcting the antenna offset (SP3 is the centre of mass).
#[test]
fn galileo_broadcast_orbits_match_the_precise_orbit() {
    let (orbits, _) = compare();
    let gal = &orbits[&System::Galileo];
    // 22 satellites of the SP3 file have records; measured n 1274, RMS
    // 0.896 m, max 1.338 m.
    assert!(gal.n >= 1200, "Galileo samples {}", gal.n);
    assert!(gal.rms_m() <= 1.5, "Galileo RMS {} m", gal.rms_m());
    assert!(gal.max_m <= 6.0, "Galileo max {} m", gal.max_m);
}

/// IGS precise clocks leave out the periodic relativistic term, which users
/// add as −2 r·v/c² (IERS Conventions 2010, eq. 10.9). Our broadcast clock
/// carries it as F·e·√A·sin E (IS-GPS-200, Galileo ICD §5.1.4); removing it
/// in the IERS form from the same state leaves the broadcast clock error,
/// a few ns, once each epoch's clock datum is removed. (The term alone
/// reaches ±23 ns at e = 0.01.)
#[test]
fn broadcast_clocks_match_the_precise_clocks() {
    let (_, clocks) = compare();
    let (gps, gal) = (&clocks[&System::Gps], &clocks[&System::Galileo]);
    assert!(gps.len() >= 2000 && gal.len() >= 1200);
    assert!(rms(gps) < 3e-9, "GPS clock RMS {} ns", rms(gps) * 1e9);
    assert!(rms(gal) < 3e-9, "Galileo clock RMS {} ns", rms(gal) * 1e9);
}

#[test]
#[ignore = "prints the figures of docs/gnss.md"]
fn print_broadcast_against_precise() {
    let (orbits, clocks) = compare();
    for (system, s) in &orbits {
        let clock = clocks.get(system).map_or(f64::NAN, |c| rms(c) * 1e9);
        println!(
            "{system:?}: n {} RMS {:.3} m max {:.3} m clock RMS {clock:.3} ns",
            s.n,
            s.rms_m(),
            s.max_m
        );
    }
}
