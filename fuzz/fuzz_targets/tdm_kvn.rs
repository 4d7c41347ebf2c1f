//! CCSDS TDM in KVN (`read_tdm_kvn`, and `read_tdm`, which picks the
//! form itself, and `ascent inspect`); what reads is converted to radar
//! measurements, edited, written back as KVN (both the TDM itself and a TDM
//! built from the measurements) and read again. The line-fed reader
//! (`TdmKvnSegments`, what a streamed run reads) must give the same
//! measurements, skipped lines and first error as the whole-text one.
#![no_main]

use ascent_fuzz::{epoch, stations, text, SOURCE};
use ascent_radar::edit::{edit_stage1, FlightWindow};
use ascent_radar::tdm::{
    radar_tdm, read_tdm, read_tdm_kvn, write_tdm_kvn, RadarData, Tdm, TdmKvnSegments,
    TdmWriteOptions, TimeSystem,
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

/// The text fed a line at a time: each closed segment's measurements.
fn line_fed(text: &str) -> Result<RadarData, ascent_radar::measurement::ReadError> {
    let mut reader = TdmKvnSegments::new(SOURCE);
    let mut out = RadarData::default();
    for (i, line) in text.lines().enumerate() {
        if let Some(segment) = reader.line(i + 1, line)? {
            let data = segment.radar_measurements(SOURCE);
            out.measurements.extend(data.measurements);
            out.skipped.extend(data.skipped);
        }
    }
    reader.finish()?;
    Ok(out)
}

fuzz_target!(|data: &[u8]| {
    let _ = ascent_radar::inspect::inspect(data, SOURCE, None);
    let text = text(data);
    let whole = read_tdm_kvn(&text, SOURCE);
    match (&whole, line_fed(&text)) {
        (Ok(tdm), Ok(fed)) => assert_eq!(tdm.radar_measurements(SOURCE), fed),
        (Err(a), Err(b)) => assert_eq!(a, &b),
        (a, b) => panic!("whole {:?} against line-fed {:?}", a.is_ok(), b.is_ok()),
    }
    if let Ok(tdm) = whole {
        exercise(&tdm);
    }
    if let Ok(tdm) = read_tdm(&text, SOURCE) {
        exercise(&tdm);
    }
});
