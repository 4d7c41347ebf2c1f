//! The RINEX 3.05 mixed navigation file of ESBC00DNK, 2020-06-25, against
//! the counts and values its provenance README reports.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::nav::{parse_nav, read_nav};
use ascent_gnss::{Broadcast, SatId, System};
use common::*;

#[test]
fn counts_per_system_match_the_readme() {
    let nav = read_nav(&data(NAV)).unwrap();
    assert_eq!(nav.header.version, 3.05);
    assert_eq!(nav.gps.len(), 257);
    assert_eq!(nav.glonass.len(), 510);
    assert_eq!(nav.galileo.len(), 1602);
    assert_eq!(nav.skipped.get(&System::Galileo), None);
    assert_eq!(nav.skipped.get(&System::Beidou), Some(&357));
    assert_eq!(nav.skipped.get(&System::Qzss), Some(&15));
    assert_eq!(nav.skipped.get(&System::Sbas), Some(&2130));
    assert_eq!(nav.header.leap_seconds, Some(18));
    let k = nav.header.klobuchar.unwrap();
    assert_eq!(k.alpha, [4.6566e-09, 1.4901e-08, -5.9605e-08, -1.1921e-07]);
    assert_eq!(k.beta, [8.1920e+04, 9.8304e+04, -6.5536e+04, -5.2429e+05]);
    let b = Broadcast::new(&nav);
    let gps: Vec<_> = b.sats().filter(|s| s.system == System::Gps).collect();
    let glo: Vec<_> = b.sats().filter(|s| s.system == System::Glonass).collect();
    assert_eq!(gps.len(), 31, "G01–G32 less G23");
    assert!(!gps.contains(&SatId::gps(23)));
    assert_eq!(glo.len(), 23, "R01–R24 less R22");
}

#[test]
fn values_of_one_record_of_each_kind() {
    let nav = read_nav(&data(NAV)).unwrap();
    // G01 2020 06 25 04 00 00, as printed in the file.
    let g = nav
        .gps
        .iter()
        .find(|e| e.sat == SatId::gps(1) && e.orbit.toe_sow_s == 360_000.0)
        .unwrap();
    assert_eq!(g.af0_s, 1.604342833161e-05);
    assert_eq!(g.orbit.sqrt_a_sqrtm, 5.153707128525e+03);
    assert_eq!(g.tgd_s, 5.122274160385e-09);
    assert_eq!(
        ascent_core::time::format_gpst(g.orbit.toe),
        "2020-06-25T04:00:00 GPST"
    );
    // R01 2020 06 24 23 15 00 UTC: x = 1.090894238281e+04 km, tb in UTC.
    let r = &nav.glonass[0];
    assert_eq!(r.sat, SatId::glonass(1));
    assert_eq!(r.pos_m.x, 1.090894238281e+04 * 1000.0);
    assert_eq!(r.channel, 1);
    assert_eq!(
        ascent_core::time::format_gpst(r.tb),
        "2020-06-24T23:15:18 GPST"
    );
}

/// E01 2020 06 24 23 30 00 comes twice, as F/NAV (data sources 258) and
/// as I/NAV (517); each E1 user takes the BGD of its clock's pair.
#[test]
fn galileo_records_keep_their_message_and_group_delay() {
    use ascent_gnss::galileo::GalileoMessage;
    let nav = read_nav(&data(NAV)).unwrap();
    assert_eq!(nav.galileo.len(), 1602);
    let e01: Vec<_> = nav.galileo.iter().take(2).collect();
    assert!(e01.iter().all(|e| e.sat == SatId::galileo(1)));
    let (f, i) = (e01[0], e01[1]);
    assert_eq!(
        (f.message(), i.message()),
        (GalileoMessage::FNav, GalileoMessage::INav)
    );
    assert_eq!(f.af0_s, -8.846927667037e-04);
    assert_eq!(i.af0_s, -8.846933487803e-04);
    assert_eq!(i.orbit.sqrt_a_sqrtm, 5.440602037430e+03);
    assert_eq!((f.data_sources, i.data_sources), (258, 517));
    assert_eq!(f.e1_group_delay_s(), -1.862645149231e-09);
    assert_eq!(i.e1_group_delay_s(), -2.095475792885e-09);
    assert_eq!(i.sisa_m, 3.12);
    assert_eq!(
        ascent_core::time::format_gpst(i.orbit.toe),
        "2020-06-24T23:30:00 GPST"
    );
    assert!(i.is_valid_at(i.orbit.toe) && f.is_valid_at(i.orbit.toe));
}

/// RINEX ≤ 3.04 GLONASS records have 4 lines: drop every 5th line and say 3.04.
#[test]
fn four_line_glonass_records_of_3_04() {
    let text = text(NAV);
    let mut out = String::new();
    let mut in_glo = 0;
    for (i, line) in text.lines().enumerate() {
        if i == 0 {
            out.push_str(&line.replacen("3.05", "3.04", 1));
            out.push('\n');
            continue;
        }
        if line.starts_with('R') {
            in_glo = 1;
        } else if in_glo > 0 && line.starts_with(' ') {
            in_glo += 1;
        } else {
            in_glo = 0;
        }
        if in_glo != 5 {
            out.push_str(line);
            out.push('\n');
        }
    }
    let nav = parse_nav("v304.rnx", &out).unwrap();
    assert_eq!(nav.header.version, 3.04);
    assert_eq!(nav.glonass.len(), 510);
    assert_eq!(nav.gps.len(), 257);
}

#[test]
fn d_exponents_are_read() {
    let text = text(NAV).replace("e+", "D+").replace("e-", "D-");
    let nav = parse_nav("d.rnx", &text).unwrap();
    assert_eq!(nav.gps.len(), 257);
    assert_eq!(nav.gps[0].af0_s, read_nav(&data(NAV)).unwrap().gps[0].af0_s);
}

#[test]
fn a_header_followed_by_blank_lines_is_not_a_navigation_file() {
    // Before: accepted as a NAV file with 0 records (issue #18, case 6).
    let text = ascent_gnss::text::read_path(&data(NAV)).unwrap();
    let end = text.find("END OF HEADER").unwrap();
    let header_end = text[end..].find('\n').unwrap() + end + 1;
    let header_lines = text[..header_end].lines().count();
    let hollow = format!("{}{}", &text[..header_end], "\n".repeat(10_000));
    let err = parse_nav("hollow.rnx", &hollow).unwrap_err();
    assert_eq!(
        err.to_string(),
        format!(
            "hollow.rnx:{}: no navigation records after the header",
            header_lines + 10_000
        )
    );
}
