//! Paths of the shared real data (copied into `testdata/gnss`).
#![allow(dead_code)]

use std::path::PathBuf;

pub fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../testdata/gnss")
        .join(name)
}

pub const NAV: &str = "ESBC00DNK_R_20201770000_01D_MN.rnx.gz";
pub const SP3: &str = "GRG0MGXFIN_20201770000_01D_15M_ORB.SP3.gz";
pub const OBS: &str = "ESBC00DNK_R_20201770000_01D_30S_MO.first30min.rnx";

/// The file's text, decompressed.
pub fn text(name: &str) -> String {
    ascent_gnss::text::read_path(&data(name)).unwrap_or_default()
}
