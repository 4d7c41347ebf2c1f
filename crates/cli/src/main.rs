//! The `ascent` command: parses arguments and calls the Ascent libraries.
//!
//! Exit codes (CONTRACT): 0 success; 1 bad input or a failed run, with
//! `error: FILE:LINE: what is wrong` on stderr; 2 bad command-line usage.
#![forbid(unsafe_code)]

mod demo;
mod ephemeris;
mod inspect;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Tracks a launch vehicle to orbit by fusing ground radar with GPS/GLONASS.
#[derive(Parser)]
#[command(name = "ascent", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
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
        /// Satellites, e.g. `G05,R12` (default: all GPS and GLONASS).
        #[arg(long)]
        sats: Option<String>,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Demo { out, seed } => demo::run(&out, seed),
        Command::Scenario { .. } => demo::print_default_scenario(),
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
