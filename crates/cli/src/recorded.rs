//! `ascent simulate` and `ascent process`.

use crate::say::say;
use ascent_report::{summary_table, write_report_set_streamed, ReportSet, RowFiles};
use ascent_sim::export::write_simulation;
use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::process::{available_modes, process_files_to, FileInputs, ProcessOptions};
use ascent_track::Mode;
use std::path::{Path, PathBuf};

/// Reads a scenario file, or the default scenario when none is given.
pub fn load_scenario(path: Option<&Path>) -> Result<Scenario, String> {
    match path {
        None => Ok(Scenario::default()),
        Some(p) => {
            let text =
                ascent_io::text::read_utf8(p).map_err(|e| format!("{}: {e}", p.display()))?;
            Scenario::from_toml(&text, &p.display().to_string()).map_err(|e| e.to_string())
        }
    }
}

/// Prepares the launches of `scenario` (read from `path`, if any): its
/// errors name the file, as a TOML error does.
pub fn prepare(scenario: &Scenario, path: Option<&Path>) -> Result<Prepared, String> {
    Prepared::new(scenario).map_err(|e| match path {
        Some(p) => format!("{}: {e}", p.display()),
        None => e.to_string(),
    })
}

/// Simulates one launch of a scenario and writes its files into `out`.
pub fn simulate(scenario: &Path, out: &Path, seed: u64, force: bool) -> Result<(), String> {
    let dir = crate::outdir::begin(out, force, &[scenario])?;
    let path = scenario;
    let scenario = load_scenario(Some(path))?;
    let prepared = prepare(&scenario, Some(path))?;
    let launch = prepared.simulate(seed).map_err(|e| e.to_string())?;
    let written = write_simulation(&prepared, &launch, dir.path()).map_err(|e| e.to_string())?;
    crate::outdir::commit(dir)?;
    say!(
        "{} measurements of seed {seed} written to {} ({} files)",
        launch.measurements.len(),
        out.display(),
        written.len()
    );
    Ok(())
}

/// The `process` command's arguments.
pub struct ProcessArgs {
    /// Scenario for the filter tuning and receiver model.
    pub scenario: Option<PathBuf>,
    /// The input files.
    pub inputs: FileInputs,
    /// Smoothing and the like.
    pub options: ProcessOptions,
    /// Only this mode.
    pub mode: Option<Mode>,
    /// Output directory.
    pub out: PathBuf,
    /// Write into an output folder that holds others' files.
    pub force: bool,
}

/// Processes recorded measurements and writes the report set (with the
/// truth columns when `--truth` gave one).
pub fn process(args: ProcessArgs) -> Result<(), String> {
    let inputs = args.inputs.paths();
    let inputs: Vec<&Path> = inputs.into_iter().chain(args.scenario.as_deref()).collect();
    let dir = crate::outdir::begin(&args.out, args.force, &inputs)?;
    let scenario = load_scenario(args.scenario.as_deref())?;
    let modes = match args.mode {
        Some(m) => vec![m],
        None => available_modes(&args.inputs),
    };
    // Each mode's row tables are written as it runs: memory does not grow
    // with the inputs.
    let mut sinks = modes
        .iter()
        .map(|&mode| RowFiles::create(dir.path(), mode))
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    // The receiver tracks the scenario's systems, in recorded data as in
    // simulation.
    let options = ProcessOptions {
        galileo: (scenario.gnss.system_list())
            .contains(&ascent_track::ascent_gnss::System::Galileo),
        ..args.options
    };
    let processed = process_files_to(
        &args.inputs,
        &modes,
        &scenario.filter,
        &scenario.receiver_model,
        options,
        Some(&mut sinks),
    )
    .map_err(|e| name_scenario(e, args.scenario.as_deref()))?;
    let streamed = sinks
        .into_iter()
        .map(RowFiles::close)
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| e.to_string())?;
    for note in &processed.notes {
        eprintln!("note: {note}");
    }
    for o in &processed.outputs {
        if let Some(why) = &o.smoothing_skipped {
            eprintln!("warning: {}: {why}", o.mode);
        }
        if o.recoveries_dropped > 0 {
            eprintln!(
                "note: {}: {} lock-out recoveries past the first {} are counted, not listed",
                o.mode,
                o.recoveries_dropped,
                ascent_track::ascent_fusion::guard::MAX_RECOVERY_EVENTS
            );
        }
    }
    // Without a scenario file the filter tuning is the default scenario's,
    // but the flight is the user's: name it by its nominal.
    let name = match &args.scenario {
        Some(_) => scenario.name.clone(),
        None => format!("recorded: {}", args.inputs.nominal.display()),
    };
    let set = ReportSet {
        scenario: name,
        seed: None,
        outputs: processed.outputs,
        truth: args.inputs.truth.is_some(),
    };
    write_report_set_streamed(dir.path(), &set, &streamed).map_err(|e| e.to_string())?;
    crate::outdir::commit(dir)?;
    say!("{}", summary_table(&set));
    meaningful(&set, &args.out)
}

