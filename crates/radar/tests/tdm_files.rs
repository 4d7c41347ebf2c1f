//! CCSDS TDM reading on the Orekit/CCSDS examples in testdata/ccsds, and on
//! small messages written here for what the examples do not show.

#![allow(clippy::unwrap_used)]

use ascent_core::earth::SPEED_OF_LIGHT_MPS;
use ascent_core::time::parse_epoch;
use ascent_radar::measurement::ReadErrorKind;
use ascent_radar::tdm::{read_tdm, SkipReason, TdmFormat, TimeSystem};
use hifitime::Duration;

fn ccsds(name: &str) -> String {
    let path = format!("{}/../../testdata/ccsds/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

fn count(skipped: &[ascent_radar::tdm::Skipped], reason: SkipReason) -> usize {
    skipped.iter().filter(|s| s.reason == reason).count()
}

#[test]
fn example6_kvn_and_xml_azel_range() {
    for (name, format) in [
        ("TDMExample6.txt", TdmFormat::Kvn),
        ("TDMExample6.xml", TdmFormat::Xml),
    ] {
        let tdm = read_tdm(&ccsds(name), name).unwrap();
        assert_eq!(tdm.format, format);
        assert_eq!(tdm.version, "1.0");
        assert_eq!(tdm.header.originator, "JAXA");
        assert_eq!(tdm.segments.len(), 1);
        assert_eq!(tdm.data_count(), 20, "{name}");
        let m = &tdm.segments[0].metadata;
        assert_eq!(m.time_system, TimeSystem::Utc);
        assert_eq!(
            m.participants,
            [(1, "NORTH".into()), (2, "F07R07".into()), (3, "E7".into())]
        );
        assert_eq!(m.path.as_deref(), Some(&[1u8, 2, 3, 2, 1][..]));
        assert_eq!(m.get("ANGLE_TYPE"), Some("AZEL"));
        let r = tdm.radar_measurements(name);
        assert_eq!(r.measurements.len(), 4, "{name}");
        assert_eq!(r.skipped.len(), 8);
        assert_eq!(count(&r.skipped, SkipReason::UnsupportedDataType), 8);
        let t0 = parse_epoch("1998-06-10T00:57:37 UTC").unwrap();
        let expect = [
            (0.0, 80452.7542),
            (1.0, 80452.7368),
            (2.0, 80452.7197),
            (7.0, 80452.6331),
        ];
        for (m, (dt, range_km)) in r.measurements.iter().zip(expect) {
            assert_eq!(m.station, "NORTH");
            assert_eq!(m.epoch, t0 + Duration::from_seconds(dt));
            // CORRECTIONS_APPLIED = YES: CORRECTION_RANGE is already in.
            assert!((m.range_m.unwrap() - range_km * 1000.0).abs() < 1e-6);
            assert!((m.az_rad.unwrap() - 256.64002393f64.to_radians()).abs() < 1e-15);
            assert!((m.el_rad.unwrap() - 13.38100016f64.to_radians()).abs() < 1e-15);
        }
        let first_line = if format == TdmFormat::Kvn { 26 } else { 35 };
        assert_eq!(r.measurements[0].origin.line, first_line);
        assert_eq!(tdm.span(), Some((t0, t0 + Duration::from_seconds(7.0))));
    }
}

#[test]
fn example2_doppler_and_example4_range_units_are_skipped_with_reasons() {
    let tdm = read_tdm(&ccsds("TDMExample2.txt"), "TDMExample2.txt").unwrap();
    assert_eq!(tdm.data_count(), 7);
    let first = parse_epoch("2005-06-08T17:41:00 UTC").unwrap();
    assert_eq!(
        tdm.span(),
        Some((first, first + Duration::from_seconds(5.0)))
    );
    assert_eq!(tdm.segments[0].data[1].value, -409.2735);
    assert_eq!(tdm.segments[0].data[0].keyword, "TRANSMIT_FREQ_2");
    let r = tdm.radar_measurements("TDMExample2.txt");
    assert!(r.measurements.is_empty());
    assert_eq!(count(&r.skipped, SkipReason::UnsupportedDataType), 7);

    let tdm = read_tdm(&ccsds("TDMExample4.txt"), "TDMExample4.txt").unwrap();
    assert_eq!(tdm.data_count(), 20);
    // Day 191 of 2005 is 10 July (181 days in January–June).
    let first = parse_epoch("2005-07-10T00:31:51 UTC").unwrap();
    assert_eq!(tdm.span().unwrap().0, first);
    let r = tdm.radar_measurements("TDMExample4.txt");
    assert!(r.measurements.is_empty());
    assert_eq!(count(&r.skipped, SkipReason::UnsupportedRangeUnits), 5);
    assert_eq!(count(&r.skipped, SkipReason::UnsupportedDataType), 15);
    assert_eq!(r.skipped[2].line, 30);
}

#[test]
fn malformed_examples_give_file_and_line() {
    let e = read_tdm(&ccsds("TDM-data-number-format-error.txt"), "a.txt").unwrap_err();
    assert_eq!(e.line, 26);
    assert!(matches!(&e.kind, ReadErrorKind::BadNumber { field, .. } if field == "RECEIVE_FREQ_1"));
    assert!(
        e.to_string()
            .starts_with("a.txt:26: RECEIVE_FREQ_1: \"this-is-not-a-number\""),
        "{e}"
    );
    let e = read_tdm(&ccsds("TDM-data-wrong-keyword.txt"), "b.txt").unwrap_err();
    assert_eq!(
        (e.line, e.kind),
        (26, ReadErrorKind::UnknownKeyword("WRONG_KEYWORD".into()))
    );
    let e = read_tdm(&ccsds("TDM-data-number-format-error.xml"), "c.xml").unwrap_err();
    assert_eq!(e.line, 47);
    assert!(matches!(e.kind, ReadErrorKind::BadNumber { .. }), "{e}");
}

const TWO_SEGMENTS: &str = "CCSDS_TDM_VERS = 2.0
CREATION_DATE = 2024-080T12:00:00
ORIGINATOR = ASCENT-TEST
META_START
TIME_SYSTEM = GPS
PARTICIPANT_1 = Tyuratam
PARTICIPANT_2 = VEHICLE
PATH = 1,2,1
RANGE_UNITS = s
ANGLE_TYPE = AZEL
CORRECTION_RANGE = 1.0e-6
CORRECTION_ANGLE_2 = 0.01
CORRECTIONS_APPLIED = NO
META_STOP
DATA_START
RANGE = 2024-03-20T12:00:00 0.002
ANGLE_2 = 2024-03-20T12:00:00 10.0
ANGLE_1 = 2024-03-20T12:00:01.5 359.5
DATA_STOP
META_START
TIME_SYSTEM = TAI
PARTICIPANT_1 = VEHICLE
PARTICIPANT_2 = Dzhusaly
PATH = 1,2
TIMETAG_REF = TRANSMIT
RANGE_UNITS = km
ANGLE_TYPE = AZEL
META_STOP
DATA_START
ANGLE_1 = 2024-080T12:00:37 90.0
RANGE = 2024-080T12:00:37 1500.0
DATA_STOP
META_START
TIME_SYSTEM = UTC
PARTICIPANT_1 = Karaganda
PARTICIPANT_2 = VEHICLE
PATH = 1,2,1
TIMETAG_REF = TRANSMIT
ANGLE_TYPE = RADEC
META_STOP
DATA_START
RANGE = 2024-080T12:00:00 300.0
ANGLE_1 = 2024-080T12:00:00 15.0
ANGLE_2 = 2024-080T12:00:03 20.0
DATA_STOP
";

#[test]
fn metadata_overrides_units_time_systems_paths_and_tags() {
    let tdm = read_tdm(TWO_SEGMENTS, "two.tdm").unwrap();
    assert_eq!(tdm.segments.len(), 3);
    let r = tdm.radar_measurements("two.tdm");
    let c = SPEED_OF_LIGHT_MPS;
    let noon_utc = parse_epoch("2024-03-20T12:00:00 UTC").unwrap();
    // Segment 1, GPS time (12:00:00 GPST = 11:59:42 UTC in 2024): the
    // round-trip light time in s, corrections added (CORRECTIONS_APPLIED = NO).
    let m = &r.measurements[0];
    assert_eq!(m.epoch, noon_utc - Duration::from_seconds(18.0));
    assert!((m.range_m.unwrap() - c * (0.002 + 1e-6) / 2.0).abs() < 1e-6);
    assert!((m.el_rad.unwrap() - 10.01f64.to_radians()).abs() < 1e-15);
    assert_eq!(m.az_rad, None);
    assert!((r.measurements[1].az_rad.unwrap() - 359.5f64.to_radians()).abs() < 1e-15);
    // Segment 2, TAI (= UTC + 37 s), one-way path 1 → 2: the angles at the
    // receiver Dzhusaly are used, the one-way range is not; TIMETAG_REF =
    // TRANSMIT with no two-way range to move the tag: skipped too.
    assert_eq!(r.measurements.len(), 3);
    assert_eq!(count(&r.skipped, SkipReason::NotTwoWayRange), 1);
    assert_eq!(count(&r.skipped, SkipReason::TransmitTagWithoutRange), 1);
    // Segment 3: RADEC angles skipped; the transmit-tagged range moves to
    // reception by 2 · range / c.
    let m = &r.measurements[2];
    assert_eq!(m.station, "Karaganda");
    assert_eq!(m.range_m, Some(300e3));
    let dt = (m.epoch - noon_utc).to_seconds();
    assert!((dt - 2.0 * 300e3 / c).abs() < 1e-9, "{dt}");
    assert_eq!(count(&r.skipped, SkipReason::UnsupportedAngleType), 2);
    // Nothing lost: every data line is in a measurement or skipped.
    let used: u32 = r
        .measurements
        .iter()
        .map(|m| m.present_mask().count_ones())
        .sum();
    assert_eq!(used as usize + r.skipped.len(), tdm.data_count());
}

#[test]
fn instantaneous_doppler_is_the_range_rate_on_a_two_way_path() {
    // DOPPLER_INSTANTANEOUS in km/s, its correction added; on a one-way
    // path it is skipped as a one-way range is.
    let text = "CCSDS_TDM_VERS = 2.0
CREATION_DATE = 2024-080T12:00:00
ORIGINATOR = ASCENT-TEST
META_START
TIME_SYSTEM = UTC
PARTICIPANT_1 = Tyuratam
PARTICIPANT_2 = VEHICLE
PATH = 1,2,1
CORRECTION_DOPPLER = 0.0005
CORRECTIONS_APPLIED = NO
META_STOP
DATA_START
RANGE = 2024-03-20T12:00:00 300.0
DOPPLER_INSTANTANEOUS = 2024-03-20T12:00:00 -2.5
DOPPLER_INSTANTANEOUS = 2024-03-20T12:00:01 -2.4
DATA_STOP
META_START
TIME_SYSTEM = UTC
PARTICIPANT_1 = VEHICLE
PARTICIPANT_2 = Dzhusaly
PATH = 1,2
META_STOP
DATA_START
DOPPLER_INSTANTANEOUS = 2024-03-20T12:00:00 1.0
DATA_STOP
";
    let r = read_tdm(text, "d.tdm").unwrap().radar_measurements("d.tdm");
    assert_eq!(r.measurements.len(), 2);
    let (m0, m1) = (&r.measurements[0], &r.measurements[1]);
    assert_eq!(m0.range_m, Some(300e3));
    assert!((m0.range_rate_mps.unwrap() - (-2499.5)).abs() < 1e-9);
    assert!((m1.range_rate_mps.unwrap() - (-2399.5)).abs() < 1e-9);
    assert_eq!(m1.range_m, None);
    assert_eq!(r.skipped.len(), 1);
    assert_eq!(count(&r.skipped, SkipReason::NotTwoWayRange), 1);
}

#[test]
fn kvn_comment_forms() {
    let text = TWO_SEGMENTS
        .replacen(
            "CCSDS_TDM_VERS = 2.0\n",
            "CCSDS_TDM_VERS = 2.0\nCOMMENT\nCOMMENT  two  spaces\nCOMMENT\ttab\n",
            1,
        )
        .replacen("DATA_START\n", "DATA_START\nCOMMENT data é\n", 1);
    let tdm = read_tdm(&text, "c.tdm").unwrap();
    assert_eq!(tdm.header.comments, ["", "two  spaces", "tab"]);
    assert_eq!(tdm.segments[0].data_comments, ["data é"]);
    // Only `COMMENT` as a whole word starts a comment.
    let text = TWO_SEGMENTS.replacen("ORIGINATOR", "COMMENTARY = x\nORIGINATOR", 1);
    let e = read_tdm(&text, "c.tdm").unwrap_err();
    assert_eq!(e.line, 3, "{e}");
}

#[test]
fn structural_errors_have_lines() {
    let cases: [(&str, &str, usize); 9] = [
        ("TIME_SYSTEM = GPS\n", "TIME_SYSTEM = TDB\n", 5),
        ("TIME_SYSTEM = GPS\n", "", 13),
        ("PATH = 1,2,1\n", "PATH = 1,3,1\n", 8),
        ("PATH = 1,2,1\n", "PATH = one\n", 8),
        ("ORIGINATOR = ASCENT-TEST\n", "", 3),
        (
            "CORRECTION_RANGE = 1.0e-6\n",
            "CORRECTION_RANGE = tiny\n",
            11,
        ),
        (
            "ANGLE_2 = 2024-03-20T12:00:00 10.0\n",
            "ANGLE_2 = 2024-03-20T25:00:00 10.0\n",
            17,
        ),
        (
            "ANGLE_2 = 2024-03-20T12:00:00 10.0\n",
            "ANGLE_2 = 2024-03-20T12:00:00\n",
            17,
        ),
        ("RANGE_UNITS = s\n", "RANGE_UNIT = s\n", 9),
    ];
    for (from, to, line) in cases {
        let text = TWO_SEGMENTS.replacen(from, to, 1);
        let e = read_tdm(&text, "t.tdm").unwrap_err();
        assert_eq!(e.line, line, "{to:?}: {e}");
    }
    let e = read_tdm(
        TWO_SEGMENTS.trim_end().trim_end_matches("DATA_STOP"),
        "t.tdm",
    )
    .unwrap_err();
    assert!(e.to_string().contains("no DATA_STOP"), "{e}");
    assert!(read_tdm("", "t.tdm").is_err());
    let e = read_tdm("<tdm><header><ORIGINATOR>x</ORIGINATOR>", "t.xml").unwrap_err();
    assert!(matches!(e.kind, ReadErrorKind::Xml(_)));
}

/// A version whose keywords this reader does not know, and single
/// differences, are refused at their line (both had been read as if
/// version 1 and two-way ranges).
#[test]
fn unknown_versions_and_single_differences_are_refused_at_their_line() {
    let text = ccsds("TDMExample2.txt");
    let newer = text.replacen("CCSDS_TDM_VERS = 1.0", "CCSDS_TDM_VERS = 9.9", 1);
    let e = read_tdm(&newer, "t.tdm").unwrap_err();
    assert!(
        e.line == 1 && e.to_string().contains("CCSDS_TDM_VERS"),
        "{e}"
    );
    let diff = text.replacen("MODE = SEQUENTIAL", "MODE = SINGLE_DIFF", 1);
    assert_ne!(diff, text);
    let e = read_tdm(&diff, "t.tdm").unwrap_err();
    let line = text
        .lines()
        .position(|l| l.contains("MODE = SEQUENTIAL"))
        .unwrap()
        + 1;
    assert!(
        e.line == line && e.to_string().contains("SINGLE_DIFF"),
        "{e}"
    );
}
