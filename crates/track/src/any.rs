//! A tracker of any mode behind one type: each mode has its own state size,
//! so its filter is a different `Tracker<N>`.

use crate::config::Mode;
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::records::{DeviationRow, MeasurementRecord, TrajectoryRow};
use crate::run::{layout_of, N_LOOSE, N_RADAR, N_TIGHT, N_TIGHT_GALILEO};
use crate::setup::Setup;
use crate::tracker::Tracker;
use crate::TrackError;

/// A running tracker in one of the three modes.
pub enum AnyTracker<'a> {
    /// Radar only, 9 states.
    Radar(Box<Tracker<'a, N_RADAR>>),
    /// Loose, 12 states.
    Loose(Box<Tracker<'a, N_LOOSE>>),
    /// Tight (GPS and GLONASS), 15 states.
    Tight(Box<Tracker<'a, N_TIGHT>>),
    /// Tight with Galileo too (its offset added), 16 states.
    TightGalileo(Box<Tracker<'a, N_TIGHT_GALILEO>>),
}

macro_rules! each {
    ($self:expr, $t:ident => $e:expr) => {
        match $self {
            AnyTracker::Radar($t) => $e,
            AnyTracker::Loose($t) => $e,
            AnyTracker::Tight($t) => $e,
            AnyTracker::TightGalileo($t) => $e,
        }
    };
}

impl<'a> AnyTracker<'a> {
    /// A tracker for `mode` at lift-off.
    pub fn new(mode: Mode, setup: Setup<'a>) -> Result<Self, TrackError> {
        let layout = layout_of(mode, &setup);
        Ok(match mode {
            Mode::Radar => Self::Radar(Box::new(Tracker::new(mode, setup, layout)?)),
            Mode::Loose => Self::Loose(Box::new(Tracker::new(mode, setup, layout)?)),
            Mode::Tight if layout.dim() == N_TIGHT_GALILEO => {
                Self::TightGalileo(Box::new(Tracker::new(mode, setup, layout)?))
            }
            Mode::Tight => Self::Tight(Box::new(Tracker::new(mode, setup, layout)?)),
        })
    }

    /// See [`Tracker::push`].
    pub fn push(&mut self, m: &Measurement) -> Option<MeasurementRecord> {
        each!(self, t => t.push(m))
    }

    /// See [`Tracker::in_window`].
    pub fn in_window(&self, epoch: hifitime::Epoch) -> bool {
        each!(self, t => t.in_window(epoch))
    }

    /// See [`Tracker::deviations`].
    pub fn deviations(&self) -> &[DeviationRow] {
        each!(self, t => t.deviations())
    }

    /// See [`Tracker::impacts`].
    pub fn impacts(&self) -> &[crate::impact::ImpactRow] {
        each!(self, t => t.impacts())
    }

    /// See [`Tracker::latest_state`].
    pub fn latest_state(&self) -> Option<&TrajectoryRow> {
        each!(self, t => t.latest_state())
    }

    /// See [`Tracker::channel_health`].
    pub fn channel_health(&self) -> Vec<(String, ascent_fusion::ChannelStats)> {
        each!(self, t => t.channel_health())
    }

    /// See [`Tracker::schedule_swap`].
    pub fn schedule_swap(
        &mut self,
        swap: crate::swap::NominalSwap<'a>,
    ) -> Result<(), crate::swap::SwapError> {
        each!(self, t => t.schedule_swap(swap))
    }

    /// See [`Tracker::last_log_likelihood`].
    pub fn last_log_likelihood(&self) -> f64 {
        each!(self, t => t.last_log_likelihood())
    }

    /// See [`Tracker::in_event_window`].
    pub fn in_event_window(&self) -> bool {
        each!(self, t => t.in_event_window())
    }

    /// See [`Tracker::take_event_exactly`].
    pub fn take_event_exactly(&mut self, t_s: f64) -> bool {
        each!(self, t => t.take_event_exactly(t_s))
    }

    /// See [`Tracker::swaps`].
    pub fn swaps(&self) -> &[crate::swap::SwapRecord] {
        each!(self, t => t.swaps())
    }

    /// See [`Tracker::finish`].
    pub fn finish(self) -> Result<TrackOutput, TrackError> {
        each!(self, t => t.finish())
    }
}
