//! The `ascent` command: parses arguments and calls the Ascent libraries.
//!
//! Exit codes (CONTRACT): 0 success; 1 bad input or a failed run, with
//! `error: FILE:LINE: what is wrong` on stderr; 2 bad command-line usage.
#![forbid(unsafe_code)]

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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Inspect { files } => inspect::run(&files),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("error: {message}");
            ExitCode::from(1)
        }
    }
}
