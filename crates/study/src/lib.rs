//! # ascent-study
//!
//! Fusion studies over many simulated launches (`ascent-sim`), each
//! tracked by the pipeline of `ascent-track`: how much GNSS improves on
//! radar alone, over thousands of launches or across a parameter.
//!
//! - [`montecarlo`]: launches in parallel, reduced to mergeable
//!   accumulators (shards merge to one run bit for bit; a run interrupted
//!   resumes), and the contract's `stats.json` ([`montecarlo::stats`]).
//! - [`sweep`]: one scenario key varied over a list of values, with a
//!   Monte Carlo at each.
//! - [`exact_sum`]: the exactly rounded sums that make the statistics
//!   independent of thread count and shard order.
//!
//! A small Monte Carlo of the default scenario, radar only:
//!
//! ```
//! use ascent_sim::launch::Prepared;
//! use ascent_sim::scenario::Scenario;
//! use ascent_study::montecarlo;
//! use ascent_track::Mode;
//!
//! let prepared = Prepared::new(&Scenario::default())?;
//! let acc = montecarlo::run(&prepared, 1..3, &[Mode::Radar], &|| {});
//! assert_eq!(acc.seed_count(), 2);
//! let stats = montecarlo::stats(&acc);
//! let radar = stats.mode(Mode::Radar).expect("radar was run");
//! assert_eq!(radar.runs, 2);
//! assert!(radar.nees.mean.is_some() && radar.cutoff.position_rms_m.is_some());
//! let file = stats.to_json(); // the contract's stats.json
//! assert_eq!(file["radar"]["runs"], 2);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Example: `cargo run --release -p ascent-study --example table6` (radar
//! against tight beside the paper's table 6).
#![forbid(unsafe_code)]

pub mod exact_sum;
pub mod montecarlo;
mod montecarlo_stats;
pub mod sweep;

// The crates this one's public types are made of (docs/guide.md, "From
// another workspace").
#[doc(no_inline)]
pub use ascent_sim;
#[doc(no_inline)]
pub use ascent_track;
