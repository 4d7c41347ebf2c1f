//! RINEX 3 navigation files, plain or gzip (`decode_bytes` then
//! `parse_nav`; valid UTF-8 is also given to `parse_nav` as is), and
//! `ascent inspect`'s summary; what reads becomes a `Broadcast` whose
//! satellites are evaluated at each record's reference time and 10 min
//! later, range-predicted from a receiver, and written as `ascent
//! ephemeris` CSV over the first two hours.
#![no_main]

use ascent_fuzz::{each_text, SOURCE};
use ascent_gnss::model::{predict, Corrections, Receiver};
use ascent_gnss::nav::{parse_nav, NavData};
use ascent_gnss::tools::{inspect_text, write_ephemeris_csv, EphemerisRequest};
use ascent_gnss::{Broadcast, SatelliteSource};
use hifitime::Duration;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

fn exercise(nav: &NavData) {
    let b = Broadcast::new(nav);
    let rx = Receiver {
        pos_m: Vector3::new(3_582_105.0, 532_590.0, 5_232_755.0),
        ..Default::default()
    };
    let corr = Corrections {
        klobuchar: b.klobuchar(),
        troposphere: true,
    };
    let sats: Vec<_> = b.sats().take(64).collect();
    for &sat in &sats {
        let _ = b.glonass_channel(sat);
        for rec in b.records(sat).iter().take(4) {
            let t = rec.reference();
            for t in [t, t + Duration::from_seconds(600.0)] {
                let _ = b.sat_state(sat, t);
                let _ = predict(&b, sat, t, &rx, &corr);
            }
        }
    }
    if let Some((from, _)) = b.span() {
        let req = EphemerisRequest {
            from,
            to: from + Duration::from_seconds(7200.0),
            step_s: 900.0,
            sats: None,
        };
        let mut out = Vec::new();
        let _ = write_ephemeris_csv(&b, &req, &mut out);
    }
}

fn run(text: &str) {
    if let Ok(nav) = parse_nav(SOURCE, text) {
        exercise(&nav);
    }
    if let Ok(summary) = inspect_text(SOURCE, text) {
        let _ = summary.to_string();
    }
}

fuzz_target!(|data: &[u8]| each_text(data, run));
