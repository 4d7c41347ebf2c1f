//! Post-flight smoothing: the RTS smoother over the whole recorded run
//! (`ascent_fusion::Smoother`), read out at the report times, and the
//! scores that compare it with the filter.
//!
//! Each report of the filter uses the data up to its time; the smoothed
//! report at the same time uses the whole flight, so its σ is never
//! larger and equals the filter's at the last step.

use crate::records::DeviationRow;
use crate::report::deviation_row_of;
use crate::swap::TablesInForce;
use crate::TrackError;
use ascent_core::nominal::Nominal;
use ascent_fusion::{History, Smoother};
use hifitime::{Duration, Epoch};
use serde::{Deserialize, Serialize};

/// The smoothed run of one mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Smoothing {
    /// The smoothed deviation at each filtered report time
    /// (`deviations_smoothed_<mode>.csv`).
    pub deviations: Vec<DeviationRow>,
    /// The filtered reports' scores, over the same times.
    pub filtered: ReportScores,
    /// The smoothed reports' scores.
    pub smoothed: ReportScores,
}

/// Accuracy and consistency of a series of deviation reports: the σ they
/// claim and, where they carry a truth, the error they make.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReportScores {
    /// Reports scored.
    pub reports: usize,
    /// RMS over the reports of the position σ (root of the trace), m.
    pub position_sigma_rms_m: f64,
    /// RMS of the velocity σ, m/s.
    pub velocity_sigma_rms_mps: f64,
    /// RMS of |estimate − truth| in position, m (reports with a truth).
    pub position_error_rms_m: Option<f64>,
    /// RMS of |estimate − truth| in velocity, m/s.
    pub velocity_error_rms_mps: Option<f64>,
    /// Mean NEES over the 6 position-velocity axes (6 when consistent).
    pub nees_mean: Option<f64>,
}

impl ReportScores {
    /// The scores of `rows`.
    pub fn of(rows: &[DeviationRow]) -> Self {
        let sq = |a: f64, b: f64, c: f64| a * a + b * b + c * c;
        let errors: Vec<[f64; 6]> = rows.iter().filter_map(error_of).collect();
        let sigma_pos = rows.iter().map(|r| sq(r.sx_m, r.sy_m, r.sz_m));
        let sigma_vel = rows.iter().map(|r| sq(r.svx_mps, r.svy_mps, r.svz_mps));
        Self {
            reports: rows.len(),
            position_sigma_rms_m: mean(sigma_pos).map_or(f64::NAN, f64::sqrt),
            velocity_sigma_rms_mps: mean(sigma_vel).map_or(f64::NAN, f64::sqrt),
            position_error_rms_m: mean(errors.iter().map(|e| sq(e[0], e[1], e[2]))).map(f64::sqrt),
            velocity_error_rms_mps: mean(errors.iter().map(|e| sq(e[3], e[4], e[5])))
                .map(f64::sqrt),
            nees_mean: mean(rows.iter().filter_map(|r| r.nees)),
        }
    }
}

/// The mean of `values`; `None` when there are none.
fn mean(values: impl Iterator<Item = f64>) -> Option<f64> {
    let (sum, n) = values.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| sum / n as f64)
}

/// Estimate − truth on the six NSSK axes; `None` without a full truth.
pub fn error_of(r: &DeviationRow) -> Option<[f64; 6]> {
    Some([
        r.dx_m - r.true_dx_m?,
        r.dy_m - r.true_dy_m?,
        r.dz_m - r.true_dz_m?,
        r.dvx_mps - r.true_dvx_mps?,
        r.dvy_mps - r.true_dvy_mps?,
        r.dvz_mps - r.true_dvz_mps?,
    ])
}

/// Smooths `history` and reads it out at the times of `reports`: at each,
/// the last smoothed step at that epoch (the filter was predicted there to
/// report, so the step exists), against the table in force then. A report
/// time with no step is left out.
pub fn smooth<const N: usize>(
    history: History<N>,
    reports: &[DeviationRow],
    tables: &TablesInForce<'_>,
    truth: Option<&Nominal>,
) -> Result<Smoothing, TrackError> {
    let steps = Smoother::new(history).smooth()?;
    let liftoff = tables.at(f64::NEG_INFINITY).liftoff();
    let epoch_of = |t_s: f64| -> Epoch { liftoff + Duration::from_seconds(t_s) };
    let mut deviations = Vec::with_capacity(reports.len());
    let mut filtered = Vec::with_capacity(reports.len());
    let mut j = 0;
    for report in reports {
        let epoch = epoch_of(report.t_s);
        while steps.get(j + 1).is_some_and(|s| s.epoch <= epoch) {
            j += 1;
        }
        let Some(step) = steps.get(j).filter(|s| s.epoch == epoch) else {
            continue;
        };
        let x = step.x.fixed_rows::<6>(0).into_owned();
        let p = step.p.fixed_view::<6, 6>(0, 0).into_owned();
        let nominal = tables.at(report.t_s);
        deviations.push(deviation_row_of(&x, &p, nominal, truth, report.t_s)?);
        filtered.push(*report);
    }
    Ok(Smoothing {
        filtered: ReportScores::of(&filtered),
        smoothed: ReportScores::of(&deviations),
        deviations,
    })
}
