//! Running a whole batch of measurements through the pipeline.

use crate::any::AnyTracker;
use crate::config::Mode;
use crate::feed::{Feed, Source};
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::setup::Setup;
use crate::sink::RowSink;
use crate::stage1::Reorder;
use crate::tuning::state_layout;
use crate::TrackError;
use std::borrow::Borrow;
use std::rc::Rc;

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
    let mut lane = Lane::new(AnyTracker::new(mode, setup)?);
    for m in measurements {
        lane.push(m);
    }
    lane.finish()
}

/// Tracks one flight in each of `modes` in one pass over `feed`, so that
/// the feed is read once and need not be held: the same outputs as
/// [`track`] per mode on the feed collected. `sinks`, when given, has one
/// sink per mode, in order, which takes that mode's rows
/// ([`crate::Tracker::set_sink`]). The feed's first error ends the run.
pub fn track_modes<'a, E: From<TrackError>>(
    modes: &[Mode],
    setup: Setup<'a>,
    feed: impl Iterator<Item = Result<Measurement, E>>,
    sinks: Option<Vec<&'a mut (dyn RowSink + Send)>>,
) -> Result<Vec<TrackOutput>, E> {
    let mut lanes = modes
        .iter()
        .map(|&mode| Ok(Lane::new(AnyTracker::new(mode, setup)?)))
        .collect::<Result<Vec<_>, TrackError>>()?;
    if let Some(sinks) = sinks {
        if sinks.len() != lanes.len() {
            let e = format!("{} sinks for {} modes", sinks.len(), lanes.len());
            return Err(TrackError::Rows(std::io::Error::other(e)).into());
        }
        for (lane, sink) in lanes.iter_mut().zip(sinks) {
            lane.target.set_sink(sink);
        }
    }
    for m in feed {
        let m = Rc::new(m?);
        for lane in &mut lanes {
            lane.push(Rc::clone(&m));
        }
        // A sink that failed (a full disk) ends the run now, not after the
        // rest of the input: `finish` returns its error.
        if lanes.iter().any(|l| l.target.rows_failed()) {
            break;
        }
    }
    Ok(lanes
        .into_iter()
        .map(Lane::finish)
        .collect::<Result<_, _>>()?)
}

/// What a [`Lane`] feeds: one tracker, or a bank of them.
pub(crate) trait LaneTarget {
    /// Whether `epoch` is inside the flight window (else straight to
    /// stage 1, past the reordering window).
    fn in_window(&self, epoch: hifitime::Epoch) -> bool;
    /// Takes one measurement.
    fn take(&mut self, m: &Measurement);
}

impl LaneTarget for AnyTracker<'_> {
    fn in_window(&self, epoch: hifitime::Epoch) -> bool {
        AnyTracker::in_window(self, epoch)
    }

    fn take(&mut self, m: &Measurement) {
        self.push_counted(m);
    }
}

impl LaneTarget for crate::bank::TrackerBank<'_> {
    fn in_window(&self, epoch: hifitime::Epoch) -> bool {
        self.in_use().is_some_and(|t| t.in_window(epoch))
    }

    fn take(&mut self, m: &Measurement) {
        self.push(m);
    }
}

/// One mode's tracker (or bank) behind its reordering window:
/// measurements out of tag order by up to [`REORDER_WINDOW_S`] are put
/// back in order; one outside the flight window goes straight to stage 1.
pub(crate) struct Lane<K, T> {
    pub(crate) target: K,
    order: Reorder<T>,
    due: Vec<T>,
}

impl<K: LaneTarget, T: Borrow<Measurement>> Lane<K, T> {
    pub(crate) fn new(target: K) -> Self {
        Self {
            target,
            order: Reorder::new(REORDER_WINDOW_S),
            due: Vec::new(),
        }
    }

    pub(crate) fn push(&mut self, m: T) {
        let epoch = m.borrow().epoch;
        if !self.target.in_window(epoch) {
            self.target.take(m.borrow());
            return;
        }
        if let Some(late) = self.order.push(epoch, m, &mut self.due) {
            self.due.push(late);
        }
        for m in self.due.drain(..) {
            self.target.take(m.borrow());
        }
    }

    /// Releases what the window still holds; the target, fed everything.
    pub(crate) fn drain(mut self) -> K {
        self.order.finish(&mut self.due);
        for m in self.due.drain(..) {
            self.target.take(m.borrow());
        }
        self.target
    }
}

impl<T: Borrow<Measurement>> Lane<AnyTracker<'_>, T> {
    fn finish(self) -> Result<TrackOutput, TrackError> {
        self.drain().finish()
    }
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
    let sources = sources.into_iter().map(Source::from).collect();
    // Sources in memory cannot fail.
    Feed::new(sources)
        .map(|feed| feed.flatten().collect())
        .unwrap_or_default()
}

/// The state layout of `mode` for this set-up (its receiver's systems).
pub fn layout_of(mode: Mode, setup: &Setup<'_>) -> ascent_fusion::StateLayout {
    let systems = setup.gnss.map_or(&[][..], |g| g.systems.as_slice());
    state_layout(mode, setup.config, systems)
}
