//! Monte Carlo: many simulated launches of one prepared nominal, tracked in
//! each mode, reduced to exact mergeable accumulators (CONTRACT, "Monte
//! Carlo output").
//!
//! Each seed gives its own partial accumulator; the partials are folded in
//! seed order, never in completion order, so a result is bit-identical
//! whatever the thread count. Shards of a seed range merge (Chan's
//! parallel update of the moments) to the statistics of one run to
//! rounding.

use ascent_sim::launch::Prepared;
use ascent_track::{Mode, TrackOutput};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::ops::Range;

use crate::exact_sum::{dd_add, dd_div, dd_mul, ExactSum};
pub use crate::montecarlo_stats::{
    envelope, stats, AxisEnvelope, ChannelNisStats, CutoffStats, Envelope, Envelopes, GrossStats,
    LostSeed, ModeStats, NeesStats, OrbitFigures, Stats, Table6,
};

/// Format tag of `accumulators.json` (2: exact sums).
pub const FORMAT: &str = "ascent-montecarlo-accumulators/2";

/// Count, exact sum and exact sum of squares, min and max of a sample.
/// Exact sums make the statistics independent of the order and grouping
/// of the launches: one run, merged shards and a resumed run agree to the
/// bit. Min and max are 0 when empty.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Moments {
    /// Number of values.
    pub n: u64,
    /// Σ x.
    pub sum: ExactSum,
    /// Σ x², each square split exactly into two doubles.
    pub sum_sq: ExactSum,
    /// Smallest value.
    pub min: f64,
    /// Largest value.
    pub max: f64,
}

impl Moments {
    /// Adds one value (a non-finite one is not counted).
    pub fn push(&mut self, x: f64) {
        if !self.sum.add(x) {
            return;
        }
        let square = x * x;
        self.sum_sq.add(square);
        self.sum_sq.add(x.mul_add(x, -square));
        (self.min, self.max) = match self.n {
            0 => (x, x),
            _ => (self.min.min(x), self.max.max(x)),
        };
        self.n += 1;
    }

    /// Adds every value of `other`.
    pub fn merge(&mut self, other: &Moments) {
        if other.n == 0 {
            return;
        }
        (self.min, self.max) = match self.n {
            0 => (other.min, other.max),
            _ => (self.min.min(other.min), self.max.max(other.max)),
        };
        self.sum.merge(&other.sum);
        self.sum_sq.merge(&other.sum_sq);
        self.n += other.n;
    }

    /// The mean; `None` when empty.
    pub fn mean(&self) -> Option<f64> {
        (self.n > 0).then(|| {
            let (hi, lo) = dd_div(self.sum.value_dd(), self.n as f64);
            hi + lo
        })
    }

    /// Σ (x − mean)², from the exact sums in double-double arithmetic.
    pub fn m2(&self) -> f64 {
        if self.n == 0 {
            return 0.0;
        }
        let s = self.sum.value_dd();
        let mean_times_sum = dd_div(dd_mul(s, s), self.n as f64);
        let (hi, lo) = dd_add(
            self.sum_sq.value_dd(),
            (-mean_times_sum.0, -mean_times_sum.1),
        );
        (hi + lo).max(0.0)
    }

    /// Sample standard deviation (n − 1); `None` below two values.
    pub fn std(&self) -> Option<f64> {
        (self.n > 1).then(|| (self.m2() / (self.n - 1) as f64).sqrt())
    }
}

/// A count and an exact sum.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Sum {
    /// Number of values.
    pub n: u64,
    /// Their sum.
    pub sum: ExactSum,
}

impl Sum {
    /// Adds one value (a non-finite one is not counted).
    pub fn push(&mut self, x: f64) {
        if self.sum.add(x) {
            self.n += 1;
        }
    }

    /// Adds every value of `other`.
    pub fn merge(&mut self, other: &Sum) {
        self.n += other.n;
        self.sum.merge(&other.sum);
    }

