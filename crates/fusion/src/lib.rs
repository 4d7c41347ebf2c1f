//! # ascent-fusion
//!
//! One Kalman filter for every measurement channel (paper eq. 8–13), with
//! the paper's two-stage rejection applied per channel. The filter knows no
//! sensor: sensors plug in through [`channel::Channel`].
//!
//! * [`filter::Filter`] — the estimator over the deviation state
//!   ([`state::StateLayout`]), `const N` sized, no allocation per measurement;
//! * [`process`] and [`dynamics`] — process models (a), (b), (c);
//! * [`gate`] — per-channel rejection and the [`gate::Disposition`] every
//!   measurement ends with; [`guard`] — recovery from lock-out;
//! * [`smoother`] — RTS over a recorded [`history::History`];
//! * [`consistency`] and [`chi2`] — NEES/NIS and χ² quantiles.
#![forbid(unsafe_code)]

pub mod channel;
pub mod chi2;
pub mod consistency;
pub mod dynamics;
pub mod error;
pub mod filter;
pub mod gate;
pub mod guard;
pub mod history;
mod kinematics;
pub mod process;
pub mod smoother;
pub mod state;
pub mod stats;
mod update;

pub use channel::{Channel, ChannelError, Context, Linearization, Observation, MAX_OBS_DIM};
pub use dynamics::Dynamics;
pub use error::FusionError;
pub use filter::Filter;
pub use gate::{ChannelId, Disposition, Gate, GateConfig, RejectReason};
pub use guard::{LockoutGuard, Recovery, RecoveryRule};
pub use history::History;
pub use process::{ClockModel, Kinematics, ProcessModel};
pub use smoother::{Smoothed, Smoother};
pub use state::StateLayout;
pub use stats::ChannelStats;
pub use update::is_spd;
