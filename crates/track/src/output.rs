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
    /// Where the posterior Cramér–Rao bound was computed: the measurements
    /// it could not take at the truth (their channel could not form them
    /// there), left out of it. A bound that failed outright ends, and its
    /// rows from then on are empty.
    #[serde(default)]
    pub bound_skipped: Option<usize>,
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
    /// The instantaneous impact point of each report (`impact_<mode>.csv`;
    /// empty when the set-up computes none).
    #[serde(default)]
    pub impacts: Vec<crate::impact::ImpactRow>,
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
    /// Lock-out guard recoveries, in order (the first
    /// `ascent_fusion::guard::MAX_RECOVERY_EVENTS`).
    pub recoveries: Vec<GuardRecovery>,
    /// Recoveries past those, counted only.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub recoveries_dropped: u64,
    /// NIS of the used measurements per channel group (a radar station,
    /// or one GNSS observable over every satellite), in name order.
    #[serde(default)]
    pub channel_nis: Vec<ChannelNis>,
    /// The RTS-smoothed run, when the set-up asked for it
    /// ([`crate::Setup::with_smoothing`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothed: Option<crate::smoothing::Smoothing>,
    /// Why the run asked for smoothing was not smoothed (its history
    /// outgrew `ascent_fusion::history::MAX_HISTORY_BYTES`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub smoothing_skipped: Option<String>,
    /// Contingency tables taken over in flight (or refused), in order.
    #[serde(default)]
    pub swaps: Vec<crate::swap::SwapRecord>,
    /// With a bank of tables: their probabilities and switches (this run
    /// is the table in use at the end, [`crate::bank`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bank: Option<crate::bank::BankRecord>,
    /// Processing cost.
    pub timing: Timing,
}

/// The NIS sum of one channel group over a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ChannelNis {
    /// `radar:<station>`, `pvt`, `pr` (pseudoranges) or `prr` (rates).
    pub group: String,
    /// Used measurements.
    pub used: u64,
    /// Sum of their NIS νᵀV⁻¹ν.
    pub nis_sum: f64,
    /// Sum of their dimensions (the NIS sum's expectation).
    pub dof: u64,
}

impl ChannelNis {
    /// The group of a filter channel: a radar station keeps its name, a
    /// GNSS channel `pr:G05` belongs to `pr`.
    pub fn group_of(channel: &str) -> &str {
        if channel.starts_with("radar:") {
            return channel;
        }
        channel.split(':').next().unwrap_or(channel)
    }

    /// Groups per-channel statistics, in group-name order.
    pub fn of<'a>(
        channels: impl IntoIterator<Item = (&'a str, &'a ascent_fusion::ChannelStats)>,
    ) -> Vec<Self> {
        let mut groups: std::collections::BTreeMap<&str, Self> = Default::default();
        for (name, st) in channels {
            let group = Self::group_of(name);
            let g = groups.entry(group).or_insert_with(|| Self {
                group: group.to_string(),
                used: 0,
                nis_sum: 0.0,
                dof: 0,
            });
            g.used += st.used;
            g.nis_sum += st.nis_sum;
            g.dof += st.nis_dof;
        }
        groups.into_values().filter(|g| g.dof > 0).collect()
    }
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

/// Position σ at cutoff beyond which the run has lost the vehicle, m.
/// Radar alone ends near 0.1–0.2 km (docs/fusion.md); a thousand times
/// that is no estimate of a launch vehicle's position.
pub const LOST_SIGMA_M: f64 = 1e5;

fn is_zero(n: &u64) -> bool {
    *n == 0
}

impl TrackOutput {
    /// Why the run's result is meaningless, in words; empty when it is a
    /// result. A run that used nothing, lost the vehicle, or whose
    /// covariance stopped being positive definite has finished, but says
    /// nothing about the flight.
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let n = &self.counts;
        if n.used == 0 {
            out.push(format!(
                "no measurement was used ({} received, {} rejected at stage 1, {} at stage 2)",
                n.received, n.rejected_stage1, n.rejected_stage2
            ));
        }
        let sigma_m = self.cutoff.position_sigma_m;
        if sigma_m.is_nan() || sigma_m > LOST_SIGMA_M {
            out.push(format!(
                "the filter lost the vehicle: position σ {sigma_m:.3e} m at {:.1} s (limit {LOST_SIGMA_M:.0e} m)",
                self.cutoff.t_s
            ));
        }
        // A GNSS mode none of whose GNSS data were used is radar alone
        // under its name (a navigation file of another year had rejected
        // all 16,800 of a tight run's, and it exited 0).
        let gnss_groups: &[&str] = match self.mode {
            Mode::Radar => &[],
            Mode::Loose => &["pvt"],
            Mode::Tight => &["pr", "prr"],
        };
        let gnss_used: u64 = (self.channel_nis.iter())
            .filter(|c| gnss_groups.contains(&c.group.as_str()))
            .map(|c| c.used)
            .sum();
        if !gnss_groups.is_empty() && gnss_used == 0 && n.used > 0 {
            out.push(format!(
                "no receiver measurement was used in mode {} (only radar)",
                self.mode.as_str()
            ));
        }
        // Counted as they came: the records may have gone to a sink.
        let not_spd = n.covariance_not_spd;
        if not_spd > 0 {
            out.push(format!(
                "{not_spd} measurements met a covariance that is not positive definite"
            ));
        }
        out
    }
}
