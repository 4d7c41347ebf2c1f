//! `summary.json`, with exactly the contract's key structure.
//!
//! Every key path is always present: a value that needs a truth or a
//! reference, or that is not a finite number, is `null`.

use crate::ReportSet;
use ascent_orbit::FirstOrbit;
use ascent_track::impact::ImpactRow;
use ascent_track::smoothing::ReportScores;
use ascent_track::TrackOutput;
use serde_json::{json, Map, Value};

/// A number, or `null` when absent or not finite.
fn num(x: Option<f64>) -> Value {
    match x {
        Some(x) if x.is_finite() => json!(x),
        _ => Value::Null,
    }
}

/// The contract's orbit keys (plus `period_osc_min`), `null` throughout
/// when there is no such orbit.
fn orbit(o: Option<&FirstOrbit>) -> Value {
    json!({
        "hmin_km": num(o.map(|o| o.hmin_km)),
        "hmax_km": num(o.map(|o| o.hmax_km)),
        "period_min": num(o.map(|o| o.period_min)),
        "period_osc_min": num(o.map(|o| o.period_osc_min)),
        "incl_deg": num(o.map(|o| o.incl_deg)),
    })
}

/// The impact points in brief: the last report's before orbit, and the
/// RMS distance to the true ones; `null` when the run computed none.
fn impact(rows: &[ImpactRow]) -> Value {
    let Some(last) = rows.iter().rev().find(|r| r.lat_deg.is_some()) else {
        return Value::Null;
    };
    json!({
        "last_t_s": last.t_s,
        "lat_deg": num(last.lat_deg),
        "lon_deg": num(last.lon_deg),
        "sigma_major_m": num(last.sigma_major_m),
        "sigma_minor_m": num(last.sigma_minor_m),
        "miss_rms_m": num(miss_rms_m(rows)),
    })
}

/// RMS over the reports of the distance between the estimated and the
/// true impact points, m; `None` without a truth.
pub(crate) fn miss_rms_m(rows: &[ImpactRow]) -> Option<f64> {
    let misses: Vec<f64> = rows.iter().filter_map(|r| r.miss_m).collect();
    (!misses.is_empty())
        .then(|| (misses.iter().map(|x| x * x).sum::<f64>() / misses.len() as f64).sqrt())
}

/// The scores of a series of reports (filtered or smoothed).
fn scores(s: &ReportScores) -> Value {
    json!({
        "reports": s.reports,
        "position_error_rms_m": num(s.position_error_rms_m),
        "velocity_error_rms_mps": num(s.velocity_error_rms_mps),
        "position_sigma_rms_m": num(Some(s.position_sigma_rms_m)),
        "velocity_sigma_rms_mps": num(Some(s.velocity_sigma_rms_mps)),
        "nees_mean": num(s.nees_mean),
    })
}

/// One mode's object under `modes`.
fn mode(out: &TrackOutput) -> Value {
    let c = &out.cutoff;
    let o = out.orbit.as_ref();
    let n = &out.counts;
    json!({
        "cutoff": {
            "t_s": num(Some(c.t_s)),
            "position_error_m": num(c.position_error_m),
            "velocity_error_mps": num(c.velocity_error_mps),
            "position_sigma_m": num(Some(c.position_sigma_m)),
            "velocity_sigma_mps": num(Some(c.velocity_sigma_mps)),
            "position_bound_m": num(c.position_bound_m),
            "velocity_bound_mps": num(c.velocity_bound_mps),
        },
        "orbit": {
            "estimated": orbit(o.map(|o| &o.estimated)),
            "reference": orbit(o.and_then(|o| o.reference.as_ref())),
            "error": orbit(o.and_then(|o| o.error.as_ref())),
            "sigma": orbit(o.map(|o| &o.sigma)),
        },
        "measurements": {
            "received": n.received,
            "used": n.used,
            "rejected_stage1": n.rejected_stage1,
            "rejected_stage2": n.rejected_stage2,
            "gross_injected": n.gross_injected,
            "gross_rejected": n.gross_rejected,
            "good_rejected": n.good_rejected,
            "covariance_not_spd": n.covariance_not_spd,
        },
        "consistency": {
            "nees_mean": num(out.consistency.nees_mean),
            "nis_mean": num(out.consistency.nis_mean),
            "beyond_3sigma_share": num(out.consistency.beyond_3sigma_share),
            "axis_z2_mean": out.consistency.axis_z2_mean.map(|a| a.to_vec()),
            "bound_skipped": out.consistency.bound_skipped,
        },
        "recoveries": out.recoveries.iter().map(|r| json!({
            "t_s": r.t_s, "rule": r.rule.as_str(), "channel": r.channel,
        })).collect::<Vec<_>>(),
        "impact": impact(&out.impacts),
        "swaps": out.swaps.iter().map(|w| json!({
            "t_s": w.t_s,
            "table": w.table,
            "applied": w.applied,
            "reason": w.reason,
            "table_offset_pos_m": num(Some(w.table_offset_pos_m)),
            "table_offset_vel_mps": num(Some(w.table_offset_vel_mps)),
            "table_offset_acc_mps2": num(Some(w.table_offset_acc_mps2)),
        })).collect::<Vec<_>>(),
        "bank": out.bank.as_ref().map(|b| json!({
            "tables": b.tables,
            "in_use": b.tables.get(b.in_use),
            "switches": b.switches.iter().map(|w| json!({
                "t_s": w.t_s, "from": w.from, "to": w.to,
            })).collect::<Vec<_>>(),
        })),
        "smoothing": out.smoothed.as_ref().map(|s| json!({
            "filtered": scores(&s.filtered),
            "smoothed": scores(&s.smoothed),
        })),
        "problems": out.problems(),
        "timing": {
            "process_s": num(Some(out.timing.process_s)),
            "measurements_per_s": num(Some(out.timing.measurements_per_s)),
        },
    })
}

/// The value written as `summary.json`: `scenario`, `seed` (`null` when
/// not simulated) and one object per mode under `modes`.
pub fn summary_json(set: &ReportSet) -> Value {
    let mut modes = Map::new();
    for out in &set.outputs {
        modes.insert(out.mode.as_str().to_string(), mode(out));
    }
    json!({
        "scenario": set.scenario,
        "seed": set.seed,
        "modes": modes,
    })
}
