//! The `ephemeris` CSV against the precise orbit, and `inspect` on the
//! shared files against their README.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_core::time::parse_epoch;
use ascent_gnss::nav::read_nav;
use ascent_gnss::sp3::read_sp3;
use ascent_gnss::tools::{
    inspect_path, parse_sat_list, write_ephemeris_csv, EphemerisRequest, FileSummary,
};
use ascent_gnss::{Broadcast, SatId};
use common::*;

fn csv(req: &EphemerisRequest) -> String {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let mut out = Vec::new();
    write_ephemeris_csv(&b, req, &mut out).unwrap();
    String::from_utf8(out).unwrap()
}

#[test]
fn ephemeris_rows_agree_with_the_precise_orbit() {
    let req = EphemerisRequest {
        from: parse_epoch("2020-06-25T06:00:00 GPST").unwrap(),
        to: parse_epoch("2020-06-25T06:30:00 GPST").unwrap(),
        step_s: 900.0,
        sats: None,
    };
    let text = csv(&req);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("sat,epoch,x_m,y_m,z_m,clock_s"));
    let sp3 = read_sp3(&data(SP3)).unwrap();
    let mut rows = 0;
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 6);
        assert_ne!(f[0], "G23", "G23 has no ephemeris and must be left out");
        let sat = SatId::parse(f[0]).unwrap();
        let t = parse_epoch(f[1]).unwrap();
        assert!(f[1].ends_with(" GPST"));
        let i = sp3.epochs.iter().position(|e| e.epoch == t).unwrap();
        // R06, R10 and G04 are not in the SP3 file.
        let Some(p) = sp3.position(i, sat) else {
            continue;
        };
        let xyz: Vec<f64> = f[2..5].iter().map(|v| v.parse().unwrap()).collect();
        let err = ((xyz[0] - p.pos_m.x).powi(2)
            + (xyz[1] - p.pos_m.y).powi(2)
            + (xyz[2] - p.pos_m.z).powi(2))
        .sqrt();
        assert!(err < 10.0, "{line}: {err} m");
        rows += 1;
    }
    assert!(rows >= 60, "{rows}");
    assert!(text.contains("G05,2020-06-25T06:00:00 GPST,"));
    assert!(text.lines().any(|l| l.starts_with('R')));
    // A list limits the rows; G23 (not in the file) gives none.
    let only = EphemerisRequest {
        sats: Some(parse_sat_list("G05, G23").unwrap()),
        ..req
    };
    let text = csv(&only);
    assert!(text.lines().count() >= 2);
    assert!(text.lines().skip(1).all(|l| l.starts_with("G05,")));
}

#[test]
fn bad_requests_are_errors() {
    let b = Broadcast::new(&read_nav(&data(NAV)).unwrap());
    let t = parse_epoch("2020-06-25T06:00:00 GPST").unwrap();
    let mut sink = Vec::new();
    for step in [0.0, -1.0, f64::NAN] {
        let req = EphemerisRequest {
            from: t,
            to: t,
            step_s: step,
            sats: None,
        };
        assert!(write_ephemeris_csv(&b, &req, &mut sink).is_err());
    }
    let req = EphemerisRequest {
        from: t,
        to: t - hifitime::Duration::from_seconds(1.0),
        step_s: 1.0,
        sats: None,
    };
    assert!(write_ephemeris_csv(&b, &req, &mut sink).is_err());
    assert!(parse_sat_list("G05,X99").is_err());
    assert!(parse_sat_list("C05").is_err());
    assert_eq!(
        parse_sat_list("E05").unwrap(),
        [ascent_gnss::SatId::galileo(5)]
    );
    // Outside the file: a header and no rows.
    let far = parse_epoch("2021-01-01T00:00:00 GPST").unwrap();
    let req = EphemerisRequest {
        from: far,
        to: far,
        step_s: 1.0,
        sats: None,
    };
    assert_eq!(write_ephemeris_csv(&b, &req, &mut Vec::new()), Ok(0));
}

#[test]
fn inspect_recognises_the_shared_files() {
    let nav = inspect_path(&data(NAV)).unwrap();
    let s = nav.to_string();
    assert!(
        matches!(
            nav,
            FileSummary::Nav {
                gps: (257, 31),
                glonass: (510, 23),
                galileo: (1602, 24),
                ..
            }
        ),
        "{s}"
    );
    assert!(!s.contains("E 1602") && s.contains("S 2130"), "{s}");
    let obs = inspect_path(&data(OBS)).unwrap();
    assert!(
        matches!(
            obs,
            FileSummary::Obs {
                c1c: (663, _),
                d1c: (663, 539),
                galileo: (g, d),
                glonass_channels: 23,
                ..
            } if g > 300 && d == g
        ),
        "{obs}"
    );
    assert!(obs.to_string().contains("ESBC00DNK"));
    let sp3 = inspect_path(&data(SP3)).unwrap();
    let s = sp3.to_string();
    assert!(
        s.contains("SP3-c") && s.contains("96 epochs") && s.contains("G 30") && s.contains("R 21"),
        "{s}"
    );
}

#[test]
fn inspect_refuses_other_files_with_a_line() {
    let e = inspect_path(&data("dk_bernese54.CRD")).unwrap_err();
    assert_eq!(e.line, Some(1));
    assert!(
        e.to_string()
            .contains("dk_bernese54.CRD:1: not a RINEX 2/3 NAV/OBS, Compact RINEX or SP3-c/d file"),
        "{e}"
    );
    let e = inspect_path(&data("no-such-file.rnx")).unwrap_err();
    assert!(
        e.to_string().contains("no-such-file.rnx: cannot read"),
        "{e}"
    );
}
