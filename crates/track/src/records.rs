//! What the pipeline puts out: the rows of the report set (CONTRACT, "The
//! report set"), one type per file, with the contract's column names.

use ascent_orbit::FirstOrbit;
use serde::{Deserialize, Serialize};

/// One row of `deviations_<mode>.csv`: the deviation estimate − nominal in
/// NSSK with its 1σ, every report interval of flight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DeviationRow {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// Deviation along NSSK X (aiming line), m.
    pub dx_m: f64,
    /// Deviation along NSSK Y (height), m.
    pub dy_m: f64,
    /// Deviation along NSSK Z (out of plane), m.
    pub dz_m: f64,
    /// 1σ of `dx_m`, m.
    pub sx_m: f64,
    /// 1σ of `dy_m`, m.
    pub sy_m: f64,
    /// 1σ of `dz_m`, m.
    pub sz_m: f64,
    /// Velocity deviation along NSSK X, m/s.
    pub dvx_mps: f64,
    /// Velocity deviation along NSSK Y, m/s.
    pub dvy_mps: f64,
    /// Velocity deviation along NSSK Z, m/s.
    pub dvz_mps: f64,
    /// 1σ of `dvx_mps`, m/s (an addition to the contract's columns).
    pub svx_mps: f64,
    /// 1σ of `dvy_mps`, m/s.
    pub svy_mps: f64,
    /// 1σ of `dvz_mps`, m/s.
    pub svz_mps: f64,
    /// True deviation along NSSK X, m (simulation only).
    pub true_dx_m: Option<f64>,
    /// True deviation along NSSK Y, m (simulation only).
    pub true_dy_m: Option<f64>,
    /// True deviation along NSSK Z, m (simulation only).
    pub true_dz_m: Option<f64>,
    /// True velocity deviation along NSSK X, m/s (simulation only).
    pub true_dvx_mps: Option<f64>,
    /// True velocity deviation along NSSK Y, m/s (simulation only).
    pub true_dvy_mps: Option<f64>,
    /// True velocity deviation along NSSK Z, m/s (simulation only).
    pub true_dvz_mps: Option<f64>,
    /// NEES of the position-velocity error with the filter's full 6×6
    /// covariance (simulation only; χ² with 6 degrees of freedom when the
    /// filter is consistent).
    pub nees: Option<f64>,
    /// √ of the posterior Cramér–Rao bound per NSSK axis, (x, y, z) m and
    /// (vx, vy, vz) m/s, where it is computed (`[filter] posterior_bound`
    /// with a truth; docs/fusion.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bound_sigma: Option<[f64; 6]>,
}

impl DeviationRow {
    /// (estimate − truth)/σ on each NSSK axis, position then velocity;
    /// `None` without a full truth.
    pub fn error_over_sigma(&self) -> Option<[f64; 6]> {
        let axes = [
            (self.dx_m, self.true_dx_m?, self.sx_m),
            (self.dy_m, self.true_dy_m?, self.sy_m),
            (self.dz_m, self.true_dz_m?, self.sz_m),
            (self.dvx_mps, self.true_dvx_mps?, self.svx_mps),
            (self.dvy_mps, self.true_dvy_mps?, self.svy_mps),
            (self.dvz_mps, self.true_dvz_mps?, self.svz_mps),
        ];
        Some(axes.map(|(est, truth, s)| (est - truth) / s))
    }

    /// Whether the true position deviation lies within `k` σ of the
    /// estimate on every NSSK axis; `None` without a truth.
    pub fn truth_within_sigmas(&self, k: f64) -> Option<bool> {
        let axes = [
            (self.dx_m, self.true_dx_m?, self.sx_m),
            (self.dy_m, self.true_dy_m?, self.sy_m),
            (self.dz_m, self.true_dz_m?, self.sz_m),
        ];
        Some(
            axes.iter()
                .all(|(est, truth, s)| (est - truth).abs() <= k * s),
        )
    }
}

