//! RINEX 2.11 observation files of three archives (NOAA CORS, UNAVCO, a
//! Trimble receiver; testdata/gnss/README.md): plain, Hatanaka and `.Z`
//! forms of one file read to the same records, values as written, the
//! two-letter codes mapped to RINEX 3, events read past.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::obs::read_obs;
use ascent_gnss::{SatId, System};
use common::*;

#[test]
fn york_plain_hatanaka_and_z_read_the_same() {
    let plain = read_obs(&data("york0440.first100.15o")).unwrap();
    let crx = read_obs(&data("york0440.first100.15d")).unwrap();
    let z = read_obs(&data("york0440.first100.15o.b10.Z")).unwrap();
    assert_eq!(plain, crx);
    assert_eq!(plain, z);
    assert_eq!(plain.header.version, 2.11);
    assert_eq!(plain.epochs.len(), 100);
    assert_eq!(
        plain.header.rinex2_types,
        ["L1", "L2", "L5", "C1", "P1", "C2", "P2", "C5", "S1", "S2", "S5"]
    );
    let gps = &plain.header.types[&System::Gps];
    assert_eq!(gps[3], "C1C");
    assert_eq!(gps[4], "C1W");
    assert_eq!(gps[8], "S1C");
    // First epoch, first satellite (as written in the file):
    // G07: C1 24482102.132, S1 42.000.
    let first = &plain.epochs[0];
    assert_eq!(first.sats.len(), 10);
    let g07 = first.sats.iter().find(|s| s.sat == SatId::gps(7)).unwrap();
    assert_eq!(g07.c1c_m, Some(24_482_102.132));
    assert_eq!(g07.s1c_dbhz, Some(42.0));
    assert_eq!(g07.d1c_hz, None);
    let t0 = ascent_core::time::parse_epoch("2015-02-13T00:00:00 GPST").unwrap();
    assert_eq!(first.epoch, t0);
    let last = plain.epochs.last().unwrap();
    assert_eq!((last.epoch - t0).to_seconds(), 99.0 * 30.0);
}

#[test]
fn a_mixed_file_with_an_event_and_crlf() {
    let obs = read_obs(&data("14601736.18o")).unwrap();
    // 06:17:30 to 06:18:00 at 15 s; the kinematic-start event (flag 2) is
    // read past with its comment.
    assert_eq!(obs.epochs.len(), 3);
    let first = &obs.epochs[0];
    assert_eq!(first.sats.len(), 12, "5 GPS, 5 GLONASS and 2 Galileo");
    let e07 = first
        .sats
        .iter()
        .find(|s| s.sat == SatId::galileo(7))
        .unwrap();
    assert_eq!(e07.c1c_m, Some(25_808_828.891));
    let g03 = first.sats.iter().find(|s| s.sat == SatId::gps(3)).unwrap();
    assert_eq!(g03.c1c_m, Some(22_719_526.844));
    let r07 = first
        .sats
        .iter()
        .find(|s| s.sat == SatId::glonass(7))
        .unwrap();
    assert!(r07.c1c_m.is_some());
    assert_eq!(obs.header.types[&System::Glonass][1], "C2C");
}

#[test]
fn a_z_compressed_archive_file() {
    // `gzip -dc` of the file: 23 epochs, 435 satellite records, the first
    // epoch 16 satellites over two lines, G30 C1 20655465.500 S1 53.000.
    let obs = read_obs(&data("ac660270.18o.Z")).unwrap();
    assert_eq!(obs.header.marker, "AC66");
    assert_eq!(obs.epochs.len(), 23);
    let sats: usize = obs.epochs.iter().map(|e| e.sats.len()).sum();
    assert_eq!(sats, 435);
    let first = &obs.epochs[0];
    assert_eq!(first.sats.len(), 16);
    assert_eq!(first.sats[15].sat, SatId::gps(20));
    assert_eq!(first.sats[0].c1c_m, Some(20_655_465.5));
    assert_eq!(first.sats[0].s1c_dbhz, Some(53.0));
}
