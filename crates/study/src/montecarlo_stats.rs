//! Monte Carlo statistics from accumulators: the contract's `stats.json`
//! and the envelope series of the figures.

use crate::montecarlo::{Accumulators, ModeAccumulator, Moments, OrbitMoments, Sum};
use ascent_fusion::consistency::mean_chi2_band;
use ascent_track::Mode;
use serde::Serialize;
use serde_json::Value;
use std::collections::BTreeMap;

/// Degrees of freedom of the position-velocity NEES.
const NEES_DOF: usize = 6;
/// Confidence of the NEES band.
const NEES_CONFIDENCE: f64 = 0.95;

fn rms(s: &Sum) -> Option<f64> {
    s.mean().map(f64::sqrt)
}

/// Monte Carlo statistics, the contract's `stats.json` ([`Stats::to_json`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// The scenario's name.
    pub scenario: String,
    /// Seeds run.
    pub runs: u64,
    /// The seeds, as half-open ranges `[first, end)`.
    pub seeds: Vec<[u64; 2]>,
    /// Whether every seed of the study is in.
    pub complete: bool,
    /// The study's seeds not run yet, as half-open ranges.
    pub missing_seeds: Vec<[u64; 2]>,
    /// Per mode, by its name (`radar`, `loose`, `tight`).
    pub modes: BTreeMap<String, ModeStats>,
}

impl Stats {
    /// The statistics of `mode`.
    pub fn mode(&self, mode: Mode) -> Option<&ModeStats> {
        self.modes.get(mode.as_str())
    }

    /// The contract's `stats.json`: every field above, and each mode's
    /// object also at the top level under the mode's name.
    pub fn to_json(&self) -> Value {
        let mut root = match serde_json::to_value(self) {
            Ok(Value::Object(map)) => map,
            _ => serde_json::Map::new(),
        };
        for (name, m) in &self.modes {
            root.insert(name.clone(), serde_json::to_value(m).unwrap_or(Value::Null));
        }
        Value::Object(root)
    }
}

/// One mode's statistics over the runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeStats {
    /// Runs tracked to the end.
    pub runs: u64,
    /// How many seeds failed (simulation or tracking).
    pub failed: usize,
    /// The seeds that failed.
    pub failed_seeds: Vec<u64>,
    /// The same seeds, each with its error.
    pub failed_reasons: Vec<LostSeed>,
    /// How many runs finished meaningless (nothing used, the vehicle lost).
    pub lost: usize,
    /// Those runs, with the first reason.
    pub lost_seeds: Vec<LostSeed>,
    /// The orbit error over the runs (the paper's table 6).
    pub table6: Table6,
    /// RMS errors at the orbit epoch, with the posterior bound's.
    pub cutoff: CutoffStats,
    /// Per report time and NSSK axis.
    pub envelopes: Envelopes,
    /// The runs' mean NEES with its 95 % χ² band.
    pub nees: NeesStats,
    /// Gross errors injected and rejected.
    pub gross: GrossStats,
    /// Per channel group, the NIS per degree of freedom with its band.
    pub channel_nis: BTreeMap<String, ChannelNisStats>,
    /// Measurements received.
    pub received: u64,
    /// Good measurements rejected.
    pub good_rejected: u64,
    /// Their share of the good measurements received.
    pub good_rejected_fraction: Option<f64>,
}

/// A run left out of the statistics, and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LostSeed {
    /// Its seed.
    pub seed: u64,
    /// The first reason its result says nothing about the flight (for a
    /// failed seed, its error).
    pub reason: String,
}

fn seed_reasons(list: &[(u64, String)]) -> Vec<LostSeed> {
    (list.iter())
        .map(|(seed, reason)| LostSeed {
            seed: *seed,
            reason: reason.clone(),
        })
        .collect()
}

/// The orbit error over the runs that reached a closed orbit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Table6 {
    /// Runs with an orbit.
    pub runs: u64,
    /// Mean error per element.
    pub mean: OrbitFigures,
    /// Standard deviation per element.
    pub std: OrbitFigures,
}

/// One figure per orbit element (`None` without runs).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OrbitFigures {
    /// Perigee height, km.
    pub hmin_km: Option<f64>,
    /// Apogee height, km.
    pub hmax_km: Option<f64>,
    /// Draconic period, min.
    pub period_min: Option<f64>,
    /// Inclination, deg.
    pub incl_deg: Option<f64>,
}

impl OrbitFigures {
    /// In the paper's table 6 order: H_min, H_max, T, I.
    pub fn as_array(&self) -> [Option<f64>; 4] {
        [self.hmin_km, self.hmax_km, self.period_min, self.incl_deg]
    }
}