    /// The mean; `None` when empty.
    pub fn mean(&self) -> Option<f64> {
        (self.n > 0).then(|| {
            let (hi, lo) = dd_div(self.sum.value_dd(), self.n as f64);
            hi + lo
        })
    }
}

/// One NSSK axis at one report time, over runs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct AxisBin {
    /// The true deviation from the nominal (`true_d*_m`), m.
    pub true_dev: Moments,
    /// The filter's 1σ, m.
    pub sigma: Sum,
    /// Squared estimation error (estimate − truth)², m².
    pub error_sq: Sum,
    /// √ of the posterior Cramér–Rao bound, m (runs that computed it:
    /// `[filter] posterior_bound`): its mean is the filter σ's peer.
    #[serde(default)]
    pub bound_sigma: Sum,
    /// The bound's variance, m²: its mean bounds the mean squared error.
    #[serde(default)]
    pub bound_var: Sum,
}

impl AxisBin {
    fn merge(&mut self, other: &AxisBin) {
        self.true_dev.merge(&other.true_dev);
        self.sigma.merge(&other.sigma);
        self.error_sq.merge(&other.error_sq);
        self.bound_sigma.merge(&other.bound_sigma);
        self.bound_var.merge(&other.bound_var);
    }
}

/// One report time, over runs.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TimeBin {
    /// Seconds from lift-off.
    pub t_s: f64,
    /// NSSK X, Y, Z.
    pub axes: [AxisBin; 3],
}

/// The orbit error's elements over runs (the paper's table 6).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct OrbitMoments {
    /// Perigee height error, km.
    pub hmin_km: Moments,
    /// Apogee height error, km.
    pub hmax_km: Moments,
    /// Draconic period error, min.
    pub period_min: Moments,
    /// Inclination error, deg.
    pub incl_deg: Moments,
}

impl OrbitMoments {
    fn merge(&mut self, o: &OrbitMoments) {
        self.hmin_km.merge(&o.hmin_km);
        self.hmax_km.merge(&o.hmax_km);
        self.period_min.merge(&o.period_min);
        self.incl_deg.merge(&o.incl_deg);
    }
}

/// Everything one mode accumulates over runs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ModeAccumulator {
    /// The mode.
    pub mode: Mode,
    /// Runs tracked to the end.
    pub runs: u64,
    /// Seeds whose simulation or tracking failed (not in any statistic).
    pub failed_seeds: Vec<u64>,
    /// The same seeds, each with its error.
    #[serde(default)]
    pub failed_reasons: Vec<(u64, String)>,
    /// Seeds whose run finished but says nothing about the flight
    /// (`TrackOutput::problems`: nothing used, the vehicle lost), with the
    /// first reason; not in any statistic.
    #[serde(default)]
    pub lost_seeds: Vec<(u64, String)>,
    /// Report times, keyed by milliseconds from lift-off.
    pub bins: BTreeMap<i64, TimeBin>,
    /// Orbit error over the runs that reached a closed orbit.
    pub orbit_error: OrbitMoments,
    /// Squared position error at the orbit epoch, m².
    pub cutoff_position_sq: Sum,
    /// Squared velocity error at the orbit epoch, (m/s)².
    pub cutoff_velocity_sq: Sum,
    /// The bound's position variance (trace) at the orbit epoch, m².
    #[serde(default)]
    pub cutoff_position_bound_sq: Sum,
    /// The bound's velocity variance (trace) at the orbit epoch, (m/s)².
    #[serde(default)]
    pub cutoff_velocity_bound_sq: Sum,
    /// Each run's mean NEES (6 degrees of freedom).
    pub nees: Sum,
    /// Each run's mean (error/σ)² per NSSK axis: x, y, z, vx, vy, vz.
    #[serde(default)]
    pub nees_axes: [Sum; 6],
    /// Measurements received.
    pub received: u64,
    /// Gross errors injected.
    pub gross_injected: u64,
    /// Injected gross errors rejected.
    pub gross_rejected: u64,
    /// Good measurements rejected.
    pub good_rejected: u64,
    /// NIS per channel group (a radar station, or a GNSS observable).
    #[serde(default)]
    pub channel_nis: BTreeMap<String, NisAccumulator>,
}

