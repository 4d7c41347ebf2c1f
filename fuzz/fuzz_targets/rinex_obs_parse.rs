//! The RINEX observation reader alone (`decode_bytes` then `parse_obs`,
//! which is the epoch-at-a-time `EpochReader` over the whole text, valid
//! UTF-8 also as is): the fast half of
//! `rinex_obs`, whose position solutions per input hold it to ≈ 1 k
//! inputs/s, so that the reader itself gets its 10 M executions (issue 18).
#![no_main]

use ascent_fuzz::{each_text, SOURCE};
use ascent_gnss::obs::parse_obs;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    each_text(data, |text| {
        let _ = parse_obs(SOURCE, text).map(|obs| obs.epochs.len());
    });
});
