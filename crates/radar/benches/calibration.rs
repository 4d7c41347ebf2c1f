//! Station calibration's solve time against the number of flights and
//! parameters (issue 20): 8 stations, each seen on every flight for a
//! 200-row pass per component, time-tag bias per pass, so the parameters
//! are 3·8 + 8·F. `reduced` eliminates the per-pass block (Schur
//! complement, linear in F); `dense` factors the whole normal matrix with
//! faer (cubic in the parameters). One fit each (no row is rejected).
//!
//! `cargo bench -p ascent-radar --bench calibration`

#![allow(clippy::expect_used)]

use ascent_radar::calibration::{calibrate, BiasRow, CalibrationOptions, Solver, TimeBias};
use divan::{black_box, Bencher};
use rand::{Rng, SeedableRng};

const STATIONS: usize = 8;
const ROWS_PER_PASS: usize = 200;

fn main() {
    divan::main();
}

/// Rows with known biases, Gaussian noise and a pass-like rate.
fn rows(flights: usize) -> Vec<BiasRow> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut rows = Vec::with_capacity(flights * STATIONS * 3 * ROWS_PER_PASS);
    for flight in 0..flights {
        for station in 0..STATIONS {
            for k in 0..ROWS_PER_PASS {
                let phase = k as f64 / ROWS_PER_PASS as f64 - 0.5;
                for (component, sigma, rate) in [
                    (0, 60.0, 3000.0 * phase),
                    (1, 1.5e-3, 0.02),
                    (2, 1.5e-3, 0.01 * phase),
                ] {
                    let noise: f64 = rng.random_range(-1.0..1.0) * sigma;
                    rows.push(BiasRow {
                        station,
                        flight,
                        component,
                        residual: 0.5 * sigma + noise - rate * 0.01,
                        rate,
                        sigma,
                    });
                }
            }
        }
    }
    rows
}

fn options(solver: Solver) -> CalibrationOptions {
    CalibrationOptions {
        time_bias: TimeBias::PerPass,
        solver,
        max_fits: 1,
        ..CalibrationOptions::default()
    }
}

#[divan::bench(args = [10, 100, 1000, 5000], sample_count = 5)]
fn reduced(bencher: Bencher, flights: usize) {
    let rows = rows(flights);
    let names: Vec<String> = (0..STATIONS).map(|s| format!("S{s}")).collect();
    bencher
        .bench(|| calibrate(black_box(&rows), &names, &options(Solver::Reduced)).expect("solves"));
}

#[divan::bench(args = [10, 50, 100, 200, 400], sample_count = 3)]
fn dense(bencher: Bencher, flights: usize) {
    let rows = rows(flights);
    let names: Vec<String> = (0..STATIONS).map(|s| format!("S{s}")).collect();
    bencher.bench(|| calibrate(black_box(&rows), &names, &options(Solver::Dense)).expect("solves"));
}
