//! Where a run's per-measurement rows go as they are made: a batch of any
//! length is then tracked in bounded memory, its rows written out (the
//! report set's `measurements_<mode>.csv` and `trajectory_<mode>.csv`)
//! instead of held in [`crate::TrackOutput`].

use crate::records::{MeasurementRecord, TrajectoryRow};

/// Takes a run's rows in processing order ([`crate::Tracker::set_sink`]).
/// The first error ends the run's writing; [`crate::Tracker::finish`]
/// returns it ([`crate::TrackError::Rows`]).
///
/// A bank of tables ([`crate::bank`]) chooses the run it reports at the
/// end, so each table's rows must be kept until then: a sink that can
/// [`fork`](RowSink::fork) takes them aside (to a file, say) and
/// [`adopt`](RowSink::adopt)s the chosen table's; one that cannot (the
/// default) leaves them in memory.
pub trait RowSink {
    /// The record of one measurement received.
    fn measurement(&mut self, record: &MeasurementRecord) -> std::io::Result<()>;
    /// The estimate after one measurement epoch (its last update there).
    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()>;

    /// A sink of the same kind for one table of a bank, its rows kept
    /// aside until [`RowSink::adopt`] or [`RowSink::discard`]; `None`: the
    /// bank keeps them in memory.
    fn fork(&mut self) -> std::io::Result<Option<Self>>
    where
        Self: Sized,
    {
        Ok(None)
    }

    /// Takes the rows of `chosen` (one of this sink's forks) as its own.
    fn adopt(&mut self, chosen: Self) -> std::io::Result<()>
    where
        Self: Sized,
    {
        drop(chosen);
        Err(std::io::Error::other("this sink does not fork"))
    }

    /// Throws away a fork's rows.
    fn discard(self) -> std::io::Result<()>
    where
        Self: Sized,
    {
        Ok(())
    }
}
