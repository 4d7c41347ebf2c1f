//! SP3-c/d precise orbits, plain or gzip (`decode_bytes` then `parse_sp3`;
//! valid UTF-8 is also given as is), and `ascent inspect`'s summary; what
//! reads becomes an `Sp3Source` (alone and with the real broadcast's
//! extras) interpolated at each epoch, between epochs and past the ends.
#![no_main]

use ascent_fuzz::{broadcast, each_text, SOURCE};
use ascent_gnss::sp3::{parse_sp3, Sp3};
use ascent_gnss::tools::inspect_text;
use ascent_gnss::{SatelliteSource, Sp3Source};
use hifitime::Duration;
use libfuzzer_sys::fuzz_target;

fn exercise(sp3: &Sp3) {
    let plain = Sp3Source::new(sp3);
    let low = Sp3Source::new(sp3).with_order(1);
    let extras = Sp3Source::new(sp3).with_broadcast_extras(broadcast());
    let sats: Vec<_> = plain.sats().take(8).collect();
    let epochs: Vec<_> = sp3.epochs.iter().map(|e| e.epoch).collect();
    let mut times: Vec<_> = epochs.iter().take(6).copied().collect();
    if let (Some(&first), Some(&last)) = (epochs.first(), epochs.last()) {
        times.push(first - Duration::from_seconds(60.0));
        times.push(first + Duration::from_seconds(450.0));
        times.push(last + Duration::from_seconds(60.0));
        times.push(first + (last - first) * 0.5);
    }
    for sat in sats {
        let _ = sp3.position(0, sat);
        for &t in &times {
            for src in [&plain, &low, &extras] {
                let _ = src.sat_state(sat, t);
                let _ = src.glonass_channel(sat);
            }
        }
    }
}

fn run(text: &str) {
    if let Ok(sp3) = parse_sp3(SOURCE, text) {
        exercise(&sp3);
    }
    if let Ok(summary) = inspect_text(SOURCE, text) {
        let _ = summary.to_string();
    }
}

fuzz_target!(|data: &[u8]| each_text(data, run));