/// One channel group's NIS over runs: each run's sum, and the total
/// degrees of freedom.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct NisAccumulator {
    /// Each run's NIS sum.
    pub nis: Sum,
    /// Degrees of freedom over every run.
    pub dof: u64,
}

impl ModeAccumulator {
    /// Nothing accumulated yet.
    pub fn new(mode: Mode) -> Self {
        Self {
            mode,
            runs: 0,
            failed_seeds: Vec::new(),
            failed_reasons: Vec::new(),
            lost_seeds: Vec::new(),
            bins: BTreeMap::new(),
            orbit_error: OrbitMoments::default(),
            cutoff_position_sq: Sum::default(),
            cutoff_velocity_sq: Sum::default(),
            cutoff_position_bound_sq: Sum::default(),
            cutoff_velocity_bound_sq: Sum::default(),
            nees: Sum::default(),
            nees_axes: [Sum::default(); 6],
            received: 0,
            gross_injected: 0,
            gross_rejected: 0,
            good_rejected: 0,
            channel_nis: BTreeMap::new(),
        }
    }

    /// Adds the run of `seed`, or, when its result is meaningless
    /// (`TrackOutput::problems`), records the seed as lost instead: one
    /// diverged run would otherwise own every RMS.
    pub fn add_seed(&mut self, seed: u64, out: &TrackOutput) {
        match out.problems().into_iter().next() {
            Some(reason) => self.lost_seeds.push((seed, reason)),
            None => self.add_run(out),
        }
    }

    /// Adds one run's output.
    pub fn add_run(&mut self, out: &TrackOutput) {
        self.runs += 1;
        for row in &out.deviations {
            let truth = [row.true_dx_m, row.true_dy_m, row.true_dz_m];
            let est = [row.dx_m, row.dy_m, row.dz_m];
            let sigma = [row.sx_m, row.sy_m, row.sz_m];
            let key = (row.t_s * 1000.0).round() as i64;
            let bin = self.bins.entry(key).or_insert_with(|| TimeBin {
                t_s: row.t_s,
                ..TimeBin::default()
            });
            for k in 0..3 {
                let Some(t) = truth[k] else { continue };
                let axis = &mut bin.axes[k];
                axis.true_dev.push(t);
                axis.sigma.push(sigma[k]);
                axis.error_sq.push((est[k] - t).powi(2));
                if let Some(b) = row.bound_sigma {
                    axis.bound_sigma.push(b[k]);
                    axis.bound_var.push(b[k] * b[k]);
                }
            }
        }
        if let Some(e) = out.orbit.and_then(|o| o.error) {
            let o = &mut self.orbit_error;
            o.hmin_km.push(e.hmin_km);
            o.hmax_km.push(e.hmax_km);
            o.period_min.push(e.period_min);
            o.incl_deg.push(e.incl_deg);
        }
        if let Some(p) = out.cutoff.position_error_m {
            self.cutoff_position_sq.push(p * p);
        }
        if let Some(v) = out.cutoff.velocity_error_mps {
            self.cutoff_velocity_sq.push(v * v);
        }
        if let Some(b) = out.cutoff.position_bound_m {
            self.cutoff_position_bound_sq.push(b * b);
        }
        if let Some(b) = out.cutoff.velocity_bound_mps {
            self.cutoff_velocity_bound_sq.push(b * b);
        }
        if let Some(n) = out.consistency.nees_mean {
            self.nees.push(n);
        }
        for (sum, z2) in self
            .nees_axes
            .iter_mut()
            .zip(out.consistency.axis_z2_mean.iter().flatten())
        {
            sum.push(*z2);
        }
        let c = &out.counts;
        self.received += c.received as u64;
        self.gross_injected += c.gross_injected as u64;
        self.gross_rejected += c.gross_rejected as u64;
        self.good_rejected += c.good_rejected as u64;
        for g in &out.channel_nis {
            let acc = self.channel_nis.entry(g.group.clone()).or_default();
            acc.nis.push(g.nis_sum);
            acc.dof += g.dof;
        }
    }

