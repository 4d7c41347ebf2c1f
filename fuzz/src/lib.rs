//! Shared pieces of the fuzz targets: turning bytes into reader input and
//! the fixed context (an epoch, the test stations, a real broadcast file)
//! that some readers' output is exercised against.
//!
//! The oracle of every target is only: no panic, no hang, no runaway
//! memory. A reader may reject anything; what it accepts is used the way
//! the CLI would use it, so that an accepted-but-inconsistent value shows up
//! as a panic further on.
#![forbid(unsafe_code)]

use ascent_gnss::Broadcast;
use ascent_radar::station::{read_stations_csv, Station};
use hifitime::Epoch;
use std::borrow::Cow;
use std::sync::OnceLock;

/// The name errors carry.
pub const SOURCE: &str = "fuzz";

/// The bytes as text, invalid UTF-8 replaced (so non-ASCII characters,
/// multi-byte ones included, reach the readers too).
pub fn text(data: &[u8]) -> Cow<'_, str> {
    String::from_utf8_lossy(data)
}

/// A fixed epoch, for the readers' epoch overrides.
pub fn epoch() -> Epoch {
    static E: OnceLock<Epoch> = OnceLock::new();
    *E.get_or_init(|| ascent_core::time::parse_epoch("2024-03-20T12:00:00 UTC").unwrap_or_default())
}

/// The stations of `testdata/radar/stations.csv`.
pub fn stations() -> &'static [Station] {
    static S: OnceLock<Vec<Station>> = OnceLock::new();
    S.get_or_init(|| {
        read_stations_csv(include_str!("../../testdata/radar/stations.csv"), "s")
            .unwrap_or_default()
    })
}

/// The real broadcast navigation file of `testdata/gnss`.
pub fn broadcast() -> &'static Broadcast {
    static B: OnceLock<Broadcast> = OnceLock::new();
    B.get_or_init(|| {
        let gz = include_bytes!("../../testdata/gnss/ESBC00DNK_R_20201770000_01D_MN.rnx.gz");
        let nav = ascent_gnss::text::decode_bytes("nav", gz)
            .ok()
            .and_then(|t| ascent_gnss::nav::parse_nav("nav", &t).ok())
            .unwrap_or_default();
        Broadcast::new(&nav)
    })
}

/// Runs `f` on the text the GNSS readers would see in `data`: decompressed
/// and decoded by `decode_bytes` (gzip, `.Z`, bytes not UTF-8 taken as
/// `?`), and, when `data` is valid UTF-8 that is not ASCII, on the bytes as
/// they are (so multi-byte characters reach the reader too).
pub fn each_text(data: &[u8], mut f: impl FnMut(&str)) {
    if let Ok(text) = ascent_gnss::text::decode_bytes(SOURCE, data) {
        f(&text);
    }
    if let Ok(text) = std::str::from_utf8(data) {
        if !text.is_ascii() {
            f(text);
        }
    }
}
