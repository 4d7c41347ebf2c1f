//! Running a whole batch of measurements through the pipeline.

use crate::config::Mode;
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::setup::Setup;
use crate::stage1::Reorder;
use crate::tracker::Tracker;
use crate::tuning::state_layout;
use crate::TrackError;
use hifitime::Epoch;

/// State size of the radar mode: position, velocity, acceleration.
pub const N_RADAR: usize = 9;
/// State size of the loose mode: PVA plus the GNSS position bias.
pub const N_LOOSE: usize = 12;
/// State size of the tight mode: PVA, clock bias, drift, GLONASS offset and
/// the GNSS position bias.
pub const N_TIGHT: usize = 15;
/// State size of tight mode with Galileo: its offset added.
pub const N_TIGHT_GALILEO: usize = 16;

/// Evaluates `$body` with the const `$n` bound to the state size `$dim`:
/// the sizes above, and each less the three acceleration states
/// (`MotionModel::WhiteAcceleration`). Any other size is given 16, which
/// the filter then refuses (`FusionError::StateSize`, naming 16 and the
/// layout's size).
macro_rules! with_state_size {
    ($dim:expr, $n:ident => $body:expr) => {
        with_state_size!(@sizes $dim, $n, $body; 6, 9, 12, 13, 15)
    };
    (@sizes $dim:expr, $n:ident, $body:expr; $($size:literal),*) => {
        match $dim {
            $($size => {
                const $n: usize = $size;
                $body
            })*
            _ => {
                const $n: usize = 16;
                $body
            }
        }
    };
}
pub(crate) use with_state_size;

/// Reordering window of the batch pipeline, s of tag time: the stream's
/// default ([`crate::stream::DEFAULT_WINDOW_S`]), so that a batch and a
/// stream of the same lines give the same result.
pub const REORDER_WINDOW_S: f64 = crate::stream::DEFAULT_WINDOW_S;

/// Tracks one flight in one mode: every measurement of a kind the mode
/// fuses gets a disposition; the output holds the report set's rows.
/// Measurements are taken in the order given (see [`merge_by_time`]),
/// except that those out of tag order by up to [`REORDER_WINDOW_S`] are
/// put back in order first (a measurement whose tag is a little ahead waits
/// for the others); records come in processing order.
pub fn track(
    mode: Mode,
    setup: Setup<'_>,
    measurements: &[Measurement],
) -> Result<TrackOutput, TrackError> {
    with_state_size!(layout_of(mode, &setup).dim(), N => run::<N>(mode, setup, measurements))
}

fn run<const N: usize>(
    mode: Mode,
    setup: Setup<'_>,
    measurements: &[Measurement],
) -> Result<TrackOutput, TrackError> {
    let mut tracker = Tracker::<N>::new(mode, setup, layout_of(mode, &setup))?;
    let mut order = Reorder::new(REORDER_WINDOW_S);
    let mut due = Vec::new();
    for m in measurements {
        if !tracker.in_window(m.epoch) {
            tracker.push_counted(m);
            continue;
        }
        if let Some(late) = order.push(m.epoch, m, &mut due) {
            due.push(late);
        }
        for m in due.drain(..) {
            tracker.push_counted(m);
        }
    }
    order.finish(&mut due);
    for m in due {
        tracker.push_counted(m);
    }
    tracker.finish()
}

/// Merges several time-ordered sources (files, stations) into one stream
/// by time tag, keeping each source's own order, so that a source whose
/// tags go backwards is still caught by stage 1.
///
/// An item is merged at the earlier of its own tag and its successor's:
/// one wild tag far ahead (a date typo) then comes in its place, for stage
/// 1 to reject alone, instead of holding back the rest of its source until
/// every other source has run out (when all of it would be `time_reversed`).
pub fn merge_by_time(sources: Vec<Vec<Measurement>>) -> Vec<Measurement> {
    let total = sources.iter().map(Vec::len).sum();
    let mut heads: Vec<_> = sources
        .into_iter()
        .map(|s| {
            let keys = merge_keys(&s);
            keys.into_iter().zip(s).peekable()
        })
        .collect();
    let mut out = Vec::with_capacity(total);
    loop {
        let next = heads
            .iter_mut()
            .enumerate()
            .filter_map(|(i, h)| h.peek().map(|(key, _)| (i, *key)))
            .min_by(|a, b| a.1.cmp(&b.1).then(a.0.cmp(&b.0)));
        match next.and_then(|(i, _)| heads.get_mut(i)?.next()) {
            Some((_, m)) => out.push(m),
            None => break,
        }
    }
    out
}

/// Each item's merge key: the earlier of its tag and the next item's.
fn merge_keys(source: &[Measurement]) -> Vec<Epoch> {
    let next = source.iter().skip(1).map(|m| Some(m.epoch)).chain([None]);
    source
        .iter()
        .zip(next)
        .map(|(m, n)| n.map_or(m.epoch, |n| n.min(m.epoch)))
        .collect()
}

/// The state layout of `mode` for this set-up (its receiver's systems).
pub fn layout_of(mode: Mode, setup: &Setup<'_>) -> ascent_fusion::StateLayout {
    let systems = setup.gnss.map_or(&[][..], |g| g.systems.as_slice());
    state_layout(mode, setup.config, systems)
}
