//! `ascent demo` and `ascent scenario default`.

use crate::say::say;
use ascent_report::{summary_table, write_report_set_from, ModeReport, ReportSet};
use ascent_sim::launch::simulate_and_track_each;
use ascent_sim::scenario::Scenario;
use ascent_track::Mode;
use std::path::Path;

/// Simulates the default launch, tracks it in every mode and writes the
/// report set into `out`; prints a short summary.
pub fn run(out: &Path, seed: u64, force: bool) -> Result<(), String> {
    let dir = crate::outdir::begin(out, force, &[])?;
    let scenario = Scenario::default();
    // Each mode's tables and figures are made as soon as it is tracked.
    let part = |out: &_| ModeReport::make(dir.path(), &scenario.name, true, out, None);
    let (_, _, done) =
        simulate_and_track_each(&scenario, seed, &Mode::ALL, part).map_err(|e| e.to_string())?;
    let (outputs, parts) = done.into_iter().unzip();
    let set = ReportSet {
        scenario: scenario.name.clone(),
        seed: Some(seed),
        outputs,
        truth: true,
    };
    let written = write_report_set_from(dir.path(), &set, parts).map_err(|e| e.to_string())?;
    crate::outdir::commit(dir)?;
    say!("{}", summary_table(&set));
    say!(
        "report set written to {} ({} files)",
        out.display(),
        written.files.len()
    );
    crate::recorded::meaningful(&set, out)
}

/// Prints the default scenario as TOML.
pub fn print_default_scenario() -> Result<(), String> {
    let text = Scenario::default().to_toml().map_err(|e| e.to_string())?;
    crate::say::text(&text);
    Ok(())
}
