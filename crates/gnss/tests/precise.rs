//! Broadcast orbits against the GRGS MGEX final precise orbit of the same
//! day (SP3-c, IGb14): every GPS and GLONASS satellite at every SP3 epoch
//! where its broadcast record is valid.

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use ascent_gnss::nav::read_nav;
use ascent_gnss::sp3::read_sp3;
use ascent_gnss::{Broadcast, SatelliteSource, System};
use common::*;

const C: f64 = ascent_core::earth::SPEED_OF_LIGHT_MPS;

struct Stats {
    n: usize,
    sum_sq: f64,
    max_m: f64,
}

fn compare() -> (Stats, Stats, Vec<f64>) {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let sp3 = read_sp3(&data(SP3)).unwrap();
    let mut gps = Stats {
        n: 0,
        sum_sq: 0.0,
        max_m: 0.0,
    };
    let mut glo = Stats {
        n: 0,
        sum_sq: 0.0,
        max_m: 0.0,
    };
    let mut clock_residuals_s = Vec::new();
    for ep in &sp3.epochs {
        let mut clk = Vec::new();
        for p in &ep.positions {
            let stats = match p.sat.system {
                System::Gps => &mut gps,
                System::Glonass => &mut glo,
                _ => continue,
            };
            let Ok(s) = b.sat_state(p.sat, ep.epoch) else {
                continue;
            };
            let err = (s.pos_m - p.pos_m).norm();
            stats.n += 1;
            stats.sum_sq += err * err;
            stats.max_m = stats.max_m.max(err);
            if let (System::Gps, Some(c)) = (p.sat.system, p.clock_s) {
                let rel_s = -2.0 * s.pos_m.dot(&s.vel_mps) / (C * C);
                clk.push(s.clock_s - rel_s - c);
            }
        }
        // SP3 clocks have their own datum: remove the epoch's median.
        clk.sort_by(f64::total_cmp);
        if let Some(&med) = clk.get(clk.len() / 2) {
            clock_residuals_s.extend(clk.iter().map(|c| c - med));
        }
    }
    (gps, glo, clock_residuals_s)
}

#[test]
fn broadcast_orbits_match_the_precise_orbit() {
    let (gps, glo, _) = compare();
    // The independent check of the shared README had n = 2079 and 877.
    assert!(gps.n >= 2000, "GPS samples {}", gps.n);
    assert!(glo.n >= 800, "GLONASS samples {}", glo.n);
    let rms = |s: &Stats| (s.sum_sq / s.n as f64).sqrt();
    assert!(rms(&gps) <= 2.5, "GPS RMS {} m", rms(&gps));
    assert!(rms(&glo) <= 5.0, "GLONASS RMS {} m", rms(&glo));
    assert!(
        gps.max_m <= 10.0 && glo.max_m <= 10.0,
        "max {} / {} m",
        gps.max_m,
        glo.max_m
    );
}

/// IGS precise clocks leave out the periodic relativistic term, which users
/// add as −2 r·v/c² (IERS Conventions 2010, eq. 10.9). Our broadcast clock
/// carries it as F·e·√A·sin E (IS-GPS-200); removing it in the IERS form
/// from the same state leaves the broadcast clock error, a few ns, once each
/// epoch's clock datum is removed. (The term alone reaches ±23 ns at e = 0.01.)
#[test]
fn broadcast_gps_clocks_match_the_precise_clocks() {
    let (_, _, res) = compare();
    assert!(res.len() >= 2000);
    let rms = (res.iter().map(|r| r * r).sum::<f64>() / res.len() as f64).sqrt();
    assert!(rms < 3e-9, "clock RMS {} ns", rms * 1e9);
}
