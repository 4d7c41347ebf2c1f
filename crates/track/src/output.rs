//! The result of tracking one flight in one mode.

use crate::config::Mode;
use crate::records::{
    CutoffSummary, DeviationRow, MeasurementCounts, MeasurementRecord, OrbitSummary, TrajectoryRow,
};
use serde::{Deserialize, Serialize};

/// Filter consistency over the run.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Consistency {
    /// Mean NEES of the position-velocity deviation at the report times
    /// (simulation only; 6 degrees of freedom).
    pub nees_mean: Option<f64>,
    /// Mean NIS per degree of freedom over used measurements.
    pub nis_mean: Option<f64>,
    /// Share of the reports with the error beyond 3σ on any NSSK axis
    /// (position or velocity; with a truth).
    #[serde(default)]
    pub beyond_3sigma_share: Option<f64>,
    /// Mean (error/σ)² per NSSK axis over the reports, x, y, z, vx, vy,
    /// vz (1 each when consistent; with a truth).
    #[serde(default)]
    pub axis_z2_mean: Option<[f64; 6]>,
}

/// Wall-clock cost of the run (not part of any test).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Timing {
    /// Seconds spent processing.
    pub process_s: f64,
    /// Measurements processed per second.
    pub measurements_per_s: f64,
}

/// Everything one mode's run produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackOutput {
    /// The mode.
    pub mode: Mode,
    /// Deviation every report interval (`deviations_<mode>.csv`).
    pub deviations: Vec<DeviationRow>,
    /// ECEF estimate after each measurement epoch (`trajectory_<mode>.csv`).
    pub trajectory: Vec<TrajectoryRow>,
    /// Every measurement and its disposition (`measurements_<mode>.csv`).
    pub measurements: Vec<MeasurementRecord>,
    /// Counts over `measurements`.
    pub counts: MeasurementCounts,
    /// State accuracy at the orbit epoch.
    pub cutoff: CutoffSummary,
    /// The first orbit; `None` if the estimated state is not a closed orbit.
    pub orbit: Option<OrbitSummary>,
    /// NEES and NIS.
    pub consistency: Consistency,
    /// Lock-out guard recoveries, in order.
    pub recoveries: Vec<GuardRecovery>,
    /// Processing cost.
    pub timing: Timing,
}

/// One firing of the lock-out guard ([`ascent_fusion::guard`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GuardRecovery {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// The rule that fired.
    pub rule: ascent_fusion::RecoveryRule,
    /// The channel whose rejected measurement tripped it.
    pub channel: String,
}
