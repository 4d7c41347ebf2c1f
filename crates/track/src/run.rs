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

/// Tracks a bank of `tables` (name and table, the nominal first; see
/// [`crate::bank`]) in each of `modes` in one pass over `feed`, as
/// [`track_modes`] tracks one table: the chosen table's output per mode.
/// Each table's rows go to a fork of its mode's sink where the sink forks
/// ([`RowSink::fork`]), and the chosen table's become the sink's;
/// otherwise they are kept and sent at the end. The feed's first error,
/// or a sink's, ends the run.
pub fn track_bank_modes<'a, S: RowSink + Send, E: From<TrackError>>(
    modes: &[Mode],
    setup: Setup<'a>,
    tables: &[(&str, &'a ascent_core::nominal::Nominal)],
    feed: impl Iterator<Item = Result<Measurement, E>>,
    mut sinks: Option<&mut [S]>,
) -> Result<Vec<TrackOutput>, E> {
    let rows = |e: std::io::Error| E::from(TrackError::Rows(e));
    if let Some(sinks) = sinks.as_deref().filter(|s| s.len() != modes.len()) {
        let e = format!("{} sinks for {} modes", sinks.len(), modes.len());
        return Err(rows(std::io::Error::other(e)));
    }
    let mut forks: Vec<Option<Vec<S>>> = Vec::with_capacity(modes.len());
    for k in 0..modes.len() {
        forks.push(match sinks.as_deref_mut().and_then(|s| s.get_mut(k)) {
            Some(sink) => fork_each(sink, tables.len()).map_err(rows)?,
            None => None,
        });
    }
    let config = crate::bank::BankConfig::default();
    let mut lanes = Vec::with_capacity(modes.len());
    for (&mode, forks) in modes.iter().zip(&mut forks) {
        let mut bank = crate::bank::TrackerBank::new(mode, setup, tables, config)?;
        if let Some(forks) = forks {
            bank.set_sinks(
                forks
                    .iter_mut()
                    .map(|s| s as &mut (dyn RowSink + Send))
                    .collect(),
            );
        }
        lanes.push(Lane::new(bank));
    }
    for m in feed {
        let m = Rc::new(m?);
        for lane in &mut lanes {
            lane.push(Rc::clone(&m));
        }
        if lanes.iter().any(|l| l.target.rows_failed()) {
            break; // as in `track_modes`
        }
    }
    // Every bank ends (and lets go of its forks) before the rows move.
    let runs = lanes
        .into_iter()
        .map(|lane| lane.drain().finish())
        .collect::<Result<Vec<_>, _>>()?;
    let mut outputs = Vec::with_capacity(modes.len());
    for (k, (run, forks)) in runs.into_iter().zip(forks).enumerate() {
        let chosen = run.record.in_use;
        let mut out = run.into_chosen().ok_or(TrackError::EmptyBank)?;
        if let Some(sink) = sinks.as_deref_mut().and_then(|s| s.get_mut(k)) {
            match forks {
                Some(forks) => adopt_chosen(sink, forks, chosen).map_err(rows)?,
                None => send_rows(&mut out, sink).map_err(rows)?,
            }
        }
        outputs.push(out);
    }
    Ok(outputs)
}

/// A fork of `sink` for each of `n` tables; `None` if it does not fork.
fn fork_each<S: RowSink>(sink: &mut S, n: usize) -> std::io::Result<Option<Vec<S>>> {
    let mut forks = Vec::with_capacity(n);
    for _ in 0..n {
        match sink.fork()? {
            Some(fork) => forks.push(fork),
            None => return forks.into_iter().try_for_each(S::discard).map(|()| None),
        }
    }
    Ok(Some(forks))
}

/// Gives `sink` the rows of fork `chosen`, discarding the others.
fn adopt_chosen<S: RowSink>(sink: &mut S, forks: Vec<S>, chosen: usize) -> std::io::Result<()> {
    for (i, fork) in forks.into_iter().enumerate() {
        if i == chosen {
            sink.adopt(fork)?;
        } else {
            fork.discard()?;
        }
    }
    Ok(())
}

/// Moves a run's kept rows into `sink` (a bank chooses its run at the end,
/// so its rows are kept until then).
fn send_rows(out: &mut TrackOutput, sink: &mut impl RowSink) -> std::io::Result<()> {
    for record in std::mem::take(&mut out.measurements) {
        sink.measurement(&record)?;
    }
    for row in std::mem::take(&mut out.trajectory) {
        sink.trajectory(&row)?;
    }
    Ok(())
}

/// What a [`Lane`] feeds: one tracker, or a bank of them.
pub(crate) trait LaneTarget {
    /// Whether `epoch` is inside the flight window (else straight to
    /// stage 1, past the reordering window).
    fn in_window(&self, epoch: hifitime::Epoch) -> bool;
    /// Takes one measurement.
    fn take(&mut self, m: &Measurement);
    /// Sees the measurements of one time tag before they are taken
    /// ([`crate::tracker::Tracker::screen_epoch`]).
    fn screen<T: Borrow<Measurement>>(&mut self, group: &[T]);
}

impl LaneTarget for AnyTracker<'_> {
    fn in_window(&self, epoch: hifitime::Epoch) -> bool {
        AnyTracker::in_window(self, epoch)
    }

    fn take(&mut self, m: &Measurement) {
        self.push_counted(m);
    }

    fn screen<T: Borrow<Measurement>>(&mut self, group: &[T]) {
        self.screen_epoch(group);
    }
}

impl LaneTarget for crate::bank::TrackerBank<'_> {
    fn in_window(&self, epoch: hifitime::Epoch) -> bool {
        self.in_use().is_some_and(|t| t.in_window(epoch))
    }

    fn take(&mut self, m: &Measurement) {
        self.push(m);
    }

    fn screen<T: Borrow<Measurement>>(&mut self, group: &[T]) {
        self.screen_epoch(group);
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
        self.feed_due();
    }

    /// Releases what the window still holds; the target, fed everything.
    pub(crate) fn drain(mut self) -> K {
        self.order.finish(&mut self.due);
        self.feed_due();
        self.target
    }

    /// Feeds the released measurements in order, each time tag's shown to
    /// the target together first.
    fn feed_due(&mut self) {
        for group in self
            .due
            .chunk_by(|a, b| a.borrow().epoch == b.borrow().epoch)
        {
            self.target.screen(group);
            for m in group {
                self.target.take(m.borrow());
            }
        }
        self.due.clear();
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