/// A filter value the filter refuses came from the scenario file: the
/// message names it, as a TOML error does.
fn name_scenario(e: ascent_track::process::ProcessError, scenario: Option<&Path>) -> String {
    use ascent_track::ascent_fusion::FusionError;
    use ascent_track::process::ProcessError;
    use ascent_track::TrackError;
    match (&e, scenario) {
        (ProcessError::Track(TrackError::Fusion(FusionError::Config { .. })), Some(p)) => {
            format!("{}: {e}", p.display())
        }
        _ => e.to_string(),
    }
}

/// An error naming every mode whose result is meaningless (the outputs
/// are written all the same, for diagnosis).
pub fn meaningful(set: &ReportSet, out: &Path) -> Result<(), String> {
    let problems: Vec<String> = set
        .outputs
        .iter()
        .flat_map(|o| {
            o.problems()
                .into_iter()
                .map(move |p| format!("{}: {p}", o.mode))
        })
        .collect();
    if problems.is_empty() {
        return Ok(());
    }
    Err(format!(
        "the result is meaningless ({}); the outputs are in {} for diagnosis",
        problems.join("; "),
        out.display()
    ))
}

/// The tables of `--nominal`: the first is the nominal, a file; each
/// after it a file or a folder, which stands for its `.csv` files in name
/// order (a bank of contingency tables kept together). A table given
/// twice is tracked once.
pub fn expand_tables(given: Vec<PathBuf>) -> Result<Vec<PathBuf>, String> {
    let mut tables: Vec<PathBuf> = Vec::with_capacity(given.len());
    for path in given {
        if !path.is_dir() {
            tables.push(path);
            continue;
        }
        if tables.is_empty() {
            return Err(format!(
                "--nominal {}: the first --nominal is the nominal table, a file; a folder gives the bank's other tables",
                path.display()
            ));
        }
        let entries =
            std::fs::read_dir(&path).map_err(|e| format!("--nominal {}: {e}", path.display()))?;
        let mut csv: Vec<PathBuf> = entries
            .map(|e| e.map(|e| e.path()))
            .collect::<Result<_, _>>()
            .map_err(|e| format!("--nominal {}: {e}", path.display()))?;
        csv.retain(|p| p.is_file() && p.extension().is_some_and(|x| x.eq_ignore_ascii_case("csv")));
        if csv.is_empty() {
            return Err(format!(
                "--nominal {}: a folder with no .csv table",
                path.display()
            ));
        }
        csv.sort();
        tables.extend(csv);
    }
    let mut seen = std::collections::HashSet::new();
    tables.retain(|t| seen.insert(std::fs::canonicalize(t).unwrap_or_else(|_| t.clone())));
    Ok(tables)
}

/// `--swap T=FILE`: a time of flight, s (finite, ≥ 0), and a table.
pub fn parse_swap(s: &str) -> Result<(f64, PathBuf), String> {
    let (t, file) = s
        .split_once('=')
        .ok_or_else(|| format!("{s:?} is not T=FILE"))?;
    let t_s: f64 = t
        .trim()
        .parse()
        .map_err(|_| format!("{t:?} is not a time in seconds"))?;
    if !(t_s.is_finite() && t_s >= 0.0) || file.is_empty() {
        return Err(format!("{s:?}: need T ≥ 0 s and a file"));
    }
    Ok((t_s, PathBuf::from(file)))
}
