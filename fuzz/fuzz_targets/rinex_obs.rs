//! RINEX 2 and 3 observation files (Hatanaka or not), plain, gzip or .Z (`decode_bytes` then
//! `parse_obs`; valid UTF-8 is also given as is), `ascent inspect`'s
//! summary and the CLI's `load_obs` (pseudoranges and pseudorange-rates);
//! the first epochs that read are solved for a position against the real
//! broadcast file of `testdata/gnss`.
#![no_main]

use ascent_fuzz::{broadcast, each_text, SOURCE};
use ascent_gnss::obs::parse_obs;
use ascent_gnss::System;
use ascent_gnss::spp::solve_position;
use ascent_gnss::tools::inspect_text;
use ascent_track::files::load_obs;
use libfuzzer_sys::fuzz_target;
use nalgebra::Vector3;

fn run(text: &str) {
    if let Ok(obs) = parse_obs(SOURCE, text) {
        let start = obs.header.approx_pos_m.unwrap_or_else(Vector3::zeros);
        for ep in obs.epochs.iter().take(4) {
            let _ = solve_position(broadcast(), ep, &Default::default(), start);
        }
    }
    let systems = [System::Gps, System::Glonass, System::Galileo];
    let _ = load_obs(text, SOURCE, Some(broadcast()), &systems);
    if let Ok(summary) = inspect_text(SOURCE, text) {
        let _ = summary.to_string();
    }
}

fuzz_target!(|data: &[u8]| each_text(data, run));
