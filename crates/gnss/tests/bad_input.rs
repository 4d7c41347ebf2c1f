//! Broken copies of the shared files: truncated at many offsets, with
//! characters flipped, with wrong types and garbage. Every reader must
//! return an error naming file:line (or a valid result), never panic; and
//! whatever it accepts must be usable without panicking.

#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;
use ascent_gnss::error::ErrorKind;
use ascent_gnss::nav::parse_nav;
use ascent_gnss::obs::parse_obs;
use ascent_gnss::sp3::parse_sp3;
use ascent_gnss::text::decode_bytes;
use ascent_gnss::tools::inspect_text;
use ascent_gnss::{Broadcast, SatelliteSource};
use ascent_io::text::TextError;
use common::*;
use proptest::prelude::*;
use std::sync::OnceLock;

/// The header and the first `records` whole records starting at each of
/// the given leading letters (or at epoch lines `>`): real content, small
/// enough to mutate many times.
fn sample(name: &str, starts: &[char], records: usize) -> String {
    let t = text(name);
    let lines: Vec<&str> = t.lines().collect();
    let end_header = lines
        .iter()
        .position(|l| l.contains("END OF HEADER"))
        .unwrap();
    let mut out: Vec<&str> = lines[..=end_header].to_vec();
    for &c in starts {
        let first = end_header
            + 1
            + lines[end_header + 1..]
                .iter()
                .position(|l| l.starts_with(c))
                .unwrap();
        let mut n = 0;
        for l in &lines[first..] {
            if l.starts_with(c) {
                n += 1;
                if n > records {
                    break;
                }
            } else if c != '>' && !l.starts_with(' ') {
                break; // the next system's records
            }
            out.push(l);
        }
    }
    out.iter().map(|l| format!("{l}\n")).collect()
}

fn samples() -> &'static [(String, String); 3] {
    static S: OnceLock<[(String, String); 3]> = OnceLock::new();
    S.get_or_init(|| {
        let sp3: String = {
            // Keep the header and two epochs, then EOF (count fixed to 2).
            let t = text(SP3);
            let mut out = String::new();
            let mut epochs = 0;
            for l in t.lines() {
                if l.starts_with('*') {
                    epochs += 1;
                }
                if epochs > 2 {
                    break;
                }
                out.push_str(l);
                out.push('\n');
            }
            out.push_str("EOF\n");
            out.replacen("     96 TRACK", "      2 TRACK", 1)
        };
        [
            (NAV.to_string(), sample(NAV, &['C', 'G', 'R', 'E'], 12)),
            (OBS.to_string(), sample(OBS, &['>'], 3)),
            (SP3.to_string(), sp3),
        ]
    })
}

fn real_broadcast() -> &'static Broadcast {
    static B: OnceLock<Broadcast> = OnceLock::new();
    B.get_or_init(|| Broadcast::new(&ascent_gnss::nav::read_nav(&data(NAV)).unwrap()))
}

/// Parses with the reader the file name implies, then uses what it got.
fn exercise(name: &str, text: &str) -> Result<(), ascent_gnss::GnssError> {
    if name == NAV {
        let nav = parse_nav(name, text)?;
        let b = Broadcast::new(&nav);
        let t = ascent_core::time::parse_epoch("2020-06-25T00:00:00 GPST").unwrap();
        let rx = ascent_gnss::model::Receiver {
            pos_m: nalgebra::Vector3::new(3582105.0, 532590.0, 5232755.0),
            ..Default::default()
        };
        let corr = ascent_gnss::model::Corrections {
            klobuchar: b.klobuchar(),
            troposphere: true,
        };
        for sat in b.sats().collect::<Vec<_>>() {
            let _ = b.sat_state(sat, t);
            let _ = ascent_gnss::model::predict(&b, sat, t, &rx, &corr);
        }
    } else if name == OBS {
        let obs = parse_obs(name, text)?;
        for ep in &obs.epochs {
            let _ = ascent_gnss::spp::solve_position(
                real_broadcast(),
                ep,
                &Default::default(),
                nalgebra::Vector3::zeros(),
            );
        }
    } else {
        parse_sp3(name, text)?;
    }
    inspect_text(name, text).map(|s| {
        let _ = s.to_string();
    })
}

