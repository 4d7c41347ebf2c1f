//! The RINEX navigation reader alone (`decode_bytes` then `parse_nav`,
//! valid UTF-8 also as is): the fast half
//! of `rinex_nav`, whose orbit evaluations per input hold it to ≈ 1.5 k
//! inputs/s, so that the reader itself gets its 10 M executions (issue 18).
#![no_main]

use ascent_fuzz::{each_text, SOURCE};
use ascent_gnss::nav::parse_nav;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    each_text(data, |text| {
        let _ = parse_nav(SOURCE, text).map(|nav| nav.gps.len());
    });
});
