//! Monte Carlo statistics from accumulators: the contract's `stats.json`
//! and the envelope series of the figures.

use crate::montecarlo::{Accumulators, ModeAccumulator, Moments, Sum};
use ascent_fusion::consistency::mean_chi2_band;
use serde_json::{json, Value};

/// Degrees of freedom of the position-velocity NEES.
const NEES_DOF: usize = 6;
/// Confidence of the NEES band.
const NEES_CONFIDENCE: f64 = 0.95;

fn rms(s: &Sum) -> Option<f64> {
    s.mean().map(f64::sqrt)
}

fn mean_of(m: &Moments) -> Option<f64> {
    m.mean()
}

/// Per channel group, the NIS per degree of freedom over every run with
/// its 95 % χ² band (the innovations of a consistent filter are white, so
/// the sum over D degrees of freedom is χ²(D); the 3σ gate, cutting the
/// tail, lowers it by a few per cent).
fn channel_nis(m: &ModeAccumulator) -> Value {
    let groups: serde_json::Map<String, Value> = m
        .channel_nis
        .iter()
        .filter(|(_, g)| g.dof > 0)
        .map(|(group, g)| {
            let dof = g.dof as usize;
            let (lo, hi) = mean_chi2_band(dof, 1, NEES_CONFIDENCE);
            let value = json!({
                "nis_per_dof": g.nis.sum.value() / g.dof as f64,
                "lower95": lo,
                "upper95": hi,
                "dof": g.dof,
                "runs": g.nis.n,
            });
            (group.clone(), value)
        })
        .collect();
    Value::Object(groups)
}

/// Per report time and NSSK axis, RMS error, mean filter σ, and the
/// posterior Cramér–Rao bound as the mean of its √ (the σ's peer) and as
/// √ of its mean (the RMS error's: E[e²] ≥ E[bound]), null where no run
/// computed it: `{ "t_s": [..], "x": { "error_rms_m", "sigma_mean_m",
/// "bound_mean_m", "bound_rms_m" }, "y": .., "z": .. }`.
fn envelopes_json(m: &ModeAccumulator) -> Value {
    let mut out = serde_json::Map::new();
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let e = envelope(m, k);
        if k == 0 {
            out.insert("t_s".into(), json!(e.t_s));
        }
        let known = |v: &[f64]| -> Vec<Option<f64>> {
            v.iter().map(|b| b.is_finite().then_some(*b)).collect()
        };
        out.insert(
            (*axis).into(),
            json!({
                "error_rms_m": e.error_rms_m,
                "sigma_mean_m": e.sigma_mean_m,
                "bound_mean_m": known(&e.bound_mean_m),
                "bound_rms_m": known(&e.bound_rms_m),
            }),
        );
    }
    Value::Object(out)
}

/// One mode's object of `stats.json`.
fn mode_stats(m: &ModeAccumulator) -> Value {
    let o = &m.orbit_error;
    let nees_mean = m.nees.mean();
    let (lower, upper) = if m.nees.n > 0 {
        let (lo, hi) = mean_chi2_band(m.nees.n as usize, NEES_DOF, NEES_CONFIDENCE);
        (Some(lo), Some(hi))
    } else {
        (None, None)
    };
    let good = m.received.saturating_sub(m.gross_injected);
    json!({
        "runs": m.runs,
        "failed": m.failed_seeds.len(),
        "failed_seeds": m.failed_seeds,
        "lost": m.lost_seeds.len(),
        "lost_seeds": m
            .lost_seeds
            .iter()
            .map(|(seed, reason)| json!({ "seed": seed, "reason": reason }))
            .collect::<Vec<_>>(),
        "table6": {
            "runs": o.hmax_km.n,
            "mean": {
                "hmin_km": mean_of(&o.hmin_km),
                "hmax_km": mean_of(&o.hmax_km),
                "period_min": mean_of(&o.period_min),
                "incl_deg": mean_of(&o.incl_deg),
            },
            "std": {
                "hmin_km": o.hmin_km.std(),
                "hmax_km": o.hmax_km.std(),
                "period_min": o.period_min.std(),
                "incl_deg": o.incl_deg.std(),
            },
        },
        "cutoff": {
            "position_rms_m": rms(&m.cutoff_position_sq),
            "velocity_rms_mps": rms(&m.cutoff_velocity_sq),
            "position_bound_m": rms(&m.cutoff_position_bound_sq),
            "velocity_bound_mps": rms(&m.cutoff_velocity_bound_sq),
        },
        "envelopes": envelopes_json(m),
        "nees": {
            "mean": nees_mean,
            "lower95": lower,
            "upper95": upper,
            "runs": m.nees.n,
            "dof": NEES_DOF,
        },
        "gross": {
            "injected": m.gross_injected,
            "rejected": m.gross_rejected,
        },
        "channel_nis": channel_nis(m),
        "received": m.received,
        "good_rejected": m.good_rejected,
        "good_rejected_fraction": (good > 0).then(|| m.good_rejected as f64 / good as f64),
    })
}

