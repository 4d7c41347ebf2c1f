//! The whole default launch: simulation and tracking in the three modes
//! (what `ascent demo` does before writing files), and its pieces.
//!
//! `cargo bench -p ascent-sim --bench demo`

#![allow(clippy::expect_used)] // a benchmark of the default scenario: failing loudly is right

use ascent_sim::launch::Prepared;
use ascent_sim::scenario::Scenario;
use ascent_track::Mode;
use std::sync::OnceLock;

fn main() {
    divan::main();
}

fn prepared() -> &'static Prepared {
    static P: OnceLock<Prepared> = OnceLock::new();
    P.get_or_init(|| Prepared::new(&Scenario::default()).expect("default scenario"))
}

/// Targeting the nominal and loading the GNSS data (once per scenario).
#[divan::bench(sample_count = 5, sample_size = 1)]
fn prepare_default_scenario() -> Prepared {
    Prepared::new(&Scenario::default()).expect("default scenario")
}

/// One dispersed flight and all its radar and GNSS measurements.
#[divan::bench(sample_count = 10, sample_size = 1)]
fn simulate_one_launch() -> usize {
    prepared().simulate(1).expect("launch").measurements.len()
}

/// Tracking one launch in each mode (records kept, as the demo does).
#[divan::bench(args = [Mode::Radar, Mode::Loose, Mode::Tight], sample_count = 10, sample_size = 1)]
fn track_one_launch(bencher: divan::Bencher, mode: Mode) {
    let p = prepared();
    let launch = p.simulate(1).expect("launch");
    bencher.bench(|| p.track(&launch, mode, true).expect("track").counts.received);
}

/// The demo's computation end to end: prepare, simulate, three modes.
#[divan::bench(sample_count = 3, sample_size = 1)]
fn demo_without_files() -> usize {
    let p = Prepared::new(&Scenario::default()).expect("default scenario");
    let launch = p.simulate(1).expect("launch");
    Mode::ALL
        .iter()
        .map(|&m| p.track(&launch, m, true).expect("track").counts.received)
        .sum()
}
