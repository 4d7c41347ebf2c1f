//! Scenario TOML (`Scenario::from_toml`, which validates); what reads is
//! written back as TOML and read again, and its stations as CSV.
#![no_main]

use ascent_fuzz::{text, SOURCE};
use ascent_radar::station::{read_stations_csv, write_stations_csv};
use ascent_sim::scenario::Scenario;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = text(data);
    if let Ok(scenario) = Scenario::from_toml(&text, SOURCE) {
        if let Ok(again) = scenario.to_toml() {
            let _ = Scenario::from_toml(&again, "again");
        }
        for s in &scenario.stations {
            let _ = s.ecef_m();
        }
        let _ = read_stations_csv(&write_stations_csv(&scenario.stations), "again");
    }
});