/// One row of `trajectory_<mode>.csv`: the ECEF estimate after a
/// measurement epoch.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryRow {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// ECEF X, m.
    pub x_m: f64,
    /// ECEF Y, m.
    pub y_m: f64,
    /// ECEF Z, m.
    pub z_m: f64,
    /// ECEF velocity X, m/s.
    pub vx_mps: f64,
    /// ECEF velocity Y, m/s.
    pub vy_mps: f64,
    /// ECEF velocity Z, m/s.
    pub vz_mps: f64,
    /// √trace of the position covariance, m.
    pub sigma_pos_m: f64,
    /// √trace of the velocity covariance, m/s.
    pub sigma_vel_mps: f64,
    /// Probability of the manoeuvring mode of the multiple-model bank
    /// (0 without a bank).
    pub p_manoeuvre: f64,
    /// Probability of the bank's quiet chain, the hypothesis that this
    /// stage flies with the model as set (0 without one).
    pub p_quiet: f64,
    /// Covariance of (x, y, z, vx, vy, vz), ECEF, m² … m²/s² (for the OEM;
    /// not in the CSV).
    #[serde(skip)]
    pub covariance_ecef: [[f64; 6]; 6],
    /// The receiver clock estimate, when the state has one (tight mode;
    /// written as `clock_<mode>.csv`).
    #[serde(skip)]
    pub clock: Option<ClockEstimate>,
}

/// A receiver clock estimate: bias c·δt (m), drift c·δṫ (m/s) and the
/// GLONASS−GPS and Galileo−GPS offsets (m) when carried, each with its 1σ.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ClockEstimate {
    /// Clock bias and its σ, m.
    pub bias_m: (f64, f64),
    /// Clock drift and its σ, m/s.
    pub drift_mps: (f64, f64),
    /// GLONASS−GPS time offset and its σ, m (GLONASS in use only).
    pub glonass_offset_m: Option<(f64, f64)>,
    /// Galileo−GPS time offset and its σ, m (Galileo in use only).
    pub galileo_offset_m: Option<(f64, f64)>,
}

/// How a measurement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DispositionKind {
    /// Used in the filter.
    Used,
    /// Rejected before estimation (paper section 6, stage 1).
    RejectedStage1,
    /// Rejected by the innovation test (stage 2) or the filter.
    RejectedStage2,
}

impl DispositionKind {
    /// The contract's word for it.
    pub fn as_str(&self) -> &'static str {
        match self {
            Self::Used => "used",
            Self::RejectedStage1 => "rejected_stage1",
            Self::RejectedStage2 => "rejected_stage2",
        }
    }
}

/// One row of `measurements_<mode>.csv`: every measurement received.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasurementRecord {
    /// Time tag, s from lift-off.
    pub t_s: f64,
    /// Channel name, e.g. `radar:Baikonur`, `pr:G05`, `pvt`.
    pub channel: String,
    /// Kind: `radar`, `pseudorange`, `pseudorange_rate`, `pvt`.
    pub kind: String,
    /// Used or rejected, and at which stage.
    pub disposition: DispositionKind,
    /// Reason code when rejected (empty when used): one stable vocabulary
    /// for stage 1 (`docs/radar.md`) and stage 2 (`RejectReason::code`).
    pub reason: String,
    /// The values concerned, in words (empty when used), e.g.
    /// `row 0: |ν|/σ = 4.21 beyond the gate's 3`.
    pub detail: String,
    /// Where it came from: `file:line`, `stream:line` or `sim`.
    pub origin: String,
    /// Innovations of the components used (measurement minus prediction).
    pub innovation: Vec<f64>,
    /// √V_qq of each innovation component.
    pub innovation_sigma: Vec<f64>,
    /// Normalised innovation squared νᵀV⁻¹ν (stage-2 tested only).
    pub nis: Option<f64>,
    /// Whether the simulator injected a gross error here (simulation only).
    pub gross: Option<bool>,
    /// The lock-out guard's rule, when it fired at this measurement (P was
    /// inflated and the measurement gated again).
    pub recovery: Option<ascent_fusion::RecoveryRule>,
}

/// The state at the orbit epoch (just after cutoff) and its accuracy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CutoffSummary {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// |estimate − truth| of position, m (null without a truth).
    pub position_error_m: Option<f64>,
    /// |estimate − truth| of velocity, m/s.
    pub velocity_error_mps: Option<f64>,
    /// √trace of the position covariance, m.
    pub position_sigma_m: f64,
    /// √trace of the velocity covariance, m/s.
    pub velocity_sigma_mps: f64,
    /// √trace of the position block of the posterior Cramér–Rao bound, m,
    /// where it is computed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub position_bound_m: Option<f64>,
    /// √trace of its velocity block, m/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub velocity_bound_mps: Option<f64>,
    /// The estimate itself, for the OPM product (`cutoff_<mode>.opm`).
    #[serde(default)]
    pub state: Option<CutoffState>,
}

