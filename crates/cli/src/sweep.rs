//! `ascent sweep`: one scenario parameter varied over a list of values, a
//! Monte Carlo at each (CONTRACT, "Studies"), and the merge of its shards.

use crate::montecarlo::Shard;
use crate::progress::Progress;
use crate::recorded::load_scenario;
use crate::say::say;
use ascent_report::{sweep_figure, SweepLine, SweepSeries};
use ascent_study::montecarlo::shard_seeds;
use ascent_study::sweep::{self, plan, SweepAccumulators, SweepParam};
use ascent_track::Mode;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// The file a sweep (or a shard of one) writes for merging.
pub const ACCUMULATORS: &str = "sweep_accumulators.json";

/// The `sweep` command's arguments.
pub struct SweepArgs {
    /// Scenario TOML (default scenario when `None`).
    pub scenario: Option<PathBuf>,
    /// `KEY=V1,V2,...`, one or more (varied together).
    pub params: Vec<String>,
    /// Launches per value (over all shards).
    pub runs: u64,
    /// Modes to track.
    pub modes: Vec<Mode>,
    /// First seed (the same seeds at every value).
    pub seed: u64,
    /// This process's shard, if sharded.
    pub shard: Option<Shard>,
    /// Output directory.
    pub out: PathBuf,
    /// Write into an output folder that holds others' files.
    pub force: bool,
}

/// Checks every value, then runs the sweep (or one shard of it) and writes
/// `sweep_accumulators.json`, `sweep.json` and, unsharded, the figures.
pub fn run(args: SweepArgs) -> Result<(), String> {
    crate::montecarlo::check_seeds(args.seed, args.runs)?;
    let base = load_scenario(args.scenario.as_deref())?;
    let inputs: Vec<&Path> = args.scenario.as_deref().into_iter().collect();
    let dir = crate::outdir::begin(&args.out, args.force, &inputs)?;
    let params = args
        .params
        .iter()
        .map(|p| p.parse::<SweepParam>())
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    let points = plan(&base, &params).map_err(|e| e.to_string())?;
    let mut modes = args.modes.clone();
    modes.sort_unstable();
    modes.dedup();
    let shard = args.shard.unwrap_or(Shard { index: 0, count: 1 });
    let seeds = shard_seeds(args.seed, args.runs, shard.index, shard.count);
    let start = Instant::now();
    let total = (seeds.end - seeds.start) * points.len() as u64;
    let progress = Progress::new(total);
    let result = sweep::run(&params, &points, seeds.clone(), &modes, &|| progress.tick());
    progress.finish();
    // A value refused at launch is the scenario file's with that value.
    let result = result.map_err(|e| match (&e, &args.scenario) {
        (sweep::SweepError::Launch { .. }, Some(file)) => {
            format!("{}: {e}", file.display())
        }
        _ => e.to_string(),
    })?;
    let elapsed = start.elapsed().as_secs_f64();
    write_outputs(dir.path(), &result, shard.count == 1)?;
    crate::outdir::commit(dir)?;
    print_table(&result);
    no_result(&result, &args.out)?;
    say!(
        "{} values × {} launches (seeds {}..{} at every value) in {elapsed:.1} s; written to {}",
        points.len(),
        seeds.end - seeds.start,
        seeds.start,
        seeds.end,
        args.out.display()
    );
    Ok(())
}

/// Whether `dir` holds a sweep's (rather than a Monte Carlo's) shard.
pub fn is_sweep_dir(dir: &Path) -> bool {
    dir.join(ACCUMULATORS).is_file()
}

/// Merges the `sweep_accumulators.json` of each directory into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool) -> Result<(), String> {
    let inputs: Vec<&Path> = dirs.iter().map(PathBuf::as_path).collect();
    let target = crate::outdir::begin(out, force, &inputs)?;
    let mut parts = Vec::with_capacity(dirs.len());
    for dir in dirs {
        let path = dir.join(ACCUMULATORS);
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let acc: SweepAccumulators = serde_json::from_str(&text)
            .map_err(|e| format!("{}:{}: {e}", path.display(), e.line()))?;
        parts.push(acc);
    }
    parts.sort_by_key(|a| a.points.first().and_then(|p| p.seeds.first().copied()));
    let mut parts = parts.into_iter();
    let first = parts.next().ok_or("no directory to merge")?;
    let merged = parts.try_fold(first, |a, b| {
        sweep::merge(&a, &b).map_err(|e| e.to_string())
    })?;
    write_outputs(target.path(), &merged, true)?;
    crate::outdir::commit(target)?;
    print_table(&merged);
    no_result(&merged, out)?;
    say!(
        "{} shards, {} launches per value merged into {}",
        dirs.len(),
        merged.runs(),
        out.display()
    );
    Ok(())
}

fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes the accumulators, `sweep.json` and, when `figures`, the figure.
fn write_outputs(out: &Path, acc: &SweepAccumulators, figures: bool) -> Result<(), String> {
    write_json(&out.join(ACCUMULATORS), acc)?;
    write_json(&out.join("sweep.json"), &acc.to_json())?;
    if !figures {
        return Ok(());
    }
    let series = SweepSeries {
        param: acc.key().to_string(),
        labels: acc.labels(),
        numeric: acc.numeric_values(),
        lines: acc
            .modes()
            .into_iter()
            .map(|mode| {
                let c = acc.curve(mode);
                SweepLine {
                    mode,
                    position_rms_m: c.position_rms_m,
                    sigma_hmax_km: c.sigma_hmax_km,
                    position_bound_m: c.position_bound_m,
                }
            })
            .collect(),
    };
    let linked: String = acc
        .params
        .iter()
        .skip(1)
        .map(|p| format!(", with {}", p.key))
        .collect();
    let title = format!(
        "Sweep of {}{linked}: {} launches per value, the same seeds at each",
        acc.key(),
        acc.runs()
    );
    for ext in ["svg", "png"] {
        let path = out
            .join("figures")
            .join(format!("sweep_{}.{ext}", acc.key()));
        sweep_figure(&path, &title, &series).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// The study's table on stdout: one line per value and mode.
fn print_table(acc: &SweepAccumulators) {
    let num = |v: Option<f64>, d: usize| v.map_or("-".to_string(), |x| format!("{x:.d$}"));
    let labels = acc.labels();
    let width = labels
        .iter()
        .map(|l| l.chars().count())
        .chain([acc.key().chars().count()])
        .max()
        .unwrap_or(0);
    say!(
        "{:<width$}  {:<5}  {:>16}  {:>14}  {:>14}",
        acc.key(),
        "mode",
        "cutoff RMS, m",
        "RMS, m/s",
        "σ(H_max), km"
    );
    for mode in acc.modes() {
        let c = acc.curve(mode);
        for (i, label) in labels.iter().enumerate() {
            say!(
                "{label:<width$}  {:<5}  {:>16}  {:>14}  {:>14}",
                mode.as_str(),
                num(c.position_rms_m.get(i).copied().flatten(), 1),
                num(c.velocity_rms_mps.get(i).copied().flatten(), 3),
                num(c.sigma_hmax_km.get(i).copied().flatten(), 3),
            );
        }
    }
    for (i, p) in acc.points.iter().enumerate() {
        for m in &p.modes {
            let at = labels.get(i).map_or("?", String::as_str);
            if !m.failed_seeds.is_empty() {
                eprintln!(
                    "warning: at {}={at}, {} seed(s) failed in mode {} and are left out: {:?}{}",
                    acc.key(),
                    m.failed_seeds.len(),
                    m.mode,
                    m.failed_seeds,
                    crate::montecarlo::first_reason(&m.failed_reasons)
                );
            }
            if let Some((seed, reason)) = m.lost_seeds.first() {
                eprintln!(
                    "warning: at {}={at}, {} seed(s) in mode {} are left out, their results \
                     meaningless (seed {seed}: {reason})",
                    acc.key(),
                    m.lost_seeds.len(),
                    m.mode
                );
            }
        }
    }
}

/// An error when no launch counted at any value in any mode (every one
/// lost or failed): the study is empty, its outputs written for diagnosis.
fn no_result(acc: &SweepAccumulators, out: &Path) -> Result<(), String> {
    let cells = acc.points.iter().flat_map(|p| &p.modes);
    if cells.clone().any(|m| m.runs > 0) || cells.count() == 0 {
        return Ok(());
    }
    Err(format!(
        "no launch gave a result at any value (the warnings above say why); the outputs are \
         in {} for diagnosis",
        out.display()
    ))
}
