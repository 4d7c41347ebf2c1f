//! CCSDS OPM (`read_opm`); what reads gives its first orbit (WGS-84) and,
//! when Earth-fixed, is written back with `write_opm` and read again.
#![no_main]

use ascent_core::earth::WGS84;
use ascent_fuzz::{text, SOURCE};
use ascent_orbit::opm::{read_opm, write_opm, OpmFrame};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = text(data);
    if let Ok(state) = read_opm(&text, SOURCE) {
        let _ = format!("{state:?}");
        if let Ok(orbit) = state.first_orbit(&WGS84) {
            let _ = format!("{orbit:?}");
        }
        if state.frame == OpmFrame::Itrf {
            let again = write_opm("FUZZ", state.epoch, &state.r_m, &state.v_mps);
            let _ = read_opm(&again, "again");
        }
    }
});
