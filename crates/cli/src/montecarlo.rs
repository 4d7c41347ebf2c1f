//! `ascent montecarlo` and `ascent merge`.

use crate::progress::Progress;
use crate::recorded::load_scenario;
use crate::say::say;
use ascent_report::{
    envelope_figure, modes_envelope_figure, montecarlo_page, EnvelopeSeries, FigureFormat,
    ModeEnvelope, ModeStats,
};
use ascent_study::montecarlo::{self, envelope, shard_seeds, stats, Accumulators};
use ascent_track::Mode;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

/// A shard `I/K`: the I-th (from 0) of K.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// Which shard, from 0.
    pub index: u64,
    /// How many shards.
    pub count: u64,
}

/// Parses `I/K` with `I < K`.
pub fn parse_shard(s: &str) -> Result<Shard, String> {
    let (i, k) = s
        .split_once('/')
        .ok_or_else(|| format!("{s:?} is not I/K"))?;
    let index: u64 = i
        .trim()
        .parse()
        .map_err(|_| format!("{i:?} is not a number"))?;
    let count: u64 = k
        .trim()
        .parse()
        .map_err(|_| format!("{k:?} is not a number"))?;
    if count == 0 || index >= count {
        return Err(format!("shard {index}/{count}: need 0 ≤ I < K"));
    }
    Ok(Shard { index, count })
}

/// The `montecarlo` command's arguments.
pub struct MonteCarloArgs {
    /// Scenario TOML (default scenario when `None`).
    pub scenario: Option<PathBuf>,
    /// Launches over all shards.
    pub runs: u64,
    /// Modes to track.
    pub modes: Vec<Mode>,
    /// First seed.
    pub seed: u64,
    /// This process's shard, if sharded.
    pub shard: Option<Shard>,
    /// Output directory.
    pub out: PathBuf,
    /// Write into an output folder that holds others' files.
    pub force: bool,
    /// Continue an interrupted run from `out` or its checkpoint.
    pub resume: bool,
}

/// Runs a Monte Carlo (or one shard of it) and writes `accumulators.json`,
/// `stats.json` and, unsharded, the envelope figures.
pub fn run(args: MonteCarloArgs) -> Result<(), String> {
    check_seeds(args.seed, args.runs)?;
    let scenario = load_scenario(args.scenario.as_deref())?;
    let inputs: Vec<&Path> = args.scenario.as_deref().into_iter().collect();
    let dir = crate::outdir::begin(&args.out, args.force, &inputs)?;
    let mut modes = args.modes.clone();
    modes.sort_unstable();
    modes.dedup();
    let shard = args.shard.unwrap_or(Shard { index: 0, count: 1 });
    let seeds = shard_seeds(args.seed, args.runs, shard.index, shard.count);
    let checkpoint = checkpoint_path(dir.target());
    let begun = match args.resume {
        true => load_for_resume(&args.out, &checkpoint)?,
        false => Accumulators::new(&scenario.name, &modes),
    };
    let stopping = stop_on_signal()?;
    let start = Instant::now();
    let prepared = crate::recorded::prepare(&scenario, args.scenario.as_deref())?;
    let total = seeds.end - seeds.start;
    let progress = Progress::new(total.saturating_sub(begun.seed_count()));
    let mut checkpoint_error = None;
    let control = montecarlo::Control {
        on_done: &|| progress.tick(),
        stop: &|| stopping.load(Ordering::SeqCst),
        on_chunk: &mut |acc| {
            if let Err(e) = write_json_atomic(&checkpoint, acc) {
                checkpoint_error.get_or_insert(e);
            }
        },
    };
    let mut acc = montecarlo::resume(&prepared, begun, seeds.clone(), &modes, control)
        .map_err(|e| format!("--resume: {e}"))?;
    progress.finish();
    if let Some(e) = checkpoint_error {
        eprintln!("warning: the checkpoint could not be written: {e}");
    }
    acc.study = Some([args.seed, args.seed + args.runs]);
    let elapsed = start.elapsed().as_secs_f64();
    write_json(&dir.path().join("accumulators.json"), &acc)?;
    write_outputs(dir.path(), &acc, shard.count == 1)?;
    crate::outdir::commit(dir)?;
    let _ = std::fs::remove_file(&checkpoint);
    print_summary(&acc);
    let done = acc.seed_count();
    if acc.seeds != [[seeds.start, seeds.end]] {
        return Err(format!(
            "interrupted after {done} of {total} launches (seeds {:?}); the partial result \
             is in {}, and `--resume` continues it",
            acc.seeds,
            args.out.display()
        ));
    }
    no_result(&acc, &args.out)?;
    say!(
        "{total} launches (seeds {}..{}) in {elapsed:.1} s ({:.2} launches/s); written to {}",
        seeds.start,
        seeds.end,
        total as f64 / elapsed.max(1e-9),
        args.out.display()
    );
    Ok(())
}

