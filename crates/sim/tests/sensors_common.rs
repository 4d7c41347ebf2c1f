//! The truth both sensor tests observe: the default ascent (Baikonur,
//! 2020-06-25T06:00:00 UTC, targeted to 200 × 240 km at 51.6°), flown as
//! `tests/ascent.rs` flies it, shared by the `sensors_*` modules.

#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use ascent_core::nominal::Nominal;
use ascent_sim::launch::targeted_ascent;
use ascent_sim::scenario::Scenario;
use std::sync::OnceLock;

/// Speed of light, m/s (SI definition).
pub const C: f64 = 299_792_458.0;

/// The truth table and the staging times (s from lift-off).
pub struct Flight {
    /// The truth table.
    pub truth: Nominal,
    /// Staging times, s from lift-off.
    pub staging_s: Vec<f64>,
}

/// The default ascent, flown once per test binary.
pub fn flight() -> &'static Flight {
    static F: OnceLock<Flight> = OnceLock::new();
    F.get_or_init(|| {
        let a = targeted_ascent(&Scenario::default()).unwrap();
        let f = a.fly().unwrap();
        Flight {
            truth: f.to_nominal(a.launch_site()).unwrap(),
            staging_s: (f.events.iter())
                .filter(|e| e.name.contains("separation"))
                .map(|e| e.t_s)
                .collect(),
        }
    })
}

/// Sample mean and standard deviation.
pub struct Stats {
    /// Sample size.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
}

/// Mean and (n − 1) standard deviation of `x`.
pub fn stats(x: &[f64]) -> Stats {
    let n = x.len();
    let mean = x.iter().sum::<f64>() / n as f64;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n.max(2) - 1) as f64;
    Stats {
        n,
        mean,
        std: var.sqrt(),
    }
}

/// Mean within 5 σ/√n of 0 and standard deviation within 5 % of σ (its
/// sampling error is σ/√(2n), about 1 % for the n asked for).
pub fn assert_noise(what: &str, s: &Stats, sigma: f64) {
    eprintln!(
        "{what}: n {} mean {:.4e} std {:.4e} (σ {sigma:e})",
        s.n, s.mean, s.std
    );
    assert!(s.n > 3000, "{what}: only {}", s.n);
    let bound = 5.0 * sigma / (s.n as f64).sqrt();
    assert!(
        s.mean.abs() < bound,
        "{what}: mean {} beyond {bound}",
        s.mean
    );
    assert!((s.std / sigma - 1.0).abs() < 0.05, "{what}: std {}", s.std);
}