/// RMS errors at the orbit epoch over the runs, and the bound's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CutoffStats {
    /// Position, m.
    pub position_rms_m: Option<f64>,
    /// Velocity, m/s.
    pub velocity_rms_mps: Option<f64>,
    /// The posterior bound's position, m.
    pub position_bound_m: Option<f64>,
    /// The posterior bound's velocity, m/s.
    pub velocity_bound_mps: Option<f64>,
}

/// The runs' mean NEES and its band.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NeesStats {
    /// Mean over the runs of each run's mean NEES.
    pub mean: Option<f64>,
    /// The 95 % χ² band for runs · 6 degrees of freedom, lower edge.
    pub lower95: Option<f64>,
    /// Its upper edge.
    pub upper95: Option<f64>,
    /// Runs with a NEES.
    pub runs: u64,
    /// Degrees of freedom of one NEES.
    pub dof: usize,
    /// Mean over the runs of (error/σ)² per NSSK axis (x, y, z, vx, vy,
    /// vz; 1 each when consistent). Position near 1 with velocity near
    /// 0.5 is a filter whose process noise is well above the flight's
    /// (docs/fusion.md, "Session 28").
    pub axis_mean: [Option<f64>; 6],
}

/// Gross errors injected and rejected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GrossStats {
    /// Injected.
    pub injected: u64,
    /// Of those, rejected.
    pub rejected: u64,
}

/// One channel group's NIS per degree of freedom over every run, with its
/// 95 % χ² band (the innovations of a consistent filter are white, so the
/// sum over D degrees of freedom is χ²(D); the 3σ gate, cutting the tail,
/// lowers it by a few per cent).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ChannelNisStats {
    /// NIS per degree of freedom.
    pub nis_per_dof: f64,
    /// The band's lower edge.
    pub lower95: f64,
    /// Its upper edge.
    pub upper95: f64,
    /// Degrees of freedom over every run.
    pub dof: u64,
    /// Runs.
    pub runs: u64,
}

/// Per report time and NSSK axis: `t_s` and the axes `x`, `y`, `z`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Envelopes {
    /// Report times, s from lift-off.
    pub t_s: Vec<f64>,
    /// NSSK X.
    pub x: AxisEnvelope,
    /// NSSK Y.
    pub y: AxisEnvelope,
    /// NSSK Z.
    pub z: AxisEnvelope,
}

/// One axis over the report times: RMS error, mean filter σ, and the
/// posterior Cramér–Rao bound as the mean of its √ (the σ's peer) and as
/// √ of its mean (the RMS error's: E\[e²\] ≥ E\[bound\]), `None` where no run
/// computed it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AxisEnvelope {
    /// RMS error, m.
    pub error_rms_m: Vec<f64>,
    /// Mean filter σ, m.
    pub sigma_mean_m: Vec<f64>,
    /// Mean of the bound's √, m.
    pub bound_mean_m: Vec<Option<f64>>,
    /// √ of the bound's mean, m.
    pub bound_rms_m: Vec<Option<f64>>,
}

fn channel_nis(m: &ModeAccumulator) -> BTreeMap<String, ChannelNisStats> {
    (m.channel_nis.iter())
        .filter(|(_, g)| g.dof > 0)
        .map(|(group, g)| {
            let (lower95, upper95) = mean_chi2_band(g.dof as usize, 1, NEES_CONFIDENCE);
            let value = ChannelNisStats {
                nis_per_dof: g.nis.sum.value() / g.dof as f64,
                lower95,
                upper95,
                dof: g.dof,
                runs: g.nis.n,
            };
            (group.clone(), value)
        })
        .collect()
}

fn envelopes(m: &ModeAccumulator) -> Envelopes {
    let known =
        |v: &[f64]| -> Vec<Option<f64>> { v.iter().map(|b| b.is_finite().then_some(*b)).collect() };
    let axis = |k: usize| {
        let e = envelope(m, k);
        let a = AxisEnvelope {
            error_rms_m: e.error_rms_m,
            sigma_mean_m: e.sigma_mean_m,
            bound_mean_m: known(&e.bound_mean_m),
            bound_rms_m: known(&e.bound_rms_m),
        };
        (e.t_s, a)
    };
    let (t_s, x) = axis(0);
    Envelopes {
        t_s,
        x,
        y: axis(1).1,
        z: axis(2).1,
    }
}