fn assert_located(name: &str, e: &ascent_gnss::GnssError) {
    let s = e.to_string();
    assert!(s.starts_with(&format!("{name}:")), "{s}");
    if !matches!(e.kind, ErrorKind::Truncated(_) | ErrorKind::Input(_)) {
        assert!(e.line.is_some(), "{s}");
    }
}

#[test]
fn the_samples_themselves_are_valid() {
    for (name, text) in samples() {
        exercise(name, text).unwrap();
    }
}

#[test]
fn truncation_at_many_offsets() {
    for (name, text) in samples() {
        let step = (text.len() / 300).max(1);
        for cut in (0..text.len()).step_by(step).chain(0..200) {
            if let Err(e) = exercise(name, &text[..cut]) {
                assert_located(name, &e);
            }
        }
        // An SP3 cut before its EOF is an error, or read with a warning.
        if name == SP3 {
            for cut in (0..text.len() - 4).step_by(step) {
                match parse_sp3(name, &text[..cut]) {
                    Ok(sp3) => assert!(!sp3.warnings.is_empty(), "cut {cut}"),
                    Err(e) => assert_located(name, &e),
                }
            }
        }
    }
}

#[test]
fn a_real_sp3_product_cut_short_is_read_with_a_warning() {
    // Before (issue #20): refused as `truncated`. The real GRG product of
    // 2020-06-25 cut after 3 of its epochs, as an interrupted download is.
    let full_text = ascent_gnss::text::read_path(&data(SP3)).unwrap();
    let full = parse_sp3("full.sp3", &full_text).unwrap();
    assert!(full.warnings.is_empty());
    let fourth = full_text.match_indices("\n*  ").nth(3).unwrap().0 + 1;
    let cut = parse_sp3("cut.sp3", &full_text[..fourth]).unwrap();
    assert_eq!(cut.epochs.len(), 3);
    assert_eq!(cut.epochs[..], full.epochs[..3]);
    assert_eq!(
        cut.warnings[1],
        format!(
            "cut.sp3: 3 epochs, the header announces {}",
            full.header.n_epochs
        )
    );
    assert!(
        cut.warnings[0].starts_with("cut.sp3: no EOF line"),
        "{:?}",
        cut.warnings
    );
    // A header alone is no product.
    let header_end = full_text.find("\n*  ").unwrap() + 1;
    let e = parse_sp3("hollow.sp3", &full_text[..header_end]).unwrap_err();
    assert!(e.to_string().contains("no SP3 epochs"), "{e}");
}

/// The real GRG product with its second epoch line repeated, or set back
/// before the first: refused at that line (it had panicked in the
/// interpolation, which divides by the epochs' spacing).
#[test]
fn sp3_epochs_out_of_order_are_refused_at_their_line() {
    let text = ascent_gnss::text::read_path(&data(SP3)).unwrap();
    let starts: Vec<usize> = text.match_indices("\n*  ").map(|(i, _)| i + 1).collect();
    let epoch_line = |k: usize| &text[starts[k]..starts[k] + text[starts[k]..].find('\n').unwrap()];
    let line_of = |at: usize| text[..at].matches('\n').count() + 1;
    for replacement in [epoch_line(0), epoch_line(1)] {
        let mut bad = text.clone();
        let third = epoch_line(2).to_string();
        bad.replace_range(starts[2]..starts[2] + third.len(), replacement);
        let e = parse_sp3("bad.sp3", &bad).unwrap_err().to_string();
        let expected = format!("bad.sp3:{}:", line_of(starts[2]));
        assert!(e.starts_with(&expected) && e.contains("not after"), "{e}");
    }
}

#[test]
fn a_gps_record_cut_short_is_an_error_at_its_line() {
    let text = samples()[0].1.clone();
    let start = text.lines().position(|l| l.starts_with("G0")).unwrap();
    let kept: Vec<&str> = text.lines().take(start + 5).collect();
    let rest: Vec<&str> = text.lines().skip(start + 8).collect();
    let broken = format!("{}\n{}\n", kept.join("\n"), rest.join("\n"));
    let e = parse_nav("cut.rnx", &broken).unwrap_err();
    assert_eq!(e.line, Some(start + 1), "{e}");
    assert!(
        e.to_string().contains("GPS record of 5 lines, expected 8"),
        "{e}"
    );
}

