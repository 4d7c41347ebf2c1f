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
//! GLONASS − GPS offset (15 states), and a Galileo − GPS offset when the
//! receiver tracks Galileo (16). The layouts are
//! [`tuning::state_layout`]; the blocks are `ascent_gnss::blocks`.
//!
//! From memory, with no file: [`track`] runs a batch of [`Measurement`]s
//! (made with [`Measurement::radar`], [`Measurement::pseudorange`], …)
//! through a [`Setup`] (`Setup::new(nominal, stations, config)` and its
//! `with_gnss` / `with_truth`); [`Tracker`] takes them one at a time and
//! [`any::AnyTracker`] chooses the state size from the mode at run time.
//! `examples/outside/track-from-memory` is a whole program doing so.
//! After the flight, `Setup::with_smoothing` adds the RTS-smoothed
//! deviation at every report time ([`smoothing`], `TrackOutput::smoothed`).
//!
//! Recorded files through the pipeline (what `ascent process` does): a
//! nominal table, stations and radar measurements, radar only. Every
//! measurement ends with a disposition; lines that are not measurements
//! at all come back as notes naming `file:line`.
//!
//! ```
//! use ascent_track::process::{process_files, FileInputs};
//! use ascent_track::{Mode, ReceiverModel, TrackConfig};
//! let data = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../testdata");
//! let inputs = FileInputs {
//!     nominal: data.join("nominal/two_cubic_arcs_ssk.csv"),
//!     stations: data.join("radar/stations.csv"),
//!     radar: vec![data.join("radar/radar_small.csv")],
//!     ..FileInputs::default()
//! };
//! let out = process_files(&inputs, &[Mode::Radar], &TrackConfig::default(), &ReceiverModel::default())?;
//! let radar = &out.outputs[0];
//! let c = radar.counts;
//! assert_eq!(c.received, c.used + c.rejected_stage1 + c.rejected_stage2);
//! assert!(c.rejected_stage1 > 0); // the file's bad rows, each with its reason
//! assert!(!radar.deviations.is_empty()); // the deviation every 10 s
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]

pub mod acquisition;
pub mod any;
pub mod bank;
mod bias_shape;
mod bound;
pub mod calibrate;
pub mod channels;
pub mod config;
pub mod cutoff;
pub mod export;
pub mod feed;
pub mod files;
pub mod forces;
pub mod impact;
pub mod input;
pub mod latency;
pub mod output;
pub mod process;
pub mod pvt_csv;
pub mod records;
pub mod report;
pub mod run;
pub mod setup;
pub mod sink;
pub mod smoothing;
pub mod stage1;
pub mod stream;
pub mod swap;
pub mod tracker;
pub mod truth_csv;
pub mod tuning;

// The crates this one's public types are made of, so that a user of this
// crate needs no version of them of their own (docs/guide.md, "From another
// workspace").
#[doc(no_inline)]
pub use ascent_core;
#[doc(no_inline)]
pub use ascent_fusion;
#[doc(no_inline)]
pub use ascent_gnss;
#[doc(no_inline)]
pub use ascent_orbit;
#[doc(no_inline)]
pub use ascent_radar;
#[doc(no_inline)]
pub use hifitime;
#[doc(no_inline)]
pub use nalgebra;

pub use config::{BiasAxes, GateChoice, Mode, MotionModel, TrackConfig};
pub use input::{FixCovariance, GnssMeasurement, Measurement, Payload};
pub use output::{ChannelNis, Consistency, GuardRecovery, Timing, TrackOutput};
pub use run::{merge_by_time, track, track_modes};
pub use setup::{GnssSetup, ReceiverModel, Setup};
pub use sink::RowSink;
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
    /// A bank of tables with no table in it.
    #[error("a bank of nominal tables needs at least one table")]
    EmptyBank,
    /// A contingency table that cannot take over.
    #[error(transparent)]
    Swap(#[from] swap::SwapError),
    /// A sensor could not make one of its channels.
    #[error("sensor: {0}")]
    Sensor(#[from] ascent_fusion::Refusal),
    /// The run's rows could not be written ([`RowSink`]).
    #[error("writing the rows: {0}")]
    Rows(#[source] std::io::Error),
    /// A filter value its type allows but no run can use
    /// ([`TrackConfig::check`]).
    #[error("filter.{key} = {value}: must be {allowed}")]
    Value {
        /// The scenario key under `[filter]`.
        key: &'static str,
        /// The value given.
        value: f64,
        /// What it must be.
        allowed: &'static str,
    },
}
