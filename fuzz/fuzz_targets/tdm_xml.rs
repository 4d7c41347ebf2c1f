//! CCSDS TDM in XML (`read_tdm_xml`; `read_tdm`, which picks the form by
//! its first character, reads the KVN written back, and `ascent inspect`); what reads is converted to radar
//! measurements, edited, written back as KVN (both the TDM itself and a TDM
//! built from the measurements) and read again. The same text fed a line
//! at a time (`TdmXmlSegments`, what a streamed run reads) may refuse what
//! the whole read takes (the feed then reads the file whole), but what it
//! takes must be the whole read's segments, all of them or those asked for.
#![no_main]

use ascent_fuzz::{epoch, stations, text, SOURCE};
use ascent_radar::edit::{edit_stage1, FlightWindow};
use ascent_radar::measurement::ReadError;
use ascent_radar::tdm::{
    radar_tdm, read_tdm, read_tdm_xml, write_tdm_kvn, Segment, Tdm, TdmWriteOptions,
    TdmXmlSegments, TimeSystem,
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

/// The odd segments below this are the ones asked for by `odd_only`.
const ODD_BELOW: usize = 64;

/// The segments of `text` fed a line at a time (the odd ones below
/// [`ODD_BELOW`] and the first when `odd_only`), with their numbers, and
/// whether every one was cut out before the end.
fn line_fed(text: &str, odd_only: bool) -> Result<(Vec<(usize, Segment)>, bool), ReadError> {
    let mut reader = TdmXmlSegments::new(SOURCE);
    if odd_only {
        reader = reader.only((1..ODD_BELOW).step_by(2));
    }
    let mut segments = Vec::new();
    for (i, line) in text.lines().enumerate() {
        segments.extend(reader.line(i + 1, line)?);
    }
    if odd_only {
        return Ok((segments, true));
    }
    let rest = reader.finish()?;
    let cut = rest.is_empty();
    segments.extend(rest);
    Ok((segments, cut))
}

fuzz_target!(|data: &[u8]| {
    let _ = ascent_radar::inspect::inspect(data, SOURCE, None);
    let text = text(data);
    let whole = read_tdm_xml(&text, SOURCE);
    if let Ok((fed, cut)) = line_fed(&text, false) {
        let Ok(tdm) = &whole else {
            panic!("line-fed takes what the whole read refuses: {whole:?}");
        };
        let numbered: Vec<_> = tdm.segments.iter().cloned().enumerate().collect();
        assert_eq!(numbered, fed);
        // The feed streams a file only when every segment was cut out.
        if let (true, Ok((odd, _))) = (cut, line_fed(&text, true)) {
            let wanted = |(i, _): &(usize, Segment)| *i == 0 || (i % 2 == 1 && *i < ODD_BELOW);
            let expected: Vec<_> = numbered.into_iter().filter(wanted).collect();
            assert_eq!(expected, odd);
        }
    }
    if let Ok(tdm) = whole {
        exercise(&tdm);
    }
});