/// `.NAME.checkpoint.json` beside the output folder `NAME`: written after
/// every chunk of launches, removed once the folder is complete.
fn checkpoint_path(target: &Path) -> PathBuf {
    let name = target.file_name().map(|n| n.to_string_lossy().into_owned());
    let parent = target.parent().unwrap_or(Path::new("."));
    parent.join(format!(".{}.checkpoint.json", name.unwrap_or_default()))
}

/// What to continue: the checkpoint of a killed run, or the accumulators
/// of an interrupted one, whichever covers more launches.
fn load_for_resume(out: &Path, checkpoint: &Path) -> Result<Accumulators, String> {
    let read = |path: &Path| -> Option<Result<Accumulators, String>> {
        let text = std::fs::read_to_string(path).ok()?;
        Some(
            serde_json::from_str(&text)
                .map_err(|e| format!("{}:{}: {e}", path.display(), e.line())),
        )
    };
    let found: Vec<Accumulators> = [read(checkpoint), read(&out.join("accumulators.json"))]
        .into_iter()
        .flatten()
        .collect::<Result<_, _>>()?;
    found
        .into_iter()
        .max_by_key(Accumulators::seed_count)
        .ok_or_else(|| format!("--resume: nothing to resume in {}", out.display()))
}

/// A flag set by SIGINT or SIGTERM: the run stops after its chunk.
fn stop_on_signal() -> Result<Arc<AtomicBool>, String> {
    let flag = Arc::new(AtomicBool::new(false));
    let set = Arc::clone(&flag);
    ctrlc::set_handler(move || set.store(true, Ordering::SeqCst))
        .map_err(|e| format!("cannot handle SIGINT/SIGTERM: {e}"))?;
    Ok(flag)
}