#[test]
fn unknown_system_and_wrong_types() {
    let nav = samples()[0].1.clone();
    let line = nav.lines().position(|l| l.starts_with("G0")).unwrap();
    let broken: String = nav
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i == line {
                format!("X01{}\n", &l[3..])
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    let e = parse_nav("x.rnx", &broken).unwrap_err();
    assert_eq!(e.line, Some(line + 1));
    assert!(e.to_string().contains("bad satellite id \"X01\""), "{e}");
    let obs = samples()[1].1.clone();
    let e = parse_nav("obs.rnx", &obs).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("obs.rnx:1: not a RINEX navigation file"),
        "{e}"
    );
    assert!(parse_obs("nav.rnx", &nav)
        .unwrap_err()
        .to_string()
        .starts_with("nav.rnx:1: not a RINEX observation"));
    assert!(parse_sp3("nav.rnx", &nav)
        .unwrap_err()
        .to_string()
        .starts_with("nav.rnx:1: not a SP3-c/d"));
    let v1 = nav.replacen("     3.05", "     1.00", 1);
    assert!(matches!(
        parse_nav("v1.rnx", &v1).unwrap_err().kind,
        ErrorKind::Version(_)
    ));
    // A RINEX 3 body under a RINEX 2 version line: an error at its line.
    let v2 = nav.replacen("     3.05", "     2.11", 1);
    assert!(parse_nav("v2.rnx", &v2).unwrap_err().line.is_some());
    for empty in ["", "\n", "garbage\n"] {
        assert!(
            parse_nav("e", empty).is_err()
                && parse_obs("e", empty).is_err()
                && parse_sp3("e", empty).is_err()
        );
        assert!(inspect_text("e", empty).is_err());
    }
}

#[test]
fn broken_gzip_is_an_error() {
    let bytes = std::fs::read(data(NAV)).unwrap();
    for cut in [2, 10, 100, 10_000, bytes.len() / 2, bytes.len() - 1] {
        match decode_bytes("nav.gz", &bytes[..cut]) {
            Err(e) => assert!(
                matches!(e.kind, ErrorKind::Input(TextError::Gzip(_))),
                "{e}"
            ),
            // A cut at a deflate block boundary may still decompress a prefix.
            Ok(text) => {
                if let Err(e) = exercise(NAV, &text) {
                    assert_located(NAV, &e);
                }
            }
        }
    }
    let mut flipped = bytes.clone();
    flipped[5000] ^= 0xff;
    if let Ok(text) = decode_bytes("nav.gz", &flipped) {
        let _ = exercise(NAV, &text);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    /// Random byte flips, insertions and deletions in real files.
    #[test]
    fn random_mutations_never_panic(
        which in 0usize..3,
        edits in prop::collection::vec((0.0f64..1.0, any::<u8>(), 0u8..3), 1..8),
    ) {
        let (name, text) = &samples()[which];
        let mut bytes = text.as_bytes().to_vec();
        for (pos, byte, op) in edits {
            let i = ((bytes.len() as f64) * pos) as usize % bytes.len().max(1);
            match op {
                0 => bytes[i] = byte,
                1 => bytes.insert(i, byte),
                _ => { bytes.remove(i); }
            }
        }
        let text = decode_bytes(name, &bytes).unwrap();
        if let Err(e) = exercise(name, &text) {
            assert_located(name, &e);
        }
    }

    /// Digits replaced by other digits keep every line well-formed: values
    /// change, the reader and the orbit code must still not panic.
    #[test]
    fn digit_changes_never_panic(pos in prop::collection::vec(0.0f64..1.0, 1..20), d in any::<u8>()) {
        let (name, text) = &samples()[0];
        let mut bytes = text.as_bytes().to_vec();
        for p in pos {
            let i = ((bytes.len() as f64) * p) as usize % bytes.len();
            if bytes[i].is_ascii_digit() {
                bytes[i] = b'0' + d % 10;
            }
        }
        let text = String::from_utf8(bytes).unwrap();
        if let Err(e) = exercise(name, &text) {
            assert_located(name, &e);
        }
    }
}
