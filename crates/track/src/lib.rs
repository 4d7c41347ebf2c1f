//! # ascent-track
//!
//! The one tracking pipeline: a nominal, stations and a receiver set-up
//! and measurements in; stage-1 editing, the fusion filter with every
//! channel, a disposition for every measurement, the deviation every 10 s
//! and the first orbit out. `process`, `stream`, `demo` and Monte Carlo all
//! run it.
#![forbid(unsafe_code)]

pub mod config;
pub mod input;
pub mod output;
pub mod records;

pub use config::{GateChoice, Mode, TrackConfig};
pub use input::{Measurement, Payload};
pub use output::{Consistency, Timing, TrackOutput};
