//! Hatanaka decompression against the reference `crx2rnx` (RNXCMP 4.x):
//! its output, or the original RINEX it was made from, byte for byte, on
//! files of three archives (testdata/gnss/README.md).

#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;
use ascent_gnss::crinex::{decompress, is_compact};
use common::*;
use sha2::{Digest, Sha256};

fn raw(name: &str) -> String {
    String::from_utf8(std::fs::read(data(name)).unwrap()).unwrap()
}

/// Line-by-line equality, with the first difference shown.
fn assert_same_lines(got: &str, want: &str) {
    for (k, (g, w)) in got.lines().zip(want.lines()).enumerate() {
        assert_eq!(g, w.trim_end_matches('\r'), "line {} differs", k + 1);
    }
    assert_eq!(got.lines().count(), want.lines().count());
}

#[test]
fn crinex_3_gives_the_original_rinex_3() {
    let crx = raw("hatanaka_sample.crx");
    assert!(is_compact(&crx));
    let got = decompress("sample.crx", &crx).unwrap();
    assert_eq!(got, raw("hatanaka_sample.rnx"));
}

#[test]
fn crinex_1_gives_the_original_rinex_2() {
    let got = decompress("york.15d", &raw("york0440.first100.15d")).unwrap();
    let want = raw("york0440.first100.15o").replace("\r\n", "\n");
    assert_same_lines(&got, &want);
    assert_eq!(got, want);
}

#[test]
fn a_whole_crinex_3_file_equals_crx2rnx_output() {
    let got = decompress("P433.crx", &raw("P43300USA_R_20190012056_17M_15S_MO.crx")).unwrap();
    assert_eq!(got.len(), 356_313);
    assert_eq!(got.lines().filter(|l| l.starts_with('>')).count(), 70);
    let digest = Sha256::digest(got.as_bytes());
    let hex: String = digest.iter().map(|b| format!("{b:02x}")).collect();
    assert_eq!(
        hex,
        "afda388a27c838dabcf0b949d6980c912bd017a9ded5e2b51aa55728d32a821b"
    );
}