    /// Adds everything of `other` (same mode).
    pub fn merge(&mut self, other: &ModeAccumulator) {
        self.runs += other.runs;
        self.failed_seeds.extend_from_slice(&other.failed_seeds);
        self.failed_seeds.sort_unstable();
        self.failed_reasons.extend_from_slice(&other.failed_reasons);
        self.failed_reasons.sort_by_key(|(seed, _)| *seed);
        self.lost_seeds.extend_from_slice(&other.lost_seeds);
        self.lost_seeds.sort_by_key(|(seed, _)| *seed);
        for (key, bin) in &other.bins {
            let mine = self.bins.entry(*key).or_insert_with(|| TimeBin {
                t_s: bin.t_s,
                ..TimeBin::default()
            });
            for k in 0..3 {
                mine.axes[k].merge(&bin.axes[k]);
            }
        }
        self.orbit_error.merge(&other.orbit_error);
        self.cutoff_position_sq.merge(&other.cutoff_position_sq);
        self.cutoff_velocity_sq.merge(&other.cutoff_velocity_sq);
        self.cutoff_position_bound_sq
            .merge(&other.cutoff_position_bound_sq);
        self.cutoff_velocity_bound_sq
            .merge(&other.cutoff_velocity_bound_sq);
        self.nees.merge(&other.nees);
        for (mine, theirs) in self.nees_axes.iter_mut().zip(&other.nees_axes) {
            mine.merge(theirs);
        }
        self.received += other.received;
        self.gross_injected += other.gross_injected;
        self.gross_rejected += other.gross_rejected;
        self.good_rejected += other.good_rejected;
        for (group, g) in &other.channel_nis {
            let acc = self.channel_nis.entry(group.clone()).or_default();
            acc.nis.merge(&g.nis);
            acc.dof += g.dof;
        }
    }
}

/// A Monte Carlo result, whole or one shard's (`accumulators.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Accumulators {
    /// [`FORMAT`].
    pub format: String,
    /// The scenario's name.
    pub scenario: String,
    /// Seed ranges covered, half-open `[start, end)`, sorted.
    pub seeds: Vec<[u64; 2]>,
    /// The seeds of the whole study (over all shards) when known: the run
    /// is complete when `seeds` is exactly this range.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub study: Option<[u64; 2]>,
    /// One per mode, in the order asked for.
    pub modes: Vec<ModeAccumulator>,
}

impl Accumulators {
    /// Nothing accumulated yet.
    pub fn new(scenario: &str, modes: &[Mode]) -> Self {
        Self {
            format: FORMAT.to_string(),
            scenario: scenario.to_string(),
            seeds: Vec::new(),
            study: None,
            modes: modes.iter().map(|&m| ModeAccumulator::new(m)).collect(),
        }
    }

    /// Whether the seeds covered are the whole study (true when the study
    /// is not known).
    pub fn is_complete(&self) -> bool {
        self.study.is_none_or(|s| self.seeds == [s])
    }

    /// The study's seed ranges not covered, half-open, sorted.
    pub fn missing_seeds(&self) -> Vec<[u64; 2]> {
        let Some([start, end]) = self.study else {
            return Vec::new();
        };
        let mut out = Vec::new();
        let mut at = start;
        for &[a, b] in &self.seeds {
            if a > at {
                out.push([at, a.min(end)]);
            }
            at = at.max(b);
        }
        if at < end {
            out.push([at, end]);
        }
        out
    }

