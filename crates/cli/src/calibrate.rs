//! `ascent calibrate`: station biases over run folders, written as a
//! table, `calibration.json` and the calibrated `stations.csv`.

use ascent_radar::calibration::{CalibrationOptions, Estimate, Solver, StationBiases, TimeBias};
use ascent_radar::station::write_stations_csv;
use ascent_track::calibrate::{calibrate_files, FilesCalibration, FlightFiles};
use std::path::{Path, PathBuf};

/// `--time-bias`.
#[derive(Debug, Clone, Copy, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TimeBiasArg {
    /// One per station, shared by every flight.
    Station,
    /// One per station and flight.
    Pass,
}

/// `--solver`.
#[derive(Debug, Clone, Copy, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SolverArg {
    /// Eliminate the per-pass block first.
    Reduced,
    /// Factor the whole normal matrix.
    Dense,
}

/// The command's arguments.
pub struct Args {
    /// Run folders.
    pub runs: Vec<PathBuf>,
    /// Reference trajectory's file name in each folder.
    pub reference: String,
    /// Time-bias parametrisation.
    pub time_bias: TimeBiasArg,
    /// Solver.
    pub solver: SolverArg,
    /// Output folder.
    pub out: PathBuf,
    /// `--force`.
    pub force: bool,
}

/// Runs the command.
pub fn run(args: Args) -> Result<(), String> {
    let options = CalibrationOptions {
        time_bias: match args.time_bias {
            TimeBiasArg::Station => TimeBias::PerStation,
            TimeBiasArg::Pass => TimeBias::PerPass,
        },
        solver: match args.solver {
            SolverArg::Reduced => Solver::Reduced,
            SolverArg::Dense => Solver::Dense,
        },
        ..CalibrationOptions::default()
    };
    let flights: Vec<FlightFiles> = args
        .runs
        .iter()
        .map(|d| FlightFiles::in_folder(d, &args.reference))
        .collect();
    let inputs: Vec<&Path> = args.runs.iter().map(PathBuf::as_path).collect();
    let dir = crate::outdir::begin(&args.out, args.force, &inputs)?;
    let started = std::time::Instant::now();
    let result = calibrate_files(&flights, &options).map_err(|e| e.to_string())?;
    let solve_s = started.elapsed().as_secs_f64();
    let write = |name: &str, text: String| {
        std::fs::write(dir.path().join(name), text).map_err(|e| format!("{name}: {e}"))
    };
    write("stations.csv", write_stations_csv(&result.calibrated))?;
    write("calibration.json", json(&result, &args, solve_s)?)?;
    let table = table(&result);
    write("calibration.txt", table.clone())?;
    crate::outdir::commit(dir)?;
    crate::say::text(&table);
    Ok(())
}

fn json(r: &FilesCalibration, args: &Args, seconds: f64) -> Result<String, String> {
    let skipped: Vec<_> = r
        .skipped
        .iter()
        .flatten()
        .map(|s| serde_json::json!({ "origin": s.origin, "reason": s.reason }))
        .collect();
    let value = serde_json::json!({
        "runs": args.runs,
        "reference": args.reference,
        "time_bias": args.time_bias,
        "solver": args.solver,
        "rows_per_flight": r.rows_per_flight,
        "calibration": r.calibration,
        "skipped": skipped,
        "seconds": seconds,
    });
    serde_json::to_string_pretty(&value)
        .map(|s| s + "\n")
        .map_err(|e| e.to_string())
}

/// One line per station: each bias with its σ, in m, mrad and ms.
fn table(r: &FilesCalibration) -> String {
    let c = &r.calibration;
    let mut out = format!(
        "{} flights, {} rows used, {} rejected, {} parameters, χ²/dof {:.3}\n",
        r.rows_per_flight.len(),
        c.rows_used,
        c.rows_rejected,
        c.parameters,
        c.chi2.0 / c.chi2.1.max(1) as f64
    );
    out.push_str(&format!(
        "{:<16} {:>20} {:>20} {:>20} {:>20}\n",
        "station", "range m", "azimuth mrad", "elevation mrad", "time ms"
    ));
    for s in &c.stations {
        out.push_str(&row(s));
    }
    if !c.passes.is_empty() {
        out.push_str(&format!(
            "{} per-pass time biases in calibration.json\n",
            c.passes.len()
        ));
    }
    out
}

fn row(s: &StationBiases) -> String {
    let cell = |e: Option<Estimate>, scale: f64| match e {
        Some(e) => format!("{:>9.3} ± {:<8.3}", e.value * scale, e.sigma * scale),
        None => format!("{:>20}", "–"),
    };
    format!(
        "{:<16} {} {} {} {}\n",
        s.station,
        cell(s.range_bias_m, 1.0),
        cell(s.az_bias_rad, 1e3),
        cell(s.el_bias_rad, 1e3),
        cell(s.time_bias_s, 1e3),
    )
}
