//! Monte Carlo throughput (issue 9): launches per second over rayon's pool.
//!
//! `cargo bench -p ascent-study --bench montecarlo`

#![allow(clippy::expect_used)] // a benchmark of the default scenario: failing loudly is right

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_study::montecarlo;
use ascent_track::Mode;
use std::sync::OnceLock;

fn main() {
    divan::main();
}

fn prepared() -> &'static Prepared {
    static P: OnceLock<Prepared> = OnceLock::new();
    P.get_or_init(|| Prepared::new(&Scenario::default()).expect("default scenario"))
}

/// Launches per Monte Carlo run (seeds 1..=8, every mode, rayon's pool):
/// divan's throughput column gives launches per second.
const MC_LAUNCHES: u64 = 8;

/// `ascent montecarlo --runs 8` without the files: 8 launches, 3 modes.
#[divan::bench(sample_count = 3, sample_size = 1, counter = divan::counter::ItemsCount::new(MC_LAUNCHES))]
fn montecarlo_8_launches() -> u64 {
    let acc = montecarlo::run(prepared(), 1..1 + MC_LAUNCHES, &Mode::ALL, &|| {});
    acc.seed_count()
}
