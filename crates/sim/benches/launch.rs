//! The default launch per mode, tracking alone and end to end (issue 9;
//! Monte Carlo throughput is `ascent-study`'s `montecarlo` bench). One function per mode so that a profiler
//! can run one of them by name:
//!
//! `cargo bench -p ascent-sim --bench launch`
//! `cargo bench -p ascent-sim --bench launch -- track_tight` (one of them)

#![allow(clippy::expect_used)] // a benchmark of the default scenario: failing loudly is right

use ascent_sim::launch::{Launch, Prepared};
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

fn launch() -> &'static Launch {
    static L: OnceLock<Launch> = OnceLock::new();
    L.get_or_init(|| prepared().simulate(1).expect("launch"))
}

fn track(mode: Mode) -> usize {
    let p = prepared();
    p.track(launch(), mode, true)
        .expect("track")
        .counts
        .received
}

fn simulate_and_track(mode: Mode) -> usize {
    let p = prepared();
    let l = p.simulate(1).expect("launch");
    p.track(&l, mode, true).expect("track").counts.received
}

/// Tracking the default launch (seed 1), radar only: 9 states.
#[divan::bench(sample_count = 20, sample_size = 1)]
fn track_radar() -> usize {
    track(Mode::Radar)
}

/// Tracking the default launch, loose: 12 states, receiver fixes.
#[divan::bench(sample_count = 20, sample_size = 1)]
fn track_loose() -> usize {
    track(Mode::Loose)
}

/// Tracking the default launch, tight: 15 states, pseudoranges and rates.
#[divan::bench(sample_count = 20, sample_size = 1)]
fn track_tight() -> usize {
    track(Mode::Tight)
}

/// The full default launch in one mode: simulate (seed 1) and track.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn launch_radar() -> usize {
    simulate_and_track(Mode::Radar)
}

/// As `launch_radar`, loose.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn launch_loose() -> usize {
    simulate_and_track(Mode::Loose)
}

/// As `launch_radar`, tight.
#[divan::bench(sample_count = 5, sample_size = 1)]
fn launch_tight() -> usize {
    simulate_and_track(Mode::Tight)
}