/// The estimated state at the orbit epoch, Earth-fixed (ECEF, WGS-84),
/// and its covariance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CutoffState {
    /// The epoch as TAI seconds past J1900 (hifitime's `to_tai_seconds`).
    pub epoch_tai_s: f64,
    /// Position, m.
    pub r_ecef_m: [f64; 3],
    /// Velocity, m/s.
    pub v_ecef_mps: [f64; 3],
    /// Covariance of (x, y, z, vx, vy, vz): m², m²/s, m²/s², row-major.
    pub covariance: [[f64; 6]; 6],
}

/// The first orbit, estimated and (where known) reference, their
/// difference and the estimate's 1σ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct OrbitSummary {
    /// From the estimated state.
    pub estimated: FirstOrbit,
    /// From the reference (truth in simulation), if any.
    pub reference: Option<FirstOrbit>,
    /// Estimated − reference.
    pub error: Option<FirstOrbit>,
    /// 1σ propagated from the filter covariance.
    pub sigma: FirstOrbit,
}

/// Counts of `summary.json`'s `measurements`.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct MeasurementCounts {
    /// Every measurement received.
    pub received: usize,
    /// Used in the filter.
    pub used: usize,
    /// Rejected at stage 1.
    pub rejected_stage1: usize,
    /// Rejected at stage 2.
    pub rejected_stage2: usize,
    /// Gross errors injected (simulation only; 0 otherwise).
    pub gross_injected: usize,
    /// Injected gross errors that were rejected.
    pub gross_rejected: usize,
    /// Good measurements rejected.
    pub good_rejected: usize,
    /// Measurements the filter refused because a covariance was not
    /// positive definite (a `*_not_spd` reason): the run's result is then
    /// meaningless ([`crate::TrackOutput::problems`]).
    #[serde(default)]
    pub covariance_not_spd: usize,
}

impl MeasurementCounts {
    /// Counts over a set of records.
    pub fn of(records: &[MeasurementRecord]) -> Self {
        let mut c = Self::default();
        for r in records {
            c.add(r);
        }
        c
    }

    /// Counts one more record.
    pub fn add(&mut self, r: &MeasurementRecord) {
        self.add_kind(r.disposition, r.gross);
        self.add_reason(&r.reason);
    }

    /// Counts a rejection's reason code where a count is kept for it.
    pub fn add_reason(&mut self, reason: &str) {
        self.covariance_not_spd += reason.ends_with("_not_spd") as usize;
    }

    /// Counts one measurement by its disposition and, in simulation,
    /// whether a fault was injected into it.
    pub fn add_kind(&mut self, disposition: DispositionKind, gross: Option<bool>) {
        self.received += 1;
        match disposition {
            DispositionKind::Used => self.used += 1,
            DispositionKind::RejectedStage1 => self.rejected_stage1 += 1,
            DispositionKind::RejectedStage2 => self.rejected_stage2 += 1,
        }
        let rejected = disposition != DispositionKind::Used;
        match gross {
            Some(true) => {
                self.gross_injected += 1;
                self.gross_rejected += rejected as usize;
            }
            Some(false) => self.good_rejected += rejected as usize,
            None => {}
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn truth_within_sigmas_checks_every_axis_and_needs_a_truth() {
        let row = DeviationRow {
            t_s: 10.0,
            dx_m: 100.0,
            dy_m: -50.0,
            dz_m: 0.0,
            sx_m: 10.0,
            sy_m: 5.0,
            sz_m: 1.0,
            dvx_mps: 0.0,
            dvy_mps: 0.0,
            dvz_mps: 0.0,
            svx_mps: 1.0,
            svy_mps: 1.0,
            svz_mps: 1.0,
            true_dx_m: Some(129.0),
            true_dy_m: Some(-50.0),
            true_dz_m: Some(2.9),
            true_dvx_mps: None,
            true_dvy_mps: None,
            true_dvz_mps: None,
            nees: None,
            bound_sigma: None,
        };
        assert_eq!(row.truth_within_sigmas(3.0), Some(true));
        // x is 2.9 σ off: inside 3 σ, outside 2 σ.
        assert_eq!(row.truth_within_sigmas(2.0), Some(false));
        let far_z = DeviationRow {
            true_dz_m: Some(3.1),
            ..row
        };
        assert_eq!(far_z.truth_within_sigmas(3.0), Some(false));
        let no_truth = DeviationRow {
            true_dy_m: None,
            ..row
        };
        assert_eq!(no_truth.truth_within_sigmas(3.0), None);
    }
}
