//! The ESBC00DNK observation file (first 30 min of 2020-06-25) against the
//! counts its provenance README reports.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::obs::read_obs;
use ascent_gnss::{SatId, System};
use common::*;

#[test]
fn counts_match_the_readme() {
    let obs = read_obs(&data(OBS)).unwrap();
    assert_eq!(obs.epochs.len(), 60);
    let lines = |sys| {
        obs.epochs
            .iter()
            .flat_map(|e| &e.sats)
            .filter(move |s| s.sat.system == sys)
    };
    assert_eq!(lines(System::Gps).count(), 663);
    assert_eq!(lines(System::Glonass).count(), 600);
    let both = |sys| {
        lines(sys)
            .filter(|s| s.c1c_m.is_some() && s.d1c_hz.is_some())
            .count()
    };
    assert_eq!(both(System::Gps), 663);
    assert_eq!(both(System::Glonass), 539);
    assert_eq!(
        ascent_core::time::format_gpst(obs.epochs[59].epoch),
        "2020-06-25T00:29:30 GPST"
    );
}

#[test]
fn header_values() {
    let obs = read_obs(&data(OBS)).unwrap();
    let h = &obs.header;
    assert_eq!(h.marker, "ESBC00DNK");
    assert_eq!(h.interval_s, Some(30.0));
    let p = h.approx_pos_m.unwrap();
    assert_eq!((p.x, p.y, p.z), (3582105.2910, 532589.7313, 5232754.8054));
    assert_eq!(h.glonass_channels.len(), 23);
    assert_eq!(h.glonass_channels.get(&SatId::glonass(2)), Some(&-4));
    assert_eq!(h.glonass_channels.get(&SatId::glonass(24)), Some(&2));
    assert_eq!(h.types[&System::Gps].len(), 18);
    assert_eq!(h.types[&System::Glonass][15], "S1C");
}

#[test]
fn one_line_by_hand() {
    let obs = read_obs(&data(OBS)).unwrap();
    let text = text(OBS);
    // The first GPS line of the first epoch, read by splitting on blanks:
    // C1C is the first number, D1C the 6th type, S1C the 14th.
    let line = text
        .lines()
        .skip_while(|l| !l.starts_with('>'))
        .find(|l| l.starts_with('G'))
        .unwrap();
    let sat = SatId::parse(&line[..3]).unwrap();
    let first: f64 = line[3..]
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    let o = obs.epochs[0].sats.iter().find(|s| s.sat == sat).unwrap();
    assert_eq!(o.c1c_m, Some(first));
    assert!(o.s1c_dbhz.is_some_and(|s| (20.0..60.0).contains(&s)));
}

/// The channels of the OBS header agree with those broadcast in the NAV
/// file for every slot both know, and fill the others.
#[test]
fn glonass_channels_agree_with_the_navigation_file() {
    use ascent_gnss::SatelliteSource;
    let obs = read_obs(&data(OBS)).unwrap();
    let mut b = ascent_gnss::Broadcast::new(&ascent_gnss::nav::read_nav(&data(NAV)).unwrap());
    let mut both = 0;
    for (sat, k) in &obs.header.glonass_channels {
        if let Some(nav_k) = b.glonass_channel(*sat) {
            assert_eq!(nav_k, *k, "{sat}");
            both += 1;
        }
    }
    assert!(both >= 20, "{both}");
    b.add_glonass_channels(&obs.header.glonass_channels);
    assert!(obs
        .header
        .glonass_channels
        .keys()
        .all(|s| b.glonass_channel(*s).is_some()));
}
