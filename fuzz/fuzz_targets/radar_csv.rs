//! Radar measurement CSV (`read_radar_csv`), with and without an epoch
//! override, and `ascent inspect`'s recognition of the same bytes; what
//! reads goes through stage-1 editing against the test stations, is written
//! back and read again.
#![no_main]

use ascent_fuzz::{epoch, stations, text, SOURCE};
use ascent_radar::csv::{read_radar_csv, write_radar_csv, RadarCsv};
use ascent_radar::edit::{edit_stage1, FlightWindow};
use ascent_radar::measurement::as_text;
use hifitime::Duration;
use libfuzzer_sys::fuzz_target;

fn exercise(f: &RadarCsv) {
    let window = FlightWindow {
        start: f.epoch,
        end: f.epoch + Duration::from_seconds(600.0),
    };
    let _ = edit_stage1(&f.measurements, stations(), &window);
    for m in &f.measurements {
        let _ = m.to_observation(m.present_mask());
    }
    let _ = read_radar_csv(&write_radar_csv(&f.measurements, f.epoch), "again", None);
}

fuzz_target!(|data: &[u8]| {
    let _ = as_text(data, SOURCE);
    let _ = ascent_radar::inspect::inspect(data, SOURCE, Some(epoch()));
    let text = text(data);
    if let Ok(f) = read_radar_csv(&text, SOURCE, None) {
        exercise(&f);
    }
    if let Ok(f) = read_radar_csv(&text, SOURCE, Some(epoch())) {
        exercise(&f);
    }
});
