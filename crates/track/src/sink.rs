//! Where a run's per-measurement rows go as they are made: a batch of any
//! length is then tracked in bounded memory, its rows written out (the
//! report set's `measurements_<mode>.csv` and `trajectory_<mode>.csv`)
//! instead of held in [`crate::TrackOutput`].

use crate::records::{MeasurementRecord, TrajectoryRow};

/// Takes a run's rows in processing order ([`crate::Tracker::set_sink`]).
/// The first error ends the run's writing; [`crate::Tracker::finish`]
/// returns it ([`crate::TrackError::Rows`]).
pub trait RowSink {
    /// The record of one measurement received.
    fn measurement(&mut self, record: &MeasurementRecord) -> std::io::Result<()>;
    /// The estimate after one measurement epoch (its last update there).
    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()>;
}
