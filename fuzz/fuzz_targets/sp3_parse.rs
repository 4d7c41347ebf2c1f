//! The SP3 reader alone (`decode_bytes` then `parse_sp3`, valid UTF-8 also
//! as is): the fast half of `sp3`, whose
//! interpolation per input holds it to ≈ 1 k inputs/s, so that the reader
//! itself gets its 10 M executions (issue 18).
#![no_main]

use ascent_fuzz::{each_text, SOURCE};
use ascent_gnss::sp3::parse_sp3;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    each_text(data, |text| {
        let _ = parse_sp3(SOURCE, text).map(|sp3| sp3.epochs.len());
    });
});
