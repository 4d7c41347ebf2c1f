//! Stream lines (`parse_line`, every line of the input), and the same
//! lines through a whole `StreamSession` of the default scenario (the
//! mode chosen by the input's length): reordering window, tracker, reports
//! and the final orbit and summary.
#![no_main]

use ascent_fuzz::text;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::stream::{parse_line, StreamSession};
use ascent_track::Mode;
use libfuzzer_sys::fuzz_target;

thread_local! {
    /// The default scenario, prepared once (its nominal targeted).
    static PREPARED: Option<&'static Prepared> =
        Prepared::new(&Scenario::default()).ok().map(|p| &*Box::leak(Box::new(p)));
}

fuzz_target!(|data: &[u8]| {
    let text = text(data);
    let Some(prepared) = PREPARED.with(|p| *p) else {
        return;
    };
    let liftoff = prepared.nominal.liftoff();
    for (i, line) in text.lines().enumerate().take(256) {
        let _ = parse_line(line, i + 1, liftoff);
    }
    let mode = [Mode::Radar, Mode::Loose, Mode::Tight][data.len() % 3];
    // Impact points cost ≈ 5 M instructions a report (the target ran at
    // ≈ 120 inputs/s with them): one input in eight computes them.
    let mut setup = prepared.setup(None, false);
    setup.impact_points = data.len() % 8 == 0;
    let Ok(mut session) = StreamSession::new(mode, setup, 2.0, 10.0) else {
        return;
    };
    for (i, line) in text.lines().enumerate().take(256) {
        let _ = session.line(line, i + 1);
    }
    let _ = session.finish();
});
