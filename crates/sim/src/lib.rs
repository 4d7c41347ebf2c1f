//! # ascent-sim
//!
//! Simulation for Ascent: a 3-degree-of-freedom ascent model that gives the
//! default nominal trajectory and, with dispersed parameters, the truth;
//! the radar and GNSS receiver measurements of that truth. The studies
//! built on them (Monte Carlo, sweeps) are `ascent-study`'s.
//!
//! - [`scenario`]: everything one launch depends on, as TOML
//!   (`ascent scenario default`); [`scenario::Scenario::default`] is the
//!   brief's Soyuz-type launch from Baikonur with eight stations and GPS +
//!   GLONASS of 2020-06-25.
//! - [`launch`]: [`launch::Prepared`] targets a scenario's nominal once;
//!   [`launch::Prepared::simulate`] draws a launch from a seed and
//!   [`launch::Prepared::track`] runs the pipeline of `ascent-track` on it.
//! - [`export`]: a launch written as the files `ascent simulate` writes
//!   (nominal CSV, stations, radar CSV and TDM, RINEX, receiver solutions).
//! - [`ascent`], [`vehicle`], [`targeting`], [`dispersion`], [`atmosphere`],
//!   [`sensors`], [`stations`], [`gnss_data`]: the models underneath.
//!
//! One launch of a scenario changed in code, tracked radar only and
//! tightly coupled:
//!
//! ```
//! use ascent_sim::launch::Prepared;
//! use ascent_sim::scenario::Scenario;
//! use ascent_track::Mode;
//!
//! let mut scenario = Scenario::default();
//! scenario.gnss.lock_loss_s = 30.0; // a longer loss of lock at staging
//! scenario.validate()?;
//! let prepared = Prepared::new(&scenario)?;
//! let launch = prepared.simulate(1)?;
//! let radar = prepared.track(&launch, Mode::Radar, false)?;
//! let tight = prepared.track(&launch, Mode::Tight, false)?;
//! let err = |o: &ascent_track::TrackOutput| o.cutoff.position_error_m.unwrap_or(f64::NAN);
//! assert!(err(&tight) < err(&radar)); // metres against hundreds of metres
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Example: `cargo run --release -p ascent-sim --example process_tdm` (a
//! radar TDM processed against a nominal table); `docs/guide.md` walks
//! through the rest.
#![forbid(unsafe_code)]

pub mod ascent;
/// The standard atmosphere, now in `ascent_core` (the filter uses it too).
pub use ascent_core::atmosphere;
pub mod contingency;
pub mod dispersion;
pub mod export;
pub mod gnss_data;
pub mod launch;
pub mod observed;
pub mod scenario;
pub mod sensors;
pub mod stations;
pub mod targeting;
pub mod variation;
pub mod vehicle;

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
pub use ascent_track;
#[doc(no_inline)]
pub use hifitime;
#[doc(no_inline)]
pub use nalgebra;
