//! What a stream session tracks with: one tracker, or a bank of tables
//! whose table in use gives the reports.

use crate::any::AnyTracker;
use crate::bank::{BankConfig, TableSwitch, TrackerBank};
use crate::config::Mode;
use crate::impact::ImpactRow;
use crate::input::Measurement;
use crate::output::TrackOutput;
use crate::records::{DeviationRow, MeasurementRecord, TrajectoryRow};
use crate::setup::Setup;
use crate::swap::{NominalSwap, SwapError, SwapRecord};
use crate::TrackError;
use ascent_core::nominal::Nominal;
use hifitime::Epoch;

/// One tracker, or a bank of them.
pub(crate) enum Engine<'a> {
    One(Box<AnyTracker<'a>>),
    Bank(Box<TrackerBank<'a>>),
}

impl<'a> Engine<'a> {
    pub(crate) fn one(mode: Mode, setup: Setup<'a>) -> Result<Self, TrackError> {
        Ok(Self::One(Box::new(AnyTracker::new(mode, setup)?)))
    }

    pub(crate) fn bank(
        mode: Mode,
        setup: Setup<'a>,
        tables: &[(&str, &'a Nominal)],
    ) -> Result<Self, TrackError> {
        let bank = TrackerBank::new(mode, setup, tables, BankConfig::default())?;
        Ok(Self::Bank(Box::new(bank)))
    }

    /// The tracker whose reports the session sends.
    fn reporting(&self) -> Option<&AnyTracker<'a>> {
        match self {
            Self::One(t) => Some(t),
            Self::Bank(b) => b.in_use(),
        }
    }

    pub(crate) fn push(&mut self, m: &Measurement) -> Option<MeasurementRecord> {
        match self {
            Self::One(t) => t.push(m),
            Self::Bank(b) => b.push(m),
        }
    }

    pub(crate) fn screen_epoch<T: std::borrow::Borrow<Measurement>>(&mut self, group: &[T]) {
        match self {
            Self::One(t) => t.screen_epoch(group),
            Self::Bank(b) => b.screen_epoch(group),
        }
    }

    pub(crate) fn in_window(&self, epoch: Epoch) -> bool {
        self.reporting().is_some_and(|t| t.in_window(epoch))
    }

    pub(crate) fn deviations(&self) -> &[DeviationRow] {
        self.reporting().map_or(&[], AnyTracker::deviations)
    }

    pub(crate) fn impacts(&self) -> &[ImpactRow] {
        self.reporting().map_or(&[], AnyTracker::impacts)
    }

    pub(crate) fn latest_state(&self) -> Option<&TrajectoryRow> {
        self.reporting().and_then(AnyTracker::latest_state)
    }

    pub(crate) fn channel_health(&self) -> Vec<(String, ascent_fusion::ChannelStats)> {
        self.reporting()
            .map(AnyTracker::channel_health)
            .unwrap_or_default()
    }

    /// A manual swap; a bank chooses its table itself and refuses one.
    pub(crate) fn schedule_swap(&mut self, swap: NominalSwap<'a>) -> Result<(), SwapError> {
        match self {
            Self::One(t) => t.schedule_swap(swap),
            Self::Bank(_) => Err(SwapError::Bank {
                table: swap.name.to_string(),
            }),
        }
    }

    pub(crate) fn swaps(&self) -> &[SwapRecord] {
        self.reporting().map_or(&[], AnyTracker::swaps)
    }

    /// The bank's switches so far (none for one tracker).
    pub(crate) fn switches(&self) -> &[TableSwitch] {
        match self {
            Self::One(_) => &[],
            Self::Bank(b) => b.switches(),
        }
    }

    pub(crate) fn finish(self) -> Result<TrackOutput, TrackError> {
        match self {
            Self::One(t) => t.finish(),
            Self::Bank(b) => b.finish()?.into_chosen().ok_or(TrackError::EmptyBank),
        }
    }
}
