//! `inspect` on every radar-related test file, and on files that are not.

#![allow(clippy::unwrap_used)]

use ascent_radar::inspect::{inspect, FileKind};

fn bytes(path: &str) -> Vec<u8> {
    std::fs::read(format!(
        "{}/../../testdata/{path}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn count(d: &ascent_radar::inspect::Description, key: &str) -> usize {
    d.counts
        .iter()
        .find(|(k, _)| k == key)
        .map(|c| c.1)
        .unwrap()
}

#[test]
fn recognises_tdm_kvn_xml_radar_csv_and_stations() {
    for (path, kind) in [
        ("ccsds/TDMExample6.txt", FileKind::TdmKvn),
        ("ccsds/TDMExample6.xml", FileKind::TdmXml),
    ] {
        let d = inspect(&bytes(path), path, None).unwrap().unwrap();
        assert_eq!(d.kind, kind);
        assert_eq!(d.names, ["NORTH", "F07R07", "E7"]);
        assert_eq!((count(&d, "segments"), count(&d, "data lines")), (1, 20));
        assert_eq!(count(&d, "radar measurements"), 4);
        let (a, b) = d.span.unwrap();
        assert_eq!((b - a).to_seconds(), 7.0);
        let text = d.to_string();
        assert!(
            text.contains("CCSDS TDM") && text.contains("4 radar measurements"),
            "{text}"
        );
    }
    let d = inspect(&bytes("ccsds/TDMExample4.txt"), "4", None)
        .unwrap()
        .unwrap();
    assert_eq!(count(&d, "skipped: unsupported_range_units"), 5);
    let d = inspect(&bytes("radar/radar_small.csv"), "r.csv", None)
        .unwrap()
        .unwrap();
    assert_eq!(d.kind, FileKind::RadarCsv);
    assert_eq!(d.names.len(), 5);
    assert_eq!(
        (
            count(&d, "measurements"),
            count(&d, "with range"),
            count(&d, "with azimuth")
        ),
        (9, 8, 7)
    );
    assert_eq!((d.span.unwrap().1 - d.span.unwrap().0).to_seconds(), 690.0);
    let d = inspect(&bytes("radar/stations.csv"), "s.csv", None)
        .unwrap()
        .unwrap();
    assert_eq!((d.kind, count(&d, "stations")), (FileKind::StationsCsv, 4));
    assert_eq!(d.names[3], "Kolpashevo");
}

#[test]
fn broken_files_give_file_line_errors_and_others_are_not_claimed() {
    let e = inspect(&bytes("ccsds/TDM-data-wrong-keyword.txt"), "w.txt", None).unwrap_err();
    assert!(e.to_string().starts_with("w.txt:26: "), "{e}");
    let e = inspect(
        &bytes("ccsds/TDM-data-number-format-error.xml"),
        "n.xml",
        None,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("n.xml:47: "), "{e}");
    let text = String::from_utf8(bytes("radar/stations.csv"))
        .unwrap()
        .replace("63.3052", "x");
    let e = inspect(text.as_bytes(), "s.csv", None).unwrap_err();
    assert!(e.to_string().starts_with("s.csv:3: "), "{e}");
    assert_eq!(
        inspect(&bytes("nominal/two_cubic_arcs_ssk.csv"), "n.csv", None).unwrap(),
        None
    );
    assert_eq!(
        inspect(&[0x1f, 0x8b, 0xff, 0x00], "x.gz", None).unwrap(),
        None
    );
    assert_eq!(inspect(b"", "empty", None).unwrap(), None);
}