    /// Number of seeds covered.
    pub fn seed_count(&self) -> u64 {
        self.seeds.iter().map(|[a, b]| b - a).sum()
    }
}

/// Why two accumulators cannot be merged.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum MergeError {
    /// Not the same format.
    #[error("not an accumulator file of format {FORMAT} (found {0:?})")]
    Format(String),
    /// Different scenarios.
    #[error("scenario {0:?} cannot merge with scenario {1:?}")]
    Scenario(String, String),
    /// Different mode sets.
    #[error("modes {0:?} cannot merge with modes {1:?}")]
    Modes(Vec<Mode>, Vec<Mode>),
    /// A seed range covered twice.
    #[error("seeds {0}..{1} are covered twice")]
    Overlap(u64, u64),
    /// Parts of different studies.
    #[error("study seeds {0:?} cannot merge with study seeds {1:?}")]
    Study([u64; 2], [u64; 2]),
}

/// Why a run cannot continue from the accumulators given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ResumeError {
    /// Not this scenario or these modes.
    #[error("the checkpoint is of scenario {found:?} with modes {modes:?}, not this run's")]
    OtherRun {
        /// Its scenario.
        found: String,
        /// Its modes.
        modes: Vec<Mode>,
    },
    /// Its seeds are not a beginning of this run's.
    #[error("the checkpoint covers seeds {found:?}, not a beginning of {wanted:?}")]
    Seeds {
        /// What it covers.
        found: Vec<[u64; 2]>,
        /// This run's seeds.
        wanted: [u64; 2],
    },
}

/// How a long run reports and is stopped.
pub struct Control<'a> {
    /// Called after each launch (progress).
    pub on_done: &'a (dyn Fn() + Sync),
    /// Asked between chunks: true ends the run early, with what is done.
    pub stop: &'a (dyn Fn() -> bool + Sync),
    /// Given the accumulators after each chunk (a checkpoint).
    pub on_chunk: &'a mut dyn FnMut(&Accumulators),
}

fn mode_list(a: &Accumulators) -> Vec<Mode> {
    a.modes.iter().map(|m| m.mode).collect()
}

/// Merges `b` into a copy of `a`: the statistics of both seed sets.
pub fn merge(a: &Accumulators, b: &Accumulators) -> Result<Accumulators, MergeError> {
    for x in [a, b] {
        if x.format != FORMAT {
            return Err(MergeError::Format(x.format.clone()));
        }
    }
    if a.scenario != b.scenario {
        return Err(MergeError::Scenario(a.scenario.clone(), b.scenario.clone()));
    }
    if mode_list(a) != mode_list(b) {
        return Err(MergeError::Modes(mode_list(a), mode_list(b)));
    }
    if let (Some(x), Some(y)) = (a.study, b.study) {
        if x != y {
            return Err(MergeError::Study(x, y));
        }
    }
    let mut seeds: Vec<[u64; 2]> = a.seeds.iter().chain(&b.seeds).copied().collect();
    seeds.sort_unstable();
    let mut joined: Vec<[u64; 2]> = Vec::with_capacity(seeds.len());
    for r in seeds {
        match joined.last_mut() {
            Some(last) if r[0] < last[1] => {
                return Err(MergeError::Overlap(r[0], r[1].min(last[1])))
            }
            Some(last) if r[0] == last[1] => last[1] = r[1],
            _ => joined.push(r),
        }
    }
    let mut out = a.clone();
    out.seeds = joined;
    out.study = a.study.or(b.study);
    for (m, o) in out.modes.iter_mut().zip(&b.modes) {
        m.merge(o);
    }
    Ok(out)
}

