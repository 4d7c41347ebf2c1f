//! Nominal trajectory CSV (`Nominal::from_csv`), with and without an epoch
//! override; what reads is interpolated at its ends, at each node and at
//! each discontinuity, printed, written back and read again.
#![no_main]

use ascent_core::nominal::Nominal;
use ascent_fuzz::{epoch, text, SOURCE};
use libfuzzer_sys::fuzz_target;

fn exercise(n: &Nominal) {
    let (start, end) = n.span_s();
    for t in [start, end, 0.5 * (start + end), start - 1.0, end + 1.0] {
        let _ = n.state_at_s(t);
    }
    for node in n.nodes().iter().take(64) {
        let _ = n.state_at_s(node.t_s);
    }
    for t in n.discontinuities_s() {
        let _ = n.state_at_s(t);
    }
    let _ = n.state_at(n.liftoff());
    let _ = n.nssk();
    let _ = n.to_string();
    let csv = n.to_csv();
    let _ = Nominal::from_csv(&csv, "again", None);
}

fuzz_target!(|data: &[u8]| {
    let text = text(data);
    if let Ok(n) = Nominal::from_csv(&text, SOURCE, None) {
        exercise(&n);
    }
    if let Ok(n) = Nominal::from_csv(&text, SOURCE, Some(epoch())) {
        exercise(&n);
    }
});