/// The contract's `stats.json`: `scenario`, `runs` (seeds), `seeds`
/// (half-open ranges) and, per mode, `runs`, `table6` (mean and std over
/// runs of the orbit error), `cutoff` (RMS errors), `nees` (mean of the
/// runs' mean NEES with its 95 % χ² band for runs·6 degrees of freedom),
/// `gross` and `good_rejected_fraction` (of the good measurements
/// received). Each mode's object is under `modes`, as in `summary.json`,
/// and also at the top level under the mode's name.
pub fn stats(acc: &Accumulators) -> Value {
    let mut modes = serde_json::Map::new();
    for m in &acc.modes {
        modes.insert(m.mode.as_str().to_string(), mode_stats(m));
    }
    let mut root = serde_json::Map::new();
    root.insert("scenario".into(), json!(acc.scenario));
    root.insert("runs".into(), json!(acc.seed_count()));
    root.insert("seeds".into(), json!(acc.seeds));
    root.insert("complete".into(), json!(acc.is_complete()));
    root.insert("missing_seeds".into(), json!(acc.missing_seeds()));
    for (k, v) in &modes {
        root.insert(k.clone(), v.clone());
    }
    root.insert("modes".into(), Value::Object(modes));
    Value::Object(root)
}

/// Per-time statistics of one axis of one mode, for an envelope figure.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Envelope {
    /// Seconds from lift-off.
    pub t_s: Vec<f64>,
    /// Mean true deviation from the nominal, m.
    pub mean_m: Vec<f64>,
    /// Smallest true deviation, m.
    pub min_m: Vec<f64>,
    /// Largest true deviation, m.
    pub max_m: Vec<f64>,
    /// Sample standard deviation of the true deviation, m (0 below two runs).
    pub std_m: Vec<f64>,
    /// Mean filter 1σ, m.
    pub sigma_mean_m: Vec<f64>,
    /// RMS of estimate − truth, m.
    pub error_rms_m: Vec<f64>,
    /// Mean of √ of the posterior Cramér–Rao bound, m: the peer of
    /// `sigma_mean_m` (NaN at a time no run computed it).
    pub bound_mean_m: Vec<f64>,
    /// √ of the mean bound, m: what `error_rms_m` cannot go below when
    /// the flights follow the filter's model (NaN likewise).
    pub bound_rms_m: Vec<f64>,
}

/// The envelope of axis `axis` (0 X, 1 Y, 2 Z) of a mode's accumulator,
/// over the report times where at least one run had a truth.
pub fn envelope(m: &ModeAccumulator, axis: usize) -> Envelope {
    let mut e = Envelope::default();
    for bin in m.bins.values() {
        let Some(a) = bin.axes.get(axis) else {
            continue;
        };
        if a.true_dev.n == 0 {
            continue;
        }
        e.t_s.push(bin.t_s);
        e.mean_m.push(a.true_dev.mean().unwrap_or(0.0));
        e.min_m.push(a.true_dev.min);
        e.max_m.push(a.true_dev.max);
        e.std_m.push(a.true_dev.std().unwrap_or(0.0));
        e.sigma_mean_m.push(a.sigma.mean().unwrap_or(0.0));
        e.error_rms_m.push(rms(&a.error_sq).unwrap_or(0.0));
        e.bound_mean_m
            .push(a.bound_sigma.mean().unwrap_or(f64::NAN));
        e.bound_rms_m.push(rms(&a.bound_var).unwrap_or(f64::NAN));
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::montecarlo::{merge, Accumulators};
    use ascent_track::Mode;

    #[test]
    fn moments_match_a_hand_computation() {
        let mut m = Moments::default();
        for x in [1.0, 2.0, 3.0, 4.0] {
            m.push(x);
        }
        // mean 2.5; Σ(x − 2.5)² = 5; sample variance 5/3.
        assert_eq!(m.n, 4);
        assert_eq!(m.mean(), Some(2.5));
        assert!((m.std().unwrap_or(0.0) - (5.0f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!((m.min, m.max), (1.0, 4.0));
        let (mut a, mut b) = (Moments::default(), Moments::default());
        a.push(1.0);
        a.push(2.0);
        b.push(3.0);
        b.push(4.0);
        a.merge(&b);
        assert!((a.std().unwrap_or(0.0) - m.std().unwrap_or(1.0)).abs() < 1e-15);
        assert_eq!(Moments::default().std(), None);
    }

    #[test]
    fn stats_of_synthetic_orbit_errors() {
        let mut acc = Accumulators::new("s", &[Mode::Radar]);
        acc.seeds.push([0, 3]);
        let m = &mut acc.modes[0];
        for (h, p) in [(10.0, 3.0), (-2.0, 4.0), (4.0, 12.0)] {
            m.orbit_error.hmax_km.push(h);
            m.cutoff_position_sq.push(p * p);
            m.nees.push(6.0);
        }
        m.runs = 3;
        m.received = 110;
        m.gross_injected = 10;
        m.good_rejected = 5;
        let s = stats(&acc);
        let r = &s["radar"];
        assert_eq!(r, &s["modes"]["radar"]);
        assert_eq!(r["runs"], 3);
        // mean 4, deviations 6, −6, 0: sample variance 72/2 = 36.
        assert_eq!(r["table6"]["mean"]["hmax_km"], 4.0);
        assert_eq!(r["table6"]["std"]["hmax_km"], 6.0);
        // √((9 + 16 + 144)/3) = √(169/3).
        let rms = r["cutoff"]["position_rms_m"].as_f64().unwrap_or(0.0);
        assert!((rms - (169.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(r["good_rejected_fraction"], 0.05);
        let lo = r["nees"]["lower95"].as_f64().unwrap_or(9.0);
        let hi = r["nees"]["upper95"].as_f64().unwrap_or(0.0);
        assert!(lo < 6.0 && 6.0 < hi);
        // A second copy of the same seeds is refused.
        assert!(merge(&acc, &acc).is_err());
    }
}
