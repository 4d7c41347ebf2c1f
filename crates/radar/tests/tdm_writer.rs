//! The TDM KVN writer: what it writes reads back to the same message and
//! the same measurements.

#![allow(clippy::unwrap_used)]

use ascent_core::time::parse_epoch;
use ascent_radar::csv::read_radar_csv;
use ascent_radar::tdm::{
    radar_tdm, read_tdm, write_tdm_kvn, TdmFormat, TdmWriteOptions, TimeSystem,
};

fn file(dir: &str, name: &str) -> String {
    let path = format!("{}/../../testdata/{dir}/{name}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

#[test]
fn example6_xml_rewritten_as_kvn_reads_back_the_same() {
    let tdm = read_tdm(&file("ccsds", "TDMExample6.xml"), "x.xml").unwrap();
    let text = write_tdm_kvn(&tdm);
    let back = read_tdm(&text, "back.tdm").unwrap();
    assert_eq!(back.format, TdmFormat::Kvn);
    assert_eq!(back.header, tdm.header);
    assert_eq!(back.segments.len(), 1);
    let (a, b) = (&tdm.segments[0], &back.segments[0]);
    assert_eq!(a.metadata, b.metadata);
    assert_eq!(a.data.len(), b.data.len());
    for (x, y) in a.data.iter().zip(&b.data) {
        assert_eq!(
            (&x.keyword, x.epoch, x.value),
            (&y.keyword, y.epoch, y.value)
        );
    }
    // And the KVN original gives the same measurements as the rewrite.
    let kvn = read_tdm(&file("ccsds", "TDMExample6.txt"), "k.txt").unwrap();
    let (m1, m2) = (kvn.radar_measurements("k"), back.radar_measurements("k"));
    for (x, y) in m1.measurements.iter().zip(&m2.measurements) {
        assert_eq!((x.epoch, x.values()), (y.epoch, y.values()));
    }
}

#[test]
fn radar_measurements_round_trip_through_a_written_tdm() {
    let csv = read_radar_csv(&file("radar", "radar_small.csv"), "r.csv", None).unwrap();
    for ts in [TimeSystem::Utc, TimeSystem::Gps, TimeSystem::Tai] {
        let options = TdmWriteOptions {
            originator: "ASCENT".into(),
            vehicle: "SOYUZ-TEST".into(),
            time_system: ts,
            creation_date: parse_epoch("2024-03-20T12:00:00 UTC").unwrap(),
        };
        let text = write_tdm_kvn(&radar_tdm(&csv.measurements, &options));
        let tdm = read_tdm(&text, "w.tdm").unwrap();
        assert_eq!(tdm.segments.len(), 5, "one segment per station");
        assert_eq!(tdm.segments[0].metadata.time_system, ts);
        let back = tdm.radar_measurements("w.tdm");
        assert!(back.skipped.is_empty(), "{:?}", back.skipped);
        // Segments group by station; compare each station's measurements in order.
        for station in [
            "Tyuratam",
            "Dzhusaly",
            "Karaganda",
            "Kolpashevo",
            "Baikonur-2",
        ] {
            let a: Vec<_> = csv
                .measurements
                .iter()
                .filter(|m| m.station == station)
                .collect();
            let b: Vec<_> = back
                .measurements
                .iter()
                .filter(|m| m.station == station)
                .collect();
            assert_eq!(a.len(), b.len(), "{station}");
            for (x, y) in a.iter().zip(&b) {
                assert_eq!(x.epoch, y.epoch);
                for (k, (p, q)) in x.values().iter().zip(y.values()).enumerate() {
                    match (p, q) {
                        (None, None) => {}
                        (Some(p), Some(q)) if p.is_nan() => assert!(q.is_nan()),
                        (Some(p), Some(q)) => {
                            let tol = if k == 0 { 1e-9 } else { 1e-15 };
                            assert!(
                                (p - q).abs() <= tol * p.abs().max(1.0),
                                "{station} {k}: {p} {q}"
                            );
                        }
                        _ => panic!("{station} component {k}: {p:?} vs {q:?}"),
                    }
                }
            }
        }
    }
}

#[test]
fn a_range_rate_goes_through_a_written_tdm_as_instantaneous_doppler() {
    use ascent_radar::measurement::{Origin, RadarMeasurement};
    let t0 = parse_epoch("2024-03-20T12:00:00 UTC").unwrap();
    let origin = Origin {
        source_name: "m".into(),
        line: 1,
    };
    let m = RadarMeasurement::new(t0, "Tyuratam", origin)
        .with_range_m(412_345.5)
        .with_range_rate_mps(-2_345.678);
    let options = TdmWriteOptions {
        originator: "ASCENT".into(),
        vehicle: "SOYUZ-TEST".into(),
        time_system: TimeSystem::Utc,
        creation_date: t0,
    };
    let text = write_tdm_kvn(&radar_tdm(std::slice::from_ref(&m), &options));
    assert!(text.contains("DOPPLER_INSTANTANEOUS = "), "{text}");
    let back = read_tdm(&text, "w.tdm")
        .unwrap()
        .radar_measurements("w.tdm");
    assert!(back.skipped.is_empty(), "{:?}", back.skipped);
    let rr = back.measurements[0].range_rate_mps.unwrap();
    assert!((rr - (-2_345.678)).abs() < 1e-9, "{rr}");
}
