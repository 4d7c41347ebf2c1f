//! CCSDS TDM in XML (`read_tdm_xml`, and `read_tdm`, which picks the
//! form itself, and `ascent inspect`); what reads is converted to radar
//! measurements, edited, written back as KVN (both the TDM itself and a TDM
//! built from the measurements) and read again.
#![no_main]

use ascent_fuzz::{epoch, stations, text, SOURCE};
use ascent_radar::edit::{edit_stage1, FlightWindow};
use ascent_radar::tdm::{
    radar_tdm, read_tdm, read_tdm_xml, write_tdm_kvn, Tdm, TdmWriteOptions, TimeSystem,
};
use hifitime::Duration;
use libfuzzer_sys::fuzz_target;

fn exercise(tdm: &Tdm) {
    let _ = tdm.data_count();
    let span = tdm.span();
    let r = tdm.radar_measurements(SOURCE);
    for s in &r.skipped {
        let _ = format!("{s:?}");
    }
    if let Some((start, end)) = span {
        let window = FlightWindow {
            start,
            end: end + Duration::from_seconds(1.0),
        };
        let _ = edit_stage1(&r.measurements, stations(), &window);
    }
    let options = TdmWriteOptions {
        originator: "FUZZ".into(),
        vehicle: "V".into(),
        time_system: TimeSystem::Utc,
        creation_date: epoch(),
    };
    let _ = read_tdm(
        &write_tdm_kvn(&radar_tdm(&r.measurements, &options)),
        "again",
    );
    let _ = read_tdm(&write_tdm_kvn(tdm), "again");
}

fuzz_target!(|data: &[u8]| {
    let _ = ascent_radar::inspect::inspect(data, SOURCE, None);
    let text = text(data);
    if let Ok(tdm) = read_tdm_xml(&text, SOURCE) {
        exercise(&tdm);
    }
    if let Ok(tdm) = read_tdm(&text, SOURCE) {
        exercise(&tdm);
    }
});
