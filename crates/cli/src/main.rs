//! The `ascent` command: parses arguments and calls the Ascent libraries.
//!
//! Exit codes (CONTRACT): 0 success; 1 bad input or a failed run, with
//! `error: FILE:LINE: what is wrong` on stderr; 2 bad command-line usage.
//!
//! ```text
//! ascent demo                                   # the default launch, every mode
//! ascent montecarlo --runs 200 --out mc         # statistics over launches
//! ascent sweep --param gnss.pseudorange_sigma_m=0.5,1,2,5,10 --runs 20 --out study
//! ascent process --nominal N.csv --stations S.csv --radar R.tdm --out run
//! ```
//!
//! `docs/guide.md` walks through them.
#![forbid(unsafe_code)]
// All of it handles arguments and files (issue #10): no indexing or string
// slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

mod calibrate;
mod demo;
mod ephemeris;
mod inspect;
mod montecarlo;
mod outdir;
mod progress;
mod recorded;
mod say;
mod stream;
mod sweep;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Tracks a launch vehicle to orbit by fusing ground radar with GPS/GLONASS.
#[derive(Parser)]
#[command(name = "ascent", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Write into an --out folder that holds files Ascent did not write
    /// (Ascent's files replace theirs by name; the others stay).
    #[arg(long, global = true)]
    force: bool,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: simulate the default launch, track it in every mode,
    /// write the report set.
    Demo {
        /// Output directory.
        #[arg(long, default_value = "ascent-out")]
        out: PathBuf,
        /// Random seed of the simulation.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Scenarios: `ascent scenario default` prints the default as TOML.
    Scenario {
        /// Which scenario (only `default`).
        #[arg(value_parser = ["default"])]
        which: String,
    },
    /// Simulate one launch of a scenario and write its files.
    Simulate {
        /// Scenario TOML (see `ascent scenario default`).
        #[arg(long)]
        scenario: PathBuf,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Random seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Process recorded measurements: the report set, with truth columns
    /// and consistency when `--truth` gives the true trajectory.
    Process(Box<ProcessArgs>),
    /// Many simulated launches of one nominal, in parallel: statistics and
    /// envelope figures; a shard writes mergeable partial statistics.
    Montecarlo {
        /// Scenario TOML (default: the built-in default scenario).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// Number of launches (over all shards).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: u64,
        /// Modes to track, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "radar,loose,tight")]
        modes: Vec<ascent_track::Mode>,
        /// First seed: the launches use seeds S, S+1, ….
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Run only shard I of K (from 0): seeds S + I·N/K .. S + (I+1)·N/K.
        #[arg(long, value_parser = montecarlo::parse_shard)]
        shard: Option<montecarlo::Shard>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Continue a run that was interrupted (SIGINT, SIGTERM) or killed,
        /// from its output folder or its checkpoint beside it.
        #[arg(long)]
        resume: bool,
    },
    /// A fusion study: one scenario parameter varied over a list of
    /// values, a Monte Carlo at each value in each mode; `sweep.json` and
    /// `figures/sweep_<KEY>.svg` / `.png`.
    Sweep {
        /// Scenario TOML (default: the built-in default scenario).
        #[arg(long)]
        scenario: Option<PathBuf>,
        /// KEY=V1,V2,…: a dotted key of the scenario TOML (e.g.
        /// gnss.pseudorange_sigma_m=0.5,1,2,5,10, gnss.systems=G,GR,
        /// stations.3.sigma_range_m=30,60) or drop_station=none,NAME; each
        /// value is read as the type at that key. Given again, the keys
        /// vary together (same number of values).
        #[arg(long = "param", required = true)]
        params: Vec<String>,
        /// Launches per value (over all shards).
        #[arg(long, value_parser = clap::value_parser!(u64).range(1..))]
        runs: u64,
        /// Modes to track, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "radar,loose,tight")]
        modes: Vec<ascent_track::Mode>,
        /// First seed: every value uses seeds S, S+1, … (common random numbers).
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Run only shard I of K (from 0) of the seeds, at every value.
        #[arg(long, value_parser = montecarlo::parse_shard)]
        shard: Option<montecarlo::Shard>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
    /// Real-time mode: NDJSON measurements in (stdin or TCP), NDJSON records out.
    Stream {
        /// Scenario TOML: epoch, stations and nominal.
        #[arg(long)]
        scenario: PathBuf,
        /// Listen for TCP clients on this loopback address, e.g. 127.0.0.1:7000.
        #[arg(long)]
        listen: Option<String>,
        /// Report interval, s of flight time.
        #[arg(long, default_value_t = 10.0)]
        every: f64,
        /// Mode (radar, loose or tight).
        #[arg(long, default_value = "tight")]
        mode: String,
        /// With --listen: how long, s, the session waits for a client to
        /// come back after the last one left.
        #[arg(long, default_value_t = 10.0)]
        reconnect_s: f64,
        /// NAME=FILE: a contingency table (nominal CSV) that a
        /// `{"kind":"swap_nominal","t_s":..,"table":"NAME"}` line may swap
        /// in; repeatable.
        #[arg(long = "table", value_parser = stream::parse_table)]
        tables: Vec<(String, PathBuf)>,
        /// Track the --table tables beside the nominal as a bank, the data
        /// choosing the table in use (`table_switch` records), instead of
        /// swapping them in on `swap_nominal` lines.
        #[arg(long)]
        bank: bool,
    },
    /// Merge shard outputs (their accumulators.json, or a sweep's
    /// sweep_accumulators.json) into the statistics a single run gives.
    Merge {
        /// Shard output directories.
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
        /// Merge even when the shards do not cover the whole study (a
        /// shard missing or interrupted); stats.json then says which seeds.
        #[arg(long)]
        partial: bool,
    },
    /// Radar station biases (range, azimuth, elevation, time tag) by
    /// weighted least squares over recorded flights against a reference
    /// trajectory; writes the calibrated stations file.
    Calibrate {
        /// Run folders, each with nominal.csv, stations.csv, radar.csv (or
        /// radar.tdm) and the reference trajectory.
        #[arg(long, required = true, num_args = 1..)]
        runs: Vec<PathBuf>,
        /// The reference trajectory's file name in each folder (the
        /// truth of a simulation, or a GNSS-aided `trajectory_<mode>.csv`).
        #[arg(long, default_value = "truth.csv")]
        reference: String,
        /// Time-tag bias: one per station, or one per station and pass.
        #[arg(long, value_enum, default_value = "station")]
        time_bias: calibrate::TimeBiasArg,
        /// Normal equations: per-pass block eliminated first, or whole.
        #[arg(long, value_enum, default_value = "reduced")]
        solver: calibrate::SolverArg,
        /// Output directory.
        #[arg(long)]
        out: PathBuf,
    },
    /// Recognise input files, check each whole and print what it holds.
    Inspect {
        /// Files to inspect.
        #[arg(required = true)]
        files: Vec<PathBuf>,
    },
    /// Satellite positions and clocks from broadcast ephemerides, CSV on stdout.
    Ephemeris {
        /// RINEX 3 navigation file (plain or .gz).
        #[arg(long)]
        nav: PathBuf,
        /// First epoch, e.g. `2020-06-25T06:00:00 GPST`.
        #[arg(long)]
        from: String,
        /// Last epoch.
        #[arg(long)]
        to: String,
        /// Step, s.
        #[arg(long)]
        step: f64,
        /// Satellites, e.g. `G05,R12,E11` (default: every one in the file).
        #[arg(long)]
        sats: Option<String>,
    },
}

/// `ascent process`'s arguments.
#[derive(clap::Args)]
struct ProcessArgs {
    /// Scenario TOML for the filter tuning (default: the default scenario's).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Nominal trajectory CSV; given again, contingency tables tracked
    /// beside it as a bank, the data choosing the table in use. A folder
    /// stands for its .csv tables in name order.
    #[arg(long, required = true)]
    nominal: Vec<PathBuf>,
    /// Stations CSV.
    #[arg(long)]
    stations: PathBuf,
    /// Radar files (CSV or CCSDS TDM), one or more.
    #[arg(long, required = true, num_args = 1..)]
    radar: Vec<PathBuf>,
    /// RINEX 3 navigation file.
    #[arg(long)]
    nav: Option<PathBuf>,
    /// RINEX observation file (C1C, D1C; RINEX 2 or 3, Hatanaka or not).
    #[arg(long = "gnss-obs")]
    gnss_obs: Option<PathBuf>,
    /// Precise orbits and clocks (SP3) for tight mode instead of the
    /// broadcast ones (`--nav` still needed).
    #[arg(long)]
    sp3: Option<PathBuf>,
    /// Receiver solutions CSV.
    #[arg(long)]
    pvt: Option<PathBuf>,
    /// Epoch of the input files' times, e.g. `2024-03-20T12:00:00 UTC`.
    #[arg(long)]
    epoch: Option<String>,
    /// Only this mode (radar, loose or tight).
    #[arg(long)]
    mode: Option<String>,
    /// Reference state for the first orbit (CCSDS OPM, ITRF or TOD).
    #[arg(long)]
    reference: Option<PathBuf>,
    /// True trajectory: a nominal-style CSV (`# frame:` SSK or ECEF) or
    /// `t_s,x_m,y_m,z_m,vx_mps,vy_mps,vz_mps` in ECEF.
    #[arg(long)]
    truth: Option<PathBuf>,
    /// Post-flight: also smooth the whole run (RTS) and write the
    /// smoothed deviations and figure beside the filtered ones.
    #[arg(long)]
    smooth: bool,
    /// T=FILE: a contingency table (nominal CSV) takes over at T s from
    /// lift-off, the deviation carried across; repeatable.
    #[arg(long = "swap", value_parser = recorded::parse_swap)]
    swaps: Vec<(f64, PathBuf)>,
    /// Output directory.
    #[arg(long)]
    out: PathBuf,
}

/// Parses the `process` arguments that need it and runs the command.
fn process_command(
    scenario: Option<PathBuf>,
    mut inputs: ascent_track::process::FileInputs,
    options: ascent_track::process::ProcessOptions,
    (epoch, mode): (Option<String>, Option<String>),
    out: PathBuf,
    force: bool,
) -> Result<(), String> {
    inputs.epoch = epoch
        .map(|e| ascent_core::time::parse_epoch(&e).map_err(|e| format!("--epoch: {e}")))
        .transpose()?;
    let mode = mode
        .map(|m| m.parse::<ascent_track::Mode>())
        .transpose()
        .map_err(|e| format!("--mode: {e}"))?;
    recorded::process(recorded::ProcessArgs {
        scenario,
        inputs,
        options,
        mode,
        out,
        force,
    })
}

/// `ascent process`: its arguments to the pipeline's inputs.
fn process_from(a: ProcessArgs, force: bool) -> Result<(), String> {
    let mut nominal = recorded::expand_tables(a.nominal)?.into_iter();
    let inputs = ascent_track::process::FileInputs {
        nominal: nominal.next().unwrap_or_default(),
        bank: nominal.collect(),
        stations: a.stations,
        radar: a.radar,
        nav: a.nav,
        gnss_obs: a.gnss_obs,
        sp3: a.sp3,
        pvt: a.pvt,
        epoch: None,
        reference: a.reference,
        truth: a.truth,
        swaps: a.swaps,
    };
    let options = ascent_track::process::ProcessOptions {
        smooth: a.smooth,
        ..Default::default()
    };
    process_command(a.scenario, inputs, options, (a.epoch, a.mode), a.out, force)
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let force = cli.force;
    let result = match cli.command {
        Command::Demo { out, seed } => demo::run(&out, seed, force),
        Command::Scenario { .. } => demo::print_default_scenario(),
        Command::Simulate {
            scenario,
            out,
            seed,
        } => recorded::simulate(&scenario, &out, seed, force),
        Command::Process(args) => process_from(*args, force),
        Command::Montecarlo {
            scenario,
            runs,
            modes,
            seed,
            shard,
            out,
            resume,
        } => montecarlo::run(montecarlo::MonteCarloArgs {
            scenario,
            runs,
            modes,
            seed,
            shard,
            out,
            force,
            resume,
        }),
        Command::Sweep {
            scenario,
            params,
            runs,
            modes,
            seed,
            shard,
            out,
        } => sweep::run(sweep::SweepArgs {
            scenario,
            params,
            runs,
            modes,
            seed,
            shard,
            out,
            force,
        }),
        Command::Merge { dirs, out, .. }
            if dirs.first().is_some_and(|d| sweep::is_sweep_dir(d)) =>
        {
            sweep::merge(&dirs, &out, force)
        }
        Command::Merge { dirs, out, partial } => montecarlo::merge(&dirs, &out, force, partial),
        Command::Stream {
            scenario,
            listen,
            every,
            mode,
            reconnect_s,
            tables,
            bank,
        } => mode
            .parse::<ascent_track::Mode>()
            .map_err(|e| format!("--mode: {e}"))
            .and_then(|mode| {
                stream::run(stream::StreamArgs {
                    scenario: &scenario,
                    listen: listen.as_deref(),
                    every_s: every,
                    mode,
                    reconnect_s,
                    tables: &tables,
                    bank,
                })
            }),
        Command::Calibrate {
            runs,
            reference,
            time_bias,
            solver,
            out,
        } => calibrate::run(calibrate::Args {
            runs,
            reference,
            time_bias,
            solver,
            out,
            force,
        }),
        Command::Inspect { files } => inspect::run(&files),
        Command::Ephemeris {
            nav,
            from,
            to,
            step,
            sats,
        } => ephemeris::run(&nav, &from, &to, step, sats.as_deref()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}
