//! Bad input never panics: random bytes and mutated copies (truncated,
//! byte-flipped, spliced) of the real test files go to every reader; each
//! must return `Ok` or a typed error, and what reads must go on through the
//! conversion, the editor, the writer and a re-read without a panic.

#![allow(clippy::unwrap_used)]

use ascent_core::time::parse_epoch;
use ascent_radar::csv::read_radar_csv;
use ascent_radar::edit::{edit_stage1, FlightWindow};
use ascent_radar::inspect::inspect;
use ascent_radar::measurement::as_text;
use ascent_radar::station::{read_stations_csv, stations_from_toml, stations_to_toml, Station};
use ascent_radar::tdm::{
    radar_tdm, read_tdm, read_tdm_kvn, read_tdm_xml, write_tdm_kvn, TdmWriteOptions, TimeSystem,
};
use proptest::prelude::*;

const FILES: [&str; 10] = [
    "ccsds/TDMExample6.txt",
    "ccsds/TDMExample6.xml",
    "ccsds/TDMExample2.txt",
    "ccsds/TDMExample4.txt",
    "ccsds/TDM-data-number-format-error.txt",
    "ccsds/TDM-data-wrong-keyword.txt",
    "ccsds/TDM-data-number-format-error.xml",
    "radar/stations.csv",
    "radar/radar_small.csv",
    "nominal/two_cubic_arcs_ssk.csv",
];

fn corpus() -> Vec<Vec<u8>> {
    let mut files: Vec<Vec<u8>> = FILES
        .iter()
        .map(|f| {
            std::fs::read(format!("{}/../../testdata/{f}", env!("CARGO_MANIFEST_DIR"))).unwrap()
        })
        .collect();
    let stations = read_stations_csv(&String::from_utf8_lossy(&files[7]), "s").unwrap();
    files.push(stations_to_toml(&stations).unwrap().into_bytes());
    files
}

fn stations() -> Vec<Station> {
    let text = std::fs::read_to_string(format!(
        "{}/../../testdata/radar/stations.csv",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    read_stations_csv(&text, "s").unwrap()
}

/// Feeds one input to every reader; panics only if a reader panics.
fn feed(bytes: &[u8]) {
    let _ = inspect(bytes, "fuzz", None);
    let text = match as_text(bytes, "fuzz") {
        Ok(t) => t.to_string(),
        Err(e) => {
            assert!(e.line >= 1);
            String::from_utf8_lossy(bytes).into_owned()
        }
    };
    let _ = read_stations_csv(&text, "fuzz");
    let _ = stations_from_toml(&text, "fuzz");
    let _ = read_tdm_kvn(&text, "fuzz");
    let _ = read_tdm_xml(&text, "fuzz");
    let epoch = parse_epoch("2024-03-20T12:00:00 UTC").unwrap();
    if let Ok(f) =
        read_radar_csv(&text, "fuzz", None).or_else(|_| read_radar_csv(&text, "fuzz", Some(epoch)))
    {
        let window = FlightWindow {
            start: f.epoch,
            end: f.epoch + hifitime::Duration::from_seconds(600.0),
        };
        assert_eq!(
            edit_stage1(&f.measurements, &stations(), &window).len(),
            f.measurements.len()
        );
    }
    if let Ok(tdm) = read_tdm(&text, "fuzz") {
        let r = tdm.radar_measurements("fuzz");
        let options = TdmWriteOptions {
            originator: "F".into(),
            vehicle: "V".into(),
            time_system: TimeSystem::Utc,
            creation_date: epoch,
        };
        let _ = read_tdm(
            &write_tdm_kvn(&radar_tdm(&r.measurements, &options)),
            "again",
        );
        let _ = read_tdm(&write_tdm_kvn(&tdm), "again");
    }
}

#[derive(Debug, Clone)]
enum Mutation {
    Truncate(usize),
    Flip(usize, u8),
    Insert(usize, Vec<u8>),
    Delete(usize, usize),
    DuplicateLine(usize),
}

fn apply(mut b: Vec<u8>, muts: &[Mutation]) -> Vec<u8> {
    for m in muts {
        let n = b.len().max(1);
        match m {
            Mutation::Truncate(i) => b.truncate(i % n),
            Mutation::Flip(i, v) => {
                if !b.is_empty() {
                    b[i % n] = *v;
                }
            }
            Mutation::Insert(i, bytes) => {
                let at = (i % n).min(b.len());
                b.splice(at..at, bytes.iter().copied());
            }
            Mutation::Delete(i, len) => {
                let at = (i % n).min(b.len());
                let end = (at + len).min(b.len());
                b.drain(at..end);
            }
            Mutation::DuplicateLine(i) => {
                let at = (i % n).min(b.len());
                let start = b[..at]
                    .iter()
                    .rposition(|&c| c == b'\n')
                    .map_or(0, |p| p + 1);
                let end = b[at..]
                    .iter()
                    .position(|&c| c == b'\n')
                    .map_or(b.len(), |p| at + p + 1);
                let line: Vec<u8> = b[start..end].to_vec();
                b.splice(end..end, line);
            }
        }
    }
    b
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Bytes that matter to the grammars, as well as any byte at all.
    let interesting = prop_oneof![
        any::<u8>(),
        Just(b'\n'),
        Just(b','),
        Just(b'='),
        Just(b'<'),
        Just(b'-'),
        Just(b'9'),
        Just(b' ')
    ];
    prop_oneof![
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), interesting).prop_map(|(i, v)| Mutation::Flip(i, v)),
        (any::<usize>(), prop::collection::vec(any::<u8>(), 1..12))
            .prop_map(|(i, v)| Mutation::Insert(i, v)),
        (any::<usize>(), 1..40usize).prop_map(|(i, n)| Mutation::Delete(i, n)),
        any::<usize>().prop_map(Mutation::DuplicateLine),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 384, ..ProptestConfig::default() })]

    #[test]
    fn mutated_real_files_never_panic(which in 0..11usize, muts in prop::collection::vec(mutation(), 1..6)) {
        let files = corpus();
        feed(&apply(files[which % files.len()].clone(), &muts));
    }

    #[test]
    fn random_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..600)) {
        feed(&bytes);
    }

    #[test]
    fn random_text_with_format_markers_never_panic(
        lines in prop::collection::vec(prop_oneof![
            Just("CCSDS_TDM_VERS = 1.0".to_string()),
            Just("META_START".to_string()),
            Just("META_STOP".to_string()),
            Just("DATA_START".to_string()),
            Just("DATA_STOP".to_string()),
            Just("TIME_SYSTEM = UTC".to_string()),
            Just("PARTICIPANT_1 = A".to_string()),
            Just("PATH = 1,1".to_string()),
            Just("TIMETAG_REF = TRANSMIT".to_string()),
            Just("time_s,station,range_m,az_rad,el_rad".to_string()),
            Just("# epoch: 2024-03-20T12:00:00 UTC".to_string()),
            "[A-Z_]{1,12} = [0-9T:.-]{0,22} [0-9eE.+-]{0,12}",
            "[0-9.eE+-]{0,8},[A-Za-z]{0,5},[0-9.eE+-]{0,8},[0-9.naNif-]{0,5},[0-9.-]{0,5}",
        ], 0..30)
    ) {
        feed(lines.join("\n").as_bytes());
    }
}
