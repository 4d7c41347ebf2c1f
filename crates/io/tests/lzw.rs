//! `.Z` files against `gzip -dc` (an independent LZW decoder): a real
//! archive file (codes up to 16 bits) and one made by ncompress with codes
//! of at most 10 bits, whose table fills and is cleared once
//! (testdata/gnss/README.md).

#![allow(clippy::unwrap_used)]

use ascent_io::text::read_bounded;
use sha2::{Digest, Sha256};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata/gnss")
        .join(name)
}

fn uncompress(bytes: &[u8]) -> Vec<u8> {
    ascent_io::lzw::uncompress(bytes, |e| e, |_| Ok::<(), String>(())).unwrap()
}

#[test]
fn an_archive_z_file_equals_gzip_dc() {
    let plain = uncompress(&read_bounded(&data("ac660270.18o.Z")).unwrap());
    let hex: String = Sha256::digest(&plain)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(
        hex,
        "cc693e6a162d5a61452f35820a7e24743180ca952a8cbd471b90a0ca0123e865"
    );
    let text = ascent_io::text::read_ascii(&data("ac660270.18o.Z")).unwrap();
    assert!(text.starts_with("     2.11           OBSERVATION DATA"));
}

#[test]
fn ten_bit_codes_and_a_table_clear_give_the_original() {
    let z = read_bounded(&data("york0440.first100.15o.b10.Z")).unwrap();
    assert_eq!(z.get(2), Some(&0x8a), "block mode, 10-bit codes");
    let original = read_bounded(&data("york0440.first100.15o")).unwrap();
    assert_eq!(uncompress(&z), original);
}

#[test]
fn a_cut_stream_gives_a_prefix_and_a_corrupt_one_an_error() {
    let z = read_bounded(&data("ac660270.18o.Z")).unwrap();
    let full = uncompress(&z);
    let cut = uncompress(z.get(..z.len() / 2).unwrap());
    assert!(full.starts_with(&cut) && cut.len() > full.len() / 3);
    let mut corrupt = z.clone();
    for b in corrupt.iter_mut().skip(1000).take(50) {
        *b = 0xff;
    }
    let result = ascent_io::lzw::uncompress(&corrupt, |e| e, |_| Ok::<(), String>(()));
    assert!(result.map(|v| v != full).unwrap_or(true));
}
