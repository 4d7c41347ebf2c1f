//! The stream's line reader alone (`parse_line` on every line of the
//! input): the fast half of `stream_line`, whose tracking session per input
//! holds it to ≈ 50 inputs/s, so that the reader itself gets its 10 M
//! executions (issue 18).
#![no_main]

use ascent_fuzz::{epoch, text};
use ascent_track::stream::parse_line;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    for (i, line) in text(data).lines().enumerate() {
        let _ = parse_line(line, i + 1, epoch());
    }
});