/// The accumulators of one seed: its launch tracked in every mode.
fn one_seed(prepared: &Prepared, seed: u64, modes: &[Mode]) -> Accumulators {
    let mut acc = Accumulators::new(&prepared.scenario.name, modes);
    acc.seeds.push([seed, seed + 1]);
    let with_gnss = modes.iter().any(|m| *m != Mode::Radar);
    let launch = prepared
        .simulate_sensors(seed, with_gnss)
        .map_err(|e| format!("simulation: {e}"));
    for m in &mut acc.modes {
        let out = launch.as_ref().map_err(Clone::clone).and_then(|l| {
            let out = prepared.track(l, m.mode, false);
            out.map_err(|e| format!("tracking: {e}"))
        });
        match out {
            Ok(out) => m.add_seed(seed, &out),
            Err(reason) => {
                m.failed_seeds.push(seed);
                m.failed_reasons.push((seed, reason));
            }
        }
    }
    acc
}

/// Launches tracked in parallel before their accumulators are folded into
/// the total: bounds memory whatever the number of runs, and, being fixed,
/// keeps the fold order (seed order) independent of the thread count.
const CHUNK_SEEDS: u64 = 64;

/// Runs the launches of `seeds` in parallel (rayon's pool) and tracks each
/// in `modes`; `on_done` is called after each launch (for progress). The
/// result does not depend on the number of threads: each seed's
/// accumulators are folded into the total in seed order. Memory stays flat
/// in the number of seeds (64 seeds at a time).
pub fn run(
    prepared: &Prepared,
    seeds: Range<u64>,
    modes: &[Mode],
    on_done: &(dyn Fn() + Sync),
) -> Accumulators {
    let start = Accumulators::new(&prepared.scenario.name, modes);
    let control = Control {
        on_done,
        stop: &|| false,
        on_chunk: &mut |_| {},
    };
    // A fresh start covers no seed, so it always fits.
    resume(prepared, start, seeds, modes, control)
        .unwrap_or_else(|_| Accumulators::new(&prepared.scenario.name, modes))
}

/// As [`run`], but continuing `acc` (a checkpoint covering a beginning of
/// `seeds`, or nothing) and under `control`: the launches are folded in the
/// same order as in one uninterrupted run, so the result is the same to
/// the bit; a stop leaves `acc.seeds` saying how far it got.
pub fn resume(
    prepared: &Prepared,
    mut acc: Accumulators,
    seeds: Range<u64>,
    modes: &[Mode],
    control: Control<'_>,
) -> Result<Accumulators, ResumeError> {
    if acc.scenario != prepared.scenario.name || mode_list(&acc) != modes {
        return Err(ResumeError::OtherRun {
            found: acc.scenario.clone(),
            modes: mode_list(&acc),
        });
    }
    let mut from = match acc.seeds.as_slice() {
        [] => seeds.start,
        [[a, b]] if *a == seeds.start && *b <= seeds.end => *b,
        found => {
            return Err(ResumeError::Seeds {
                found: found.to_vec(),
                wanted: [seeds.start, seeds.end],
            })
        }
    };
    while from < seeds.end && !(control.stop)() {
        let to = from.saturating_add(CHUNK_SEEDS).min(seeds.end);
        let on_done = control.on_done;
        let partials: Vec<Accumulators> = (from..to)
            .into_par_iter()
            .map(|seed| {
                let one = one_seed(prepared, seed, modes);
                on_done();
                one
            })
            .collect();
        for p in &partials {
            for (m, o) in acc.modes.iter_mut().zip(&p.modes) {
                m.merge(o);
            }
        }
        from = to;
        acc.seeds = vec![[seeds.start, to]];
        (control.on_chunk)(&acc);
    }
    Ok(acc)
}

/// The seeds of shard `index` of `count` over `runs` seeds from `first`:
/// `first + i` for `i` in `index·runs/count .. (index+1)·runs/count`.
pub fn shard_seeds(first: u64, runs: u64, index: u64, count: u64) -> Range<u64> {
    let at = |i: u64| (i as u128 * runs as u128 / count.max(1) as u128) as u64;
    first + at(index)..first + at(index + 1)
}
