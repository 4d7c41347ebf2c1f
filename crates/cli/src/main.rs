//! The `ascent` command: parses arguments and calls the Ascent libraries.
//!
//! Exit codes (CONTRACT): 0 success; 1 bad input or a failed run, with
//! `error: FILE:LINE: what is wrong` on stderr; 2 bad command-line usage.
#![forbid(unsafe_code)]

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
