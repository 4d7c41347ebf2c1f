//! Receiver-solution CSV (`load_pvt`, its σ and twelve covariance
//! columns), with and without an epoch override; what reads goes through
//! stage-1 checks (the covariance's positive-definiteness test among
//! them), is written back and read again.
#![no_main]

use ascent_fuzz::{epoch, text, SOURCE};
use ascent_radar::edit::FlightWindow;
use ascent_track::export::pvt_csv;
use ascent_track::files::load_pvt;
use ascent_track::stage1::check_window;
use hifitime::Duration;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = text(data);
    for over in [None, Some(epoch())] {
        let Ok(loaded) = load_pvt(&text, SOURCE, over) else {
            continue;
        };
        let Some(first) = loaded.measurements.first() else {
            continue;
        };
        let t0 = first.epoch;
        let window = FlightWindow {
            start: t0,
            end: t0 + Duration::from_seconds(600.0),
        };
        for m in &loaded.measurements {
            let _ = check_window(m.epoch, &window);
            let _ = m.payload.gnss().map(|g| g.check());
        }
        let _ = load_pvt(&pvt_csv(&loaded.measurements, t0), "again", None);
    }
});
