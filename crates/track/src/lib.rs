//! # ascent-track
//!
//! The one tracking pipeline: a nominal, stations and a receiver set-up
//! and measurements in; stage-1 editing, the fusion filter with every
//! channel, a disposition for every measurement, the deviation every 10 s
//! and the first orbit out. `process`, `stream`, `demo` and Monte Carlo all
//! run it.
//!
//! Each mode has its own filter: radar uses 9 states (deviation position,
//! velocity and acceleration in SSK); loose adds the GNSS position bias (the
//! broadcast orbit and clock errors, nearly constant over a launch; 12
//! states); tight adds to that the receiver clock bias, drift and the
//! GLONASS − GPS offset (15 states).
#![forbid(unsafe_code)]

pub mod any;
pub mod channels;
pub mod config;
pub mod export;
pub mod files;
pub mod input;
pub mod output;
pub mod process;
pub mod records;
pub mod report;
pub mod run;
pub mod setup;
pub mod stage1;
pub mod stream;
pub mod tracker;
pub mod tuning;

pub use config::{GateChoice, Mode, TrackConfig};
pub use input::{Measurement, Payload};
pub use output::{Consistency, Timing, TrackOutput};
pub use run::{merge_by_time, track};
pub use setup::{GnssSetup, ReceiverModel, Setup};
pub use tracker::Tracker;

use thiserror::Error;

/// Why a tracking run could not be made.
#[derive(Debug, Error)]
pub enum TrackError {
    /// The filter refused its configuration or failed.
    #[error("filter: {0}")]
    Fusion(#[from] ascent_fusion::FusionError),
    /// The run asked for the nominal outside its table.
    #[error(transparent)]
    Outside(#[from] ascent_core::nominal::OutsideNominal),
}