fn orbit_figures(o: &OrbitMoments, f: impl Fn(&Moments) -> Option<f64>) -> OrbitFigures {
    OrbitFigures {
        hmin_km: f(&o.hmin_km),
        hmax_km: f(&o.hmax_km),
        period_min: f(&o.period_min),
        incl_deg: f(&o.incl_deg),
    }
}

/// One mode's statistics.
fn mode_stats(m: &ModeAccumulator) -> ModeStats {
    let o = &m.orbit_error;
    let (lower95, upper95) = if m.nees.n > 0 {
        let (lo, hi) = mean_chi2_band(m.nees.n as usize, NEES_DOF, NEES_CONFIDENCE);
        (Some(lo), Some(hi))
    } else {
        (None, None)
    };
    let good = m.received.saturating_sub(m.gross_injected);
    ModeStats {
        runs: m.runs,
        failed: m.failed_seeds.len(),
        failed_seeds: m.failed_seeds.clone(),
        failed_reasons: seed_reasons(&m.failed_reasons),
        lost: m.lost_seeds.len(),
        lost_seeds: seed_reasons(&m.lost_seeds),
        table6: Table6 {
            runs: o.hmax_km.n,
            mean: orbit_figures(o, Moments::mean),
            std: orbit_figures(o, Moments::std),
        },
        cutoff: CutoffStats {
            position_rms_m: rms(&m.cutoff_position_sq),
            velocity_rms_mps: rms(&m.cutoff_velocity_sq),
            position_bound_m: rms(&m.cutoff_position_bound_sq),
            velocity_bound_mps: rms(&m.cutoff_velocity_bound_sq),
        },
        envelopes: envelopes(m),
        nees: NeesStats {
            mean: m.nees.mean(),
            lower95,
            upper95,
            runs: m.nees.n,
            dof: NEES_DOF,
            axis_mean: m.nees_axes.map(|s| s.mean()),
        },
        gross: GrossStats {
            injected: m.gross_injected,
            rejected: m.gross_rejected,
        },
        channel_nis: channel_nis(m),
        received: m.received,
        good_rejected: m.good_rejected,
        good_rejected_fraction: (good > 0).then(|| m.good_rejected as f64 / good as f64),
    }
}

/// The statistics of the accumulators: per mode, `runs`, `table6` (mean
/// and std over runs of the orbit error), `cutoff` (RMS errors), `nees`
/// (mean of the runs' mean NEES with its 95 % χ² band for runs·6 degrees
/// of freedom), `gross` and `good_rejected_fraction` (of the good
/// measurements received).
pub fn stats(acc: &Accumulators) -> Stats {
    Stats {
        scenario: acc.scenario.clone(),
        runs: acc.seed_count(),
        seeds: acc.seeds.clone(),
        complete: acc.is_complete(),
        missing_seeds: acc.missing_seeds(),
        modes: (acc.modes.iter())
            .map(|m| (m.mode.as_str().to_string(), mode_stats(m)))
            .collect(),
    }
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
        for (axis, sum) in m.nees_axes.iter_mut().enumerate() {
            for run in 0..3 {
                sum.push((axis + run) as f64);
            }
        }
        m.runs = 3;
        m.received = 110;
        m.gross_injected = 10;
        m.good_rejected = 5;
        let s = stats(&acc);
        let r = s.mode(Mode::Radar).expect("radar");
        assert_eq!(r.runs, 3);
        // mean 4, deviations 6, −6, 0: sample variance 72/2 = 36.
        assert_eq!(r.table6.mean.hmax_km, Some(4.0));
        assert_eq!(r.table6.std.hmax_km, Some(6.0));
        // √((9 + 16 + 144)/3) = √(169/3).
        let rms = r.cutoff.position_rms_m.unwrap_or(0.0);
        assert!((rms - (169.0f64 / 3.0).sqrt()).abs() < 1e-12);
        assert_eq!(r.good_rejected_fraction, Some(0.05));
        let (lo, hi) = (r.nees.lower95.unwrap_or(9.0), r.nees.upper95.unwrap_or(0.0));
        assert!(lo < 6.0 && 6.0 < hi);
        // Axis k's runs were k, k + 1, k + 2.
        let axes = r.nees.axis_mean.map(|a| a.unwrap_or(-1.0));
        assert_eq!(axes, [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
        // stats.json has each mode at the top and under `modes`.
        let json = s.to_json();
        assert_eq!(json["radar"], json["modes"]["radar"]);
        assert_eq!(json["radar"]["table6"]["std"]["hmax_km"], 6.0);
        assert_eq!(json["runs"], 3);
        // A second copy of the same seeds is refused.
        assert!(merge(&acc, &acc).is_err());
    }
}
