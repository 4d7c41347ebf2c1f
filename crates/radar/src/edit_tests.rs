use super::*;
use crate::measurement::Origin;
use crate::station::Measures;
use ascent_core::time::parse_epoch;

fn t(s: f64) -> Epoch {
    parse_epoch("2024-03-20T12:00:00 UTC").unwrap() + Duration::from_seconds(s)
}

fn m(
    t_s: f64,
    station: &str,
    r: Option<f64>,
    az: Option<f64>,
    el: Option<f64>,
) -> RadarMeasurement {
    let origin = Origin {
        source_name: "test".into(),
        line: 0,
    };
    let mut m = RadarMeasurement::new(t(t_s), station, origin);
    m.range_m = r;
    m.az_rad = az;
    m.el_rad = el;
    m
}

fn doppler(t_s: f64, station: &str, rr_mps: f64) -> RadarMeasurement {
    RadarMeasurement {
        range_rate_mps: Some(rr_mps),
        ..m(t_s, station, None, None, None)
    }
}

#[test]
fn every_reason_by_hand() {
    let mut a = Station::new("A", 45.0, 63.0, 0.0);
    a.max_range_m = Some(2.0e6);
    a.min_el_deg = 2.0;
    let mut b = Station::new("B", 50.0, 70.0, 0.0);
    b.measures = Measures::parse("range").unwrap();
    let mut d = Station::new("D", 48.0, 66.0, 0.0);
    d.measures = Measures::parse("range+doppler").unwrap();
    let window = FlightWindow {
        start: t(0.0),
        end: t(600.0),
    };
    let good = (Some(5.0e5), Some(1.0), Some(0.3));
    let cases: Vec<(RadarMeasurement, Option<&str>)> = vec![
        (m(10.0, "A", good.0, good.1, good.2), None),
        (m(10.0, "A", good.0, good.1, good.2), Some("duplicate_time")),
        (
            m(9.0, "A", good.0, good.1, good.2),
            Some("time_not_increasing"),
        ),
        (m(11.0, "A", Some(-1.0), None, None), Some("negative_range")),
        (
            m(12.0, "A", Some(2.5e6), None, None),
            Some("range_beyond_max"),
        ),
        (
            m(13.0, "A", None, Some(TAU), None),
            Some("azimuth_out_of_range"),
        ),
        (
            m(14.0, "A", None, Some(-0.1), None),
            Some("azimuth_out_of_range"),
        ),
        (
            m(15.0, "A", None, None, Some(-0.1)),
            Some("elevation_out_of_range"),
        ),
        (
            m(16.0, "A", None, None, Some(1.6)),
            Some("elevation_out_of_range"),
        ),
        (
            m(17.0, "A", None, None, Some(0.01)),
            Some("below_elevation_mask"),
        ),
        (m(18.0, "A", Some(f64::NAN), None, None), Some("not_finite")),
        (
            m(19.0, "A", None, Some(f64::INFINITY), None),
            Some("not_finite"),
        ),
        (m(20.0, "A", None, None, None), Some("no_value")),
        (m(-1.0, "A", good.0, None, None), Some("outside_window")),
        (m(600.5, "A", good.0, None, None), Some("outside_window")),
        (m(21.0, "C", good.0, None, None), Some("unknown_station")),
        (m(21.0, "B", None, good.1, good.2), Some("no_value")),
        (m(22.0, "B", good.0, good.1, good.2), None),
        (m(21.5, "A", None, None, Some(FRAC_PI_2)), None),
        (
            m(600.0, "A", Some(0.0), Some(0.0), Some(-0.0)),
            Some("below_elevation_mask"),
        ),
        (doppler(30.0, "D", -7500.0), None),
        (
            doppler(31.0, "D", 12_500.0),
            Some("range_rate_out_of_range"),
        ),
        (doppler(32.0, "D", f64::NAN), Some("not_finite")),
        (doppler(33.0, "A", 100.0), Some("no_value")),
    ];
    let input: Vec<_> = cases.iter().map(|c| c.0.clone()).collect();
    let out = edit_stage1(&input, &[a, b, d], &window);
    assert_eq!(out.len(), input.len(), "one disposition per measurement");
    for (i, (d, (_, want))) in out.iter().zip(&cases).enumerate() {
        let got = match d {
            Disposition::Accepted { .. } => None,
            Disposition::Rejected { reason, .. } => Some(reason.code()),
        };
        assert_eq!(got, *want, "case {i}: {d:?}");
    }
    // Station B measures range only: the angles are present but unused.
    assert_eq!(out[17], Disposition::Accepted { unused: 0b110 });
}

#[test]
fn codes_are_unique_snake_case() {
    let codes: std::collections::HashSet<_> = RejectReason::ALL.iter().map(|r| r.code()).collect();
    assert_eq!(codes.len(), RejectReason::ALL.len());
    for c in codes {
        assert!(
            c.chars().all(|ch| ch.is_ascii_lowercase() || ch == '_'),
            "{c}"
        );
    }
    assert_eq!(
        RejectReason::NegativeRange.to_string(),
        "negative_range: negative range"
    );
    assert!((normalize_azimuth(-10f64.to_radians()) - 350f64.to_radians()).abs() < 1e-12);
}
