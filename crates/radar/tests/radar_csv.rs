//! The radar CSV reader and stage-1 editing on testdata/radar.

#![allow(clippy::unwrap_used)]

use ascent_core::time::parse_epoch;
use ascent_radar::csv::{read_radar_csv, write_radar_csv};
use ascent_radar::edit::{edit_stage1, Disposition, FlightWindow};
use ascent_radar::measurement::ReadErrorKind;
use ascent_radar::station::read_stations_csv;
use hifitime::Duration;

fn testdata(name: &str) -> String {
    let path = format!("{}/../../testdata/radar/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn reads_every_row_with_values_and_lines() {
    let f = read_radar_csv(&testdata("radar_small.csv"), "radar_small.csv", None).unwrap();
    assert_eq!(f.epoch, parse_epoch("1998-01-29T16:33:42 UTC").unwrap());
    assert_eq!(f.measurements.len(), 9);
    let m = &f.measurements[1];
    assert_eq!(m.station, "Dzhusaly");
    assert_eq!(m.epoch, f.epoch + Duration::from_seconds(10.0));
    assert_eq!(
        (m.range_m, m.az_rad, m.el_rad),
        (Some(98000.25), None, Some(0.0911))
    );
    assert_eq!(m.origin.line, 5);
    assert_eq!(&*m.origin.source_name, "radar_small.csv");
    assert_eq!(f.measurements[4].range_m, None);
    assert!(f.measurements[6].range_m.unwrap().is_nan());
}

#[test]
fn stage1_gives_every_row_a_disposition() {
    let f = read_radar_csv(&testdata("radar_small.csv"), "radar_small.csv", None).unwrap();
    let stations = read_stations_csv(&testdata("stations.csv"), "stations.csv").unwrap();
    assert_eq!(stations.len(), 4);
    let window = FlightWindow {
        start: f.epoch,
        end: f.epoch + Duration::from_seconds(600.0),
    };
    let d = edit_stage1(&f.measurements, &stations, &window);
    let codes: Vec<&str> = d
        .iter()
        .map(|d| match d {
            Disposition::Accepted { .. } => "accepted",
            Disposition::Rejected { reason, .. } => reason.code(),
        })
        .collect();
    assert_eq!(
        codes,
        [
            "accepted",
            "accepted",
            "accepted",
            "duplicate_time",
            "below_elevation_mask",
            "negative_range",
            "not_finite",
            "outside_window",
            "unknown_station"
        ]
    );
}

#[test]
fn epoch_override_and_errors() {
    let text = testdata("radar_small.csv");
    let other = parse_epoch("2024-03-20T12:00:00 UTC").unwrap();
    let f = read_radar_csv(&text, "r.csv", Some(other)).unwrap();
    assert_eq!(f.epoch, other);
    assert_eq!(
        f.measurements[0].epoch,
        other + Duration::from_seconds(10.0)
    );
    let no_epoch = text.replace("# epoch: 1998-01-29T16:33:42 UTC\n", "");
    let e = read_radar_csv(&no_epoch, "r.csv", None).unwrap_err();
    assert_eq!(e.kind, ReadErrorKind::MissingEpoch);
    assert!(read_radar_csv(&no_epoch, "r.csv", Some(other)).is_ok());
    // Read a line at a time, the first error in the file is the one given:
    // a header with no epoch before it is refused at the header, whatever
    // comes after (an `# epoch:` after the header included).
    let late_epoch = format!("{no_epoch}# epoch: 1998-01-29T16:33:42 UTC\n");
    let e = read_radar_csv(&late_epoch, "r.csv", None).unwrap_err();
    assert_eq!(e.kind, ReadErrorKind::MissingEpoch);
    assert_eq!(
        e.line,
        no_epoch
            .lines()
            .position(|l| l.starts_with("time_s"))
            .unwrap()
            + 1
    );
    // A second `# epoch:` is refused at its line (it had silently won).
    let twice = text.replacen(
        "# epoch: 1998-01-29T16:33:42 UTC\n",
        "# epoch: 1998-01-29T16:33:42 UTC\n# epoch: 1998-01-29T17:33:42 UTC\n",
        1,
    );
    let e = read_radar_csv(&twice, "r.csv", None).unwrap_err();
    assert!(
        e.to_string().contains("given twice (first at line 1)"),
        "{e}"
    );
    assert_eq!(e.line, 2);
    let bad = text.replace("12500.5", "12500.5.5");
    let e = read_radar_csv(&bad, "r.csv", None).unwrap_err();
    assert_eq!(e.line, 4);
    assert!(
        e.to_string().starts_with("r.csv:4: range_m: \"12500.5.5\""),
        "{e}"
    );
    let e = read_radar_csv(&text.replace("el_rad", "el_deg"), "r.csv", None).unwrap_err();
    assert_eq!(e.line, 3);
    let e = read_radar_csv(
        &text.replace("13.0,Kolpashevo,-5,,", "13.0,Kolpashevo,-5"),
        "r.csv",
        None,
    )
    .unwrap_err();
    assert_eq!(
        (e.line, e.kind.clone()),
        (
            9,
            ReadErrorKind::CellCount {
                expected: 5,
                found: 3
            }
        )
    );
    let e = read_radar_csv(&text.replace("700.0,", "inf,"), "r.csv", None).unwrap_err();
    assert_eq!(e.line, 11);
    let e = read_radar_csv(
        &text.replace("1998-01-29T16", "1998-13-29T16"),
        "r.csv",
        None,
    )
    .unwrap_err();
    assert_eq!(e.line, 1);
}

#[test]
fn writer_round_trips() {
    let f = read_radar_csv(&testdata("radar_small.csv"), "a.csv", None).unwrap();
    let text = write_radar_csv(&f.measurements, f.epoch);
    let back = read_radar_csv(&text, "a.csv", None).unwrap();
    assert_eq!(back.epoch, f.epoch);
    for (a, b) in f.measurements.iter().zip(&back.measurements) {
        assert_eq!((a.epoch, &a.station), (b.epoch, &b.station));
        for (x, y) in a.values().iter().zip(b.values()) {
            assert!(x == &y || (x.unwrap().is_nan() && y.unwrap().is_nan()));
        }
    }
}
