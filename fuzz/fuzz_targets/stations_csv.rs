//! Stations CSV (`read_stations_csv`); what reads is validated, placed in
//! ECEF, written back (CSV and TOML) and read again.
#![no_main]

use ascent_fuzz::{text, SOURCE};
use ascent_radar::station::{
    read_stations_csv, stations_from_toml, stations_to_toml, write_stations_csv,
};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = text(data);
    if let Ok(stations) = read_stations_csv(&text, SOURCE) {
        for s in &stations {
            let _ = s.validate();
            let _ = s.ecef_m();
        }
        let _ = read_stations_csv(&write_stations_csv(&stations), "again");
        if let Ok(toml) = stations_to_toml(&stations) {
            let _ = stations_from_toml(&toml, "again");
        }
    }
});
