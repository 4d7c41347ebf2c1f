//! Contingency tables: the nominal swapped in flight (the paper: "for
//! possible emergencies the reference tables can be replaced").
//!
//! At the swap the estimate is carried, not restarted: the deviation is
//! re-expressed against the new table (`Filter::swap_nominal`: x += old(t)
//! − new(t) for position, velocity and acceleration, P unchanged), so the
//! absolute state the filter believes in does not move. The tables'
//! accelerations at that instant may differ by what the contingency
//! changed (an engine lost a moment ago, which the estimate has not yet
//! seen): that difference Δa enters the acceleration's covariance as
//! Δa Δaᵀ, so either the estimate's acceleration or the new table's lies
//! within 1σ and the measurements choose.

use crate::tuning::Tuning;
use ascent_core::nominal::Nominal;
use ascent_fusion::Filter;
use hifitime::Duration;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use thiserror::Error;

/// A table to take over at a time of flight.
#[derive(Debug, Clone, Copy)]
pub struct NominalSwap<'a> {
    /// When it takes over, s from lift-off.
    pub t_s: f64,
    /// The contingency table.
    pub nominal: &'a Nominal,
    /// Its name in the reports (e.g. the file it came from).
    pub name: &'a str,
}

/// What a swap did: `summary.json` `modes.<mode>.swaps`, the stream's
/// `swap` record and the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SwapRecord {
    /// When, s from lift-off.
    pub t_s: f64,
    /// The table taken over.
    pub table: String,
    /// Whether it was taken (else `reason` says why not, and the table in
    /// force stays).
    pub applied: bool,
    /// Why it was not taken (empty when it was).
    pub reason: String,
    /// |new − old| of the tables' positions at `t_s`, m.
    pub table_offset_pos_m: f64,
    /// |new − old| of their velocities, m/s.
    pub table_offset_vel_mps: f64,
    /// |new − old| of their accelerations, m/s² (what entered the
    /// acceleration's covariance).
    pub table_offset_acc_mps2: f64,
}

/// Why a swap cannot be scheduled.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SwapError {
    /// The swap time is not a finite number.
    #[error("swap to {table}: time {t_s} s is not finite")]
    NotFinite {
        /// The table.
        table: String,
        /// The time given.
        t_s: f64,
    },
    /// The tables' launch sites, azimuths or lift-off epochs differ: the
    /// deviation could not be carried from one launch frame to the other.
    #[error("swap to {table}: its launch site, azimuth or lift-off differs from the nominal's")]
    LaunchFrame {
        /// The table.
        table: String,
    },
    /// The swap time lies outside a table.
    #[error(
        "swap to {table} at {t_s:.3} s: outside the span {first_s:.3}–{last_s:.3} s of {which}"
    )]
    Outside {
        /// The table.
        table: String,
        /// The swap time, s.
        t_s: f64,
        /// The table whose span it misses: `the nominal` or `the new table`.
        which: &'static str,
        /// That table's first time, s.
        first_s: f64,
        /// Its last time, s.
        last_s: f64,
    },
    /// The session tracks a bank of tables, which chooses the table itself.
    #[error("swap to {table}: this session's bank of tables chooses the table itself")]
    Bank {
        /// The table.
        table: String,
    },
    /// The filter has already passed the swap time.
    #[error("swap to {table} at {t_s:.3} s: the filter is already at {filter_t_s:.3} s")]
    Late {
        /// The table.
        table: String,
        /// The swap time, s.
        t_s: f64,
        /// The filter's time, s.
        filter_t_s: f64,
    },
}

/// Checks that `swap` can take over from `current` (the table that will
/// be in force at its time): same launch frame and lift-off, both tables
/// covering the swap time.
pub fn check_swap(current: &Nominal, swap: &NominalSwap<'_>) -> Result<(), SwapError> {
    let table = swap.name.to_string();
    if !swap.t_s.is_finite() {
        return Err(SwapError::NotFinite {
            table,
            t_s: swap.t_s,
        });
    }
    let (a, b) = (current.site(), swap.nominal.site());
    if a.geodetic != b.geodetic || a.azimuth_rad != b.azimuth_rad || a.liftoff != b.liftoff {
        return Err(SwapError::LaunchFrame { table });
    }
    for (which, n) in [("the nominal", current), ("the new table", swap.nominal)] {
        let (first_s, last_s) = n.span_s();
        if !(first_s..=last_s).contains(&swap.t_s) {
            return Err(SwapError::Outside {
                table,
                t_s: swap.t_s,
                which,
                first_s,
                last_s,
            });
        }
    }
    Ok(())
}

/// new − old of two tables at `t_s` (SSK): position, velocity and
/// acceleration.
pub fn table_offset(
    old: &Nominal,
    new: &Nominal,
    t_s: f64,
) -> Result<[Vector3<f64>; 3], ascent_core::nominal::OutsideNominal> {
    let (r0, v0, a0) = old.state_ssk(t_s)?;
    let (r1, v1, a1) = new.state_ssk(t_s)?;
    Ok([r1 - r0, v1 - v0, a1 - a0])
}

/// Carries `filter` from table `old` to `new` at `t_s`: predicted there on
/// the old table, the deviation re-expressed against the new one, the
/// acceleration covariance widened by Δa Δaᵀ, and the schedule rebuilt
/// from the new table (its events up to `t_s` passed). Returns the
/// tables' offset (new − old: position, velocity, acceleration, SSK);
/// on an error the filter is as far as it got and the reason is said.
pub(crate) fn carry_across<const N: usize>(
    filter: &mut Filter<N>,
    tuning: &mut Tuning,
    old: &Nominal,
    new: &Nominal,
    t_s: f64,
) -> Result<[Vector3<f64>; 3], String> {
    if old.liftoff() + Duration::from_seconds(t_s) > filter.epoch() {
        tuning
            .predict(filter, old, t_s)
            .map_err(|e| e.to_string())?;
    }
    let offset = table_offset(old, new, t_s).map_err(|e| e.to_string())?;
    filter.swap_nominal(old, new).map_err(|e| e.to_string())?;
    if let Some(acc) = filter.layout().acc() {
        let da = offset[2];
        let mut p = *filter.covariance();
        let mut block = p.fixed_view_mut::<3, 3>(acc, acc);
        block += da * da.transpose();
        // Widening a positive definite P by a rank-one term keeps it so.
        let _ = filter.widen(p);
    }
    *tuning = tuning.swapped(new, t_s);
    Ok(offset)
}

/// The tables in force over a run: the first from lift-off, each swap's
/// from its time on (a report at the swap's time is the new table's).
#[derive(Debug, Clone)]
pub struct TablesInForce<'a> {
    first: &'a Nominal,
    /// (from, table) of each swap taken, in time order.
    later: Vec<(f64, &'a Nominal)>,
}

impl<'a> TablesInForce<'a> {
    /// A run on one table.
    pub fn new(first: &'a Nominal) -> Self {
        Self {
            first,
            later: Vec::new(),
        }
    }

    /// `table` in force from `t_s` on.
    pub fn push(&mut self, t_s: f64, table: &'a Nominal) {
        self.later.push((t_s, table));
    }

    /// The table in force at `t_s`.
    pub fn at(&self, t_s: f64) -> &'a Nominal {
        let from = self.later.iter().rev().find(|(from, _)| *from <= t_s);
        from.map_or(self.first, |(_, table)| table)
    }
}
