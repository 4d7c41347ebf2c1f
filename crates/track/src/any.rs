//! A tracker of any mode behind one type: each mode has its own state size,
//! so its filter is a different `Tracker<N>`.

use crate::config::Mode;
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::records::{DeviationRow, MeasurementRecord, TrajectoryRow};
use crate::run::{layout_of, with_state_size};
use crate::setup::Setup;
use crate::tracker::Tracker;
use crate::TrackError;

/// A running tracker of any mode, one variant per state size: radar 9,
/// loose 12, tight 15 (16 with Galileo), each 3 fewer without the
/// acceleration states (`MotionModel::WhiteAcceleration`).
pub enum AnyTracker<'a> {
    /// 6 states: radar without acceleration.
    N6(Box<Tracker<'a, 6>>),
    /// 9 states: radar, or loose without acceleration.
    N9(Box<Tracker<'a, 9>>),
    /// 12 states: loose, or tight without acceleration.
    N12(Box<Tracker<'a, 12>>),
    /// 13 states: tight with Galileo, without acceleration.
    N13(Box<Tracker<'a, 13>>),
    /// 15 states: tight (GPS and GLONASS).
    N15(Box<Tracker<'a, 15>>),
    /// 16 states: tight with Galileo's offset too.
    N16(Box<Tracker<'a, 16>>),
}

macro_rules! each {
    ($self:expr, $t:ident => $e:expr) => {
        match $self {
            AnyTracker::N6($t) => $e,
            AnyTracker::N9($t) => $e,
            AnyTracker::N12($t) => $e,
            AnyTracker::N13($t) => $e,
            AnyTracker::N15($t) => $e,
            AnyTracker::N16($t) => $e,
        }
    };
}

/// The variant of a tracker of `N` states.
trait Wrap<'a> {
    fn wrap(self) -> AnyTracker<'a>;
}

macro_rules! wrap {
    ($($n:literal => $v:ident),*) => {
        $(impl<'a> Wrap<'a> for Tracker<'a, $n> {
            fn wrap(self) -> AnyTracker<'a> {
                AnyTracker::$v(Box::new(self))
            }
        })*
    };
}
wrap!(6 => N6, 9 => N9, 12 => N12, 13 => N13, 15 => N15, 16 => N16);

impl<'a> AnyTracker<'a> {
    /// A tracker for `mode` at lift-off.
    pub fn new(mode: Mode, setup: Setup<'a>) -> Result<Self, TrackError> {
        let layout = layout_of(mode, &setup);
        with_state_size!(layout.dim(), N => Ok(Tracker::<N>::new(mode, setup, layout)?.wrap()))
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

    /// See [`Tracker::push_counted`].
    pub fn push_counted(&mut self, m: &Measurement) -> Option<crate::records::DispositionKind> {
        each!(self, t => t.push_counted(m))
    }

    /// See [`Tracker::screen_epoch`].
    pub fn screen_epoch<T: std::borrow::Borrow<Measurement>>(&mut self, group: &[T]) {
        each!(self, t => t.screen_epoch(group))
    }

    /// See [`Tracker::set_sink`].
    pub fn set_sink(&mut self, sink: &'a mut (dyn crate::RowSink + Send)) {
        each!(self, t => t.set_sink(sink))
    }

    /// See [`Tracker::rows_failed`].
    pub fn rows_failed(&self) -> bool {
        each!(self, t => t.rows_failed())
    }

    /// See [`Tracker::finish`].
    pub fn finish(self) -> Result<TrackOutput, TrackError> {
        each!(self, t => t.finish())
    }
}
