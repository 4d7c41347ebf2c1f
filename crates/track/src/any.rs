//! A tracker of any mode behind one type: each mode has its own state size,
//! so its filter is a different `Tracker<N>`.

use crate::config::Mode;
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::records::{DeviationRow, MeasurementRecord, TrajectoryRow};
use crate::run::{N_LOOSE, N_RADAR, N_TIGHT};
use crate::setup::Setup;
use crate::tracker::Tracker;
use crate::tuning::state_layout;
use crate::TrackError;

/// A running tracker in one of the three modes.
pub enum AnyTracker<'a> {
    /// Radar only, 9 states.
    Radar(Box<Tracker<'a, N_RADAR>>),
    /// Loose, 12 states.
    Loose(Box<Tracker<'a, N_LOOSE>>),
    /// Tight, 15 states.
    Tight(Box<Tracker<'a, N_TIGHT>>),
}

macro_rules! each {
    ($self:expr, $t:ident => $e:expr) => {
        match $self {
            AnyTracker::Radar($t) => $e,
            AnyTracker::Loose($t) => $e,
            AnyTracker::Tight($t) => $e,
        }
    };
}

impl<'a> AnyTracker<'a> {
    /// A tracker for `mode` at lift-off.
    pub fn new(mode: Mode, setup: Setup<'a>) -> Result<Self, TrackError> {
        Ok(match mode {
            Mode::Radar => Self::Radar(Box::new(Tracker::new(
                mode,
                setup,
                state_layout(mode, setup.config),
            )?)),
            Mode::Loose => Self::Loose(Box::new(Tracker::new(
                mode,
                setup,
                state_layout(mode, setup.config),
            )?)),
            Mode::Tight => Self::Tight(Box::new(Tracker::new(
                mode,
                setup,
                state_layout(mode, setup.config),
            )?)),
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

    /// See [`Tracker::latest_state`].
    pub fn latest_state(&self) -> Option<&TrajectoryRow> {
        each!(self, t => t.latest_state())
    }

    /// See [`Tracker::channel_health`].
    pub fn channel_health(&self) -> Vec<(String, ascent_fusion::ChannelStats)> {
        each!(self, t => t.channel_health())
    }

    /// See [`Tracker::finish`].
    pub fn finish(self) -> Result<TrackOutput, TrackError> {
        each!(self, t => t.finish())
    }
}