/// Writes JSON to a temporary file and renames it over `path`, so a
/// checkpoint is never a cut-off file.
fn write_json_atomic<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), String> {
    let tmp = path.with_extension("tmp");
    write_json(&tmp, value)?;
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// Merges the `accumulators.json` of each directory into `out`.
pub fn merge(dirs: &[PathBuf], out: &Path, force: bool, partial: bool) -> Result<(), String> {
    let inputs: Vec<&Path> = dirs.iter().map(PathBuf::as_path).collect();
    let target = crate::outdir::begin(out, force, &inputs)?;
    let mut parts = Vec::with_capacity(dirs.len());
    for dir in dirs {
        let path = dir.join("accumulators.json");
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let acc: Accumulators = serde_json::from_str(&text)
            .map_err(|e| format!("{}:{}: {e}", path.display(), e.line()))?;
        parts.push(acc);
    }
    // In seed order, whatever the order of the arguments.
    parts.sort_by_key(|a| a.seeds.first().copied());
    let mut parts = parts.into_iter();
    let first = parts.next().ok_or("no directory to merge")?;
    let merged = parts.try_fold(first, |a, b| {
        montecarlo::merge(&a, &b).map_err(|e| e.to_string())
    })?;
    if !merged.is_complete() && !partial {
        return Err(format!(
            "the shards cover seeds {:?} of the study {:?}, missing {:?}; \
             pass --partial to merge them anyway",
            merged.seeds,
            merged.study.unwrap_or_default(),
            merged.missing_seeds()
        ));
    }
    write_json(&target.path().join("accumulators.json"), &merged)?;
    write_outputs(target.path(), &merged, true)?;
    crate::outdir::commit(target)?;
    print_summary(&merged);
    no_result(&merged, out)?;
    say!(
        "{} shards, {} launches merged into {}",
        dirs.len(),
        merged.seed_count(),
        out.display()
    );
    Ok(())
}

/// An error naming each mode in which no launch counted (every one lost
/// or failed): its statistics are empty, so the run is a failed one
/// (exit 1), its outputs written for diagnosis.
fn no_result(acc: &Accumulators, out: &Path) -> Result<(), String> {
    let empty: Vec<String> = (acc.modes.iter())
        .filter(|m| m.runs == 0 && acc.seed_count() > 0)
        .map(|m| {
            let first = first_reason(if m.failed_reasons.is_empty() {
                &m.lost_seeds
            } else {
                &m.failed_reasons
            });
            let (lost, failed) = (m.lost_seeds.len(), m.failed_seeds.len());
            format!("{}: {lost} lost, {failed} failed{first}", m.mode)
        })
        .collect();
    if empty.is_empty() {
        return Ok(());
    }
    Err(format!(
        "no launch gave a result ({}); the outputs are in {} for diagnosis",
        empty.join("; "),
        out.display()
    ))
}

/// "; seed S: REASON" for the first seed of `list`, or nothing.
pub(crate) fn first_reason(list: &[(u64, String)]) -> String {
    list.first()
        .map_or(String::new(), |(seed, why)| format!("; seed {seed}: {why}"))
}

/// One line per mode on stdout; failed seeds as a warning on stderr.
fn print_summary(acc: &Accumulators) {
    let s = stats(acc);
    for m in &acc.modes {
        let num = |x: Option<f64>| x.map_or("-".to_string(), |x| format!("{x:.3}"));
        if let Some(st) = s.mode(m.mode) {
            say!(
                "{}: {} runs, σ(H_max) {} km, cutoff RMS {} m / {} m/s, NEES {} (95 % band {} – {})",
                m.mode,
                m.runs,
                num(st.table6.std.hmax_km),
                num(st.cutoff.position_rms_m),
                num(st.cutoff.velocity_rms_mps),
                num(st.nees.mean),
                num(st.nees.lower95),
                num(st.nees.upper95),
            );
        }
        if !m.failed_seeds.is_empty() {
            eprintln!(
                "warning: {} seed(s) failed in mode {} and are left out: {:?}{}",
                m.failed_seeds.len(),
                m.mode,
                m.failed_seeds,
                first_reason(&m.failed_reasons)
            );
        }
        for (seed, reason) in &m.lost_seeds {
            eprintln!(
                "warning: seed {seed} in mode {} is left out, its result meaningless: {reason}",
                m.mode
            );
        }
    }
}

fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), String> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let text = serde_json::to_string_pretty(value).map_err(|e| e.to_string())?;
    std::fs::write(path, text + "\n").map_err(|e| format!("{}: {e}", path.display()))
}

/// One mode's figures for the page.
fn mode_stats(mode: &str, m: &montecarlo::ModeStats) -> ModeStats {
    ModeStats {
        mode: mode.to_string(),
        runs: m.runs,
        table6_mean: m.table6.mean.as_array(),
        table6_std: m.table6.std.as_array(),
        cutoff_position_rms_m: m.cutoff.position_rms_m,
        cutoff_velocity_rms_mps: m.cutoff.velocity_rms_mps,
        nees: [m.nees.mean, m.nees.lower95, m.nees.upper95],
        nees_axes: m.nees.axis_mean,
        gross: [m.gross.injected, m.gross.rejected],
        good_rejected_fraction: m.good_rejected_fraction,
        channel_nis: (m.channel_nis.iter())
            .map(|(k, g)| (k.clone(), [g.nis_per_dof, g.lower95, g.upper95].map(Some)))
            .collect(),
    }
}

