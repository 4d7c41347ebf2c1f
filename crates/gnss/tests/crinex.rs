//! Hatanaka decompression against the reference `crx2rnx` (RNXCMP 4.x):
//! its output, or the original RINEX it was made from, byte for byte, on
//! files of three archives (testdata/gnss/README.md).

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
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

/// Every prefix of a Compact RINEX file decompresses or fails at a line;
/// none panics, and a prefix cut between epochs is a prefix of the whole.
#[test]
fn every_cut_is_an_error_at_a_line_or_a_prefix() {
    let crx = raw("york0440.first100.15d");
    let whole = decompress("y", &crx).unwrap();
    let lines: Vec<&str> = crx.lines().collect();
    for cut in (0..lines.len()).step_by(7).chain([1, 2, 3]) {
        let text = lines[..cut].join("\n");
        match decompress("y", &text) {
            Ok(out) => assert!(whole.starts_with(&out), "cut {cut}"),
            Err(e) => assert!(e.line.is_some(), "cut {cut}: {e}"),
        }
    }
}

/// A change to one line of a file.
type Edit = dyn Fn(&str) -> String;

#[test]
fn broken_arcs_are_errors_at_their_line() {
    let crx = raw("hatanaka_sample.crx");
    let lines: Vec<String> = crx.lines().map(str::to_string).collect();
    // The first data line after the header: its arcs start with `n&`.
    let end = lines
        .iter()
        .position(|l| l.contains("END OF HEADER"))
        .unwrap();
    let data = end + 3;
    let edit = |f: &Edit| {
        let mut l = lines.clone();
        l[data] = f(&l[data]);
        l.join("\n")
    };
    let cases: [(&str, &Edit); 4] = [
        ("not initialized", &|l| l.replacen("3&", "", 1)),
        ("arc order", &|l| l.replacen("3&", "7&", 1)),
        ("not a differenced integer", &|l| l.replacen("3&", "3&x", 1)),
        ("too large", &|l| {
            l.replacen("3&130321269801", "3&99999999999999", 1)
        }),
    ];
    for (what, f) in cases {
        let e = decompress("s.crx", &edit(f)).unwrap_err();
        assert_eq!(e.line, Some(data + 1), "{what}: {e}");
        assert!(e.to_string().contains(what), "{what}: {e}");
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(300))]
    /// Arbitrary byte damage: an answer or an error, never a panic.
    #[test]
    fn damaged_files_never_panic(at in 0usize..1346, byte in 0u8..128, len in 1usize..40) {
        let mut bytes = raw("hatanaka_sample.crx").into_bytes();
        for b in bytes.iter_mut().skip(at).take(len) {
            *b = byte;
        }
        let text = String::from_utf8_lossy(&bytes);
        let _ = decompress("d", &text);
        let _ = ascent_gnss::obs::parse_obs("d", &text);
    }
}
