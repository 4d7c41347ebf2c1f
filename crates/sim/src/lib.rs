//! # ascent-sim
//!
//! Simulation for Ascent: a 3-degree-of-freedom ascent model that gives the
//! default nominal trajectory and, with dispersed parameters, the truth.
#![forbid(unsafe_code)]

pub mod ascent;
pub mod atmosphere;
pub mod dispersion;
pub mod export;
pub mod gnss_data;
pub mod launch;
pub mod montecarlo;
mod montecarlo_stats;
pub mod scenario;
pub mod sensors;
pub mod stations;
pub mod sweep;
pub mod targeting;
pub mod vehicle;