/// Writes `figures/modes.svg` and `.png`, every mode's mean σ and RMS
/// error on the same axes; returns the SVG with its caption.
fn modes_svg(out: &Path, acc: &Accumulators) -> Result<(String, String), String> {
    let modes: Vec<ModeEnvelope> = acc
        .modes
        .iter()
        .map(|m| ModeEnvelope {
            mode: m.mode,
            axes: [0, 1, 2].map(|k| {
                let e = envelope(m, k);
                (e.t_s, e.sigma_mean_m, e.error_rms_m)
            }),
        })
        .collect();
    let title = format!(
        "{}: mean σ and RMS error of the position, every mode, NSSK",
        acc.scenario
    );
    let svg =
        modes_envelope_figure(&title, &modes, FigureFormat::Svg).map_err(|e| e.to_string())?;
    let png =
        modes_envelope_figure(&title, &modes, FigureFormat::Png).map_err(|e| e.to_string())?;
    let dir = out.join("figures");
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for (name, bytes) in [("modes.svg", &svg), ("modes.png", &png)] {
        let path = dir.join(name);
        std::fs::write(&path, bytes).map_err(|e| format!("{}: {e}", path.display()))?;
    }
    let caption =
        "Every mode over the runs: mean filter σ (dashed) and RMS error (solid), m, log scale";
    Ok((
        String::from_utf8_lossy(&svg).into_owned(),
        caption.to_string(),
    ))
}

/// Writes `stats.json` and, when `figures`, the envelope figures and
/// `report.html`.
fn write_outputs(out: &Path, acc: &Accumulators, figures: bool) -> Result<(), String> {
    let stats = stats(acc);
    write_json(&out.join("stats.json"), &stats.to_json())?;
    if !figures {
        return Ok(());
    }
    let mut images = Vec::new();
    for m in &acc.modes {
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let e = envelope(m, k);
            if e.t_s.is_empty() {
                continue;
            }
            let series = EnvelopeSeries {
                axis: axis.to_uppercase(),
                t_s: e.t_s,
                mean_m: e.mean_m,
                min_m: e.min_m,
                max_m: e.max_m,
                std_m: e.std_m,
                sigma_mean_m: e.sigma_mean_m,
                error_rms_m: Some(e.error_rms_m),
                bound_m: e
                    .bound_mean_m
                    .iter()
                    .any(|b| b.is_finite())
                    .then_some(e.bound_mean_m),
            };
            let path = out
                .join("figures")
                .join(format!("envelope_{}_{axis}.svg", m.mode));
            let title = format!(
                "{}: true deviation from the nominal over {} launches",
                m.mode, m.runs
            );
            envelope_figure(&path, &title, &series).map_err(|e| e.to_string())?;
            let svg =
                std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
            images.push((svg, format!("{}, NSSK {}", m.mode, axis.to_uppercase())));
        }
    }
    if acc.modes.iter().any(|m| m.runs > 0) {
        images.push(modes_svg(out, acc)?);
    }
    let modes: Vec<ModeStats> = acc
        .modes
        .iter()
        .filter_map(|m| {
            let mode = m.mode.to_string();
            stats.mode(m.mode).map(|s| mode_stats(&mode, s))
        })
        .collect();
    let title = format!("{}: {} launches", acc.scenario, acc.seed_count());
    let page = montecarlo_page(&title, &modes, &images);
    let path = out.join("report.html");
    std::fs::write(&path, page).map_err(|e| format!("{}: {e}", path.display()))
}

/// The launches' seeds S..S+N must be u64 values (past 2⁶⁴ the range
/// wrapped to nothing: "interrupted after 0 launches").
pub(crate) fn check_seeds(seed: u64, runs: u64) -> Result<(), String> {
    seed.checked_add(runs).map(|_| ()).ok_or_else(|| {
        format!(
            "--seed {seed} --runs {runs}: the seeds would pass {}",
            u64::MAX
        )
    })
}
