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
//! * [`imm`] — an interacting multiple model over process-noise levels;
//! * [`sensor`] — the one trait a sensor crate implements to feed a
//!   pipeline: channel keys, stage-1 checks, observations, channels;
//! * [`noise`] — measurement noise estimated from the innovations;
//! * [`epoch_test`] — the joint test of one epoch's measurements when the
//!   prior dominates them (acquisition, reacquisition);
//! * [`smoother`] — RTS over a recorded [`history::History`];
//! * [`consistency`] and [`chi2`] — NEES/NIS and χ² quantiles.
//!
//! # Example
//!
//! A 6-state filter of an absolute position and velocity, and a channel
//! that measures x. No nominal trajectory is needed: a channel that models
//! a deviation from one (radar, GNSS) takes it from
//! [`Context::with_nominal`].
//!
//! ```
//! use ascent_fusion::hifitime::{Duration, Epoch};
//! use ascent_fusion::nalgebra::{SMatrix, SVector};
//! use ascent_fusion::{Channel, ChannelError, Context, Filter, GateConfig, Kinematics,
//!     Linearization, Observation, ProcessModel, StateLayout};
//!
//! struct XFix;
//! impl Channel<6> for XFix {
//!     fn name(&self) -> &str { "x-fix" }
//!     fn linearize(&self, obs: &Observation, _: &Context<'_>, x: &SVector<f64, 6>,
//!                  out: &mut Linearization<6>) -> Result<(), ChannelError> {
//!         out.dim = 1;
//!         out.innovation[0] = obs.value[0] - x[0];
//!         out.h[(0, 0)] = 1.0;
//!         out.r[(0, 0)] = 25.0; // σ = 5 m
//!         Ok(())
//!     }
//! }
//!
//! let t0 = Epoch::from_gregorian_utc_at_midnight(2025, 6, 1);
//! let layout = StateLayout::PV;
//! let ctx = Context::new(&layout);
//!
//! let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.1 });
//! let p0 = SMatrix::<f64, 6, 6>::identity() * 100.0;
//! let mut filter = Filter::<6>::new(layout, model, t0, SVector::zeros(), p0)?;
//! let id = filter.add_channel(Box::new(XFix), GateConfig::default())?;
//!
//! let obs = Observation::full(t0 + Duration::from_seconds(1.0), &[12.0]);
//! let d = filter.process(id, &obs, &ctx);
//! assert!(d.is_used());
//! assert!(filter.state()[0] > 5.0 && filter.sigma()[0] < 5.0);
//! let gross = Observation::full(t0 + Duration::from_seconds(2.0), &[500.0]);
//! assert!(!filter.process(id, &gross, &ctx).is_used()); // outside 3σ: rejected
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]

pub mod channel;
pub mod chi2;
pub mod consistency;
pub mod dynamics;
pub mod epoch_test;
pub mod error;
pub mod filter;
pub mod gate;
pub mod guard;
pub mod history;
pub mod imm;
mod kinematics;
pub mod noise;
pub mod process;
pub mod sensor;
mod serde_form;
mod small_chol;
pub mod smoother;
pub mod state;
pub mod stats;
mod update;

// The crates this one's public types are made of, so that a user of this
// crate needs no version of them of their own (docs/guide.md, "From another
// workspace").
#[doc(no_inline)]
pub use ascent_core;
#[doc(no_inline)]
pub use hifitime;
#[doc(no_inline)]
pub use nalgebra;

pub use channel::{Channel, ChannelError, Context, Linearization, Observation, MAX_OBS_DIM};
pub use dynamics::Dynamics;
pub use error::FusionError;
pub use filter::Filter;
pub use gate::{ChannelId, Disposition, Gate, GateConfig, RejectReason};
pub use guard::{LockoutGuard, Recovery, RecoveryRule};
pub use history::History;
pub use imm::{moment_match, ModelVariant, MultipleModel, QuietChain};
pub use noise::NoiseAdaptation;
pub use process::{ClockModel, GaussMarkov, Kinematics, ProcessModel};
pub use sensor::{ChannelKey, Refusal, Sensor};
pub use smoother::{Smoothed, Smoother};
pub use state::StateLayout;
pub use stats::ChannelStats;
pub use update::is_spd;
