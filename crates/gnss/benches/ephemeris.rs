//! Broadcast ephemeris evaluation per satellite-epoch (issue 9), on the
//! real navigation file `testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz`
//! (2020-06-25): every GPS (IS-GPS-200 Keplerian) and every GLONASS
//! (ICD RK4 integration from t_b) satellite every 30 s over 06:00–07:00
//! GPST, the default scenario's hour, through `SatelliteSource::sat_state`
//! (record selection, evaluation, finiteness check) as the channels use it.
//! The throughput column is satellite-epochs per second.
//!
//! `cargo bench -p ascent-gnss --bench ephemeris`

#![allow(clippy::expect_used)]

use ascent_gnss::nav::read_nav;
use ascent_gnss::{Broadcast, SatId, SatelliteSource, System};
use divan::{black_box, counter::ItemsCount, Bencher};
use hifitime::{Duration, Epoch, TimeScale};
use std::path::Path;
use std::sync::OnceLock;

fn main() {
    divan::main();
}

fn broadcast() -> &'static Broadcast {
    static B: OnceLock<Broadcast> = OnceLock::new();
    B.get_or_init(|| {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz");
        Broadcast::new(&read_nav(&path).expect("the NAV file"))
    })
}

/// Every (satellite, epoch) of `system` with a valid record in the hour.
fn cases(system: System) -> Vec<(SatId, Epoch)> {
    let b = broadcast();
    let start = Epoch::from_gregorian(2020, 6, 25, 6, 0, 0, 0, TimeScale::GPST);
    let mut out = Vec::new();
    for sat in b.sats().filter(|s| s.system == system) {
        for k in 0..120 {
            let t = start + Duration::from_seconds(30.0 * k as f64);
            if b.sat_state(sat, t).is_ok() {
                out.push((sat, t));
            }
        }
    }
    out
}

fn run(bencher: Bencher, system: System) {
    let b = broadcast();
    let cases = cases(system);
    assert!(cases.len() > 1000, "{} cases", cases.len());
    bencher.counter(ItemsCount::new(cases.len())).bench(|| {
        let mut sum = 0.0;
        for &(sat, t) in &cases {
            if let Ok(s) = b.sat_state(black_box(sat), black_box(t)) {
                sum += s.pos_m.x + s.clock_s;
            }
        }
        sum
    });
}

/// GPS: the Keplerian broadcast orbit.
#[divan::bench(sample_count = 20)]
fn gps_sat_state(bencher: Bencher) {
    run(bencher, System::Gps);
}

/// GLONASS: RK4 integration of the broadcast state from t_b.
#[divan::bench(sample_count = 20)]
fn glonass_sat_state(bencher: Bencher) {
    run(bencher, System::Glonass);
}
