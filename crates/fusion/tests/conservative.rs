//! How conservative a filter is when its process noise exceeds the truth's.
//!
//! A filter whose modelled process noise q is far above the truth's does
//! not report a variance too large by the ratio of the two: its error is
//! then measurement noise passed through its own gain, and the ratio of
//! that error's variance to P is fixed by the model's structure, not by q.
//! For a random-walk acceleration (white jerk) observed in position, on a
//! truth of constant acceleration, the steady ratios are 0.84 / 0.50 / 0.17
//! (position / velocity / acceleration) whatever q, to 0.01 over
//! q = 1e-4 … 1e-2 m²/s⁵ here: a 6-axis NEES of
//! 3 × (0.84 + 0.50) = 4.0 against its χ² mean of 6. That is the floor a
//! robust radar filter sits on over flights quieter than its model
//! (docs/fusion.md, "Session 28").
//!
//! The reference is independent of the filter: the Riccati and Lyapunov
//! recursions of the one-axis problem, iterated here to steady state.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{Context, Filter, GateConfig, Kinematics, ProcessModel};
use common::{at, liftoff, sample_gaussian, LinearChannel};
use nalgebra::{Matrix1x3, Matrix3, SMatrix, SVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 9;
const DT_S: f64 = 0.5;
const SIGMA_M: f64 = 50.0;
const STEPS: usize = 600;
/// Steady state is reached well before this step (the gain's time scale
/// is (R/q)^(1/6) ≈ 8 s at q = 1e-2, 17 s at 1e-4).
const SETTLED: usize = 300;
const RUNS: u64 = 40;
/// The truth's constant acceleration, m/s².
const ACCELERATION_MPS2: [f64; 3] = [0.3, -0.2, 0.1];

/// One axis of the problem: Φ, and Q of white jerk of density q over DT_S
/// (entry (i, j) is q·t^(a+b+1) / ((a+b+1)·a!·b!), a = 2 − i, b = 2 − j).
fn axis(q: f64) -> (Matrix3<f64>, Matrix3<f64>) {
    let t = DT_S;
    let phi = Matrix3::new(1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0);
    let factorial = [1.0, 1.0, 2.0];
    let qd = Matrix3::from_fn(|i, j| {
        let (a, b) = (2 - i, 2 - j);
        let k = (a + b + 1) as f64;
        q * t.powf(k) / (k * factorial[a] * factorial[b])
    });
    (phi, qd)
}

/// The steady ratio diag(Σ) / diag(P): P the filter's own covariance
/// (Riccati), Σ its error's on a truth without process noise (Lyapunov).
fn expected_ratio(q: f64) -> Vector3<f64> {
    let (phi, qd) = axis(q);
    let h = Matrix1x3::new(1.0, 0.0, 0.0);
    let r = SIGMA_M * SIGMA_M;
    let mut p = Matrix3::identity() * 1e4;
    let mut gain = Vector3::zeros();
    for _ in 0..20_000 {
        let predicted = phi * p * phi.transpose() + qd;
        gain = predicted * h.transpose() / ((h * predicted * h.transpose())[0] + r);
        p = (Matrix3::identity() - gain * h) * predicted;
    }
    let a = Matrix3::identity() - gain * h;
    let mut sigma = Matrix3::zeros();
    for _ in 0..20_000 {
        sigma = a * phi * sigma * phi.transpose() * a.transpose() + gain * gain.transpose() * r;
    }
    sigma.diagonal().component_div(&p.diagonal())
}

/// Per-axis mean of (error/σ)² after SETTLED, over RUNS runs and the three
/// axes: position, velocity, acceleration.
fn measured_ratio(q: f64) -> Vector3<f64> {
    let layout = StateLayout::PVA;
    let ctx = Context::new(&layout);
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: q });
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        1e4, 1e4, 1e4, 100.0, 100.0, 100.0, 1.0, 1.0, 1.0,
    ]));
    let (mut sum, mut n) = (Vector3::zeros(), 0.0);
    for seed in 1..=RUNS {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut truth = sample_gaussian(&p0, &mut rng);
        for k in 0..3 {
            truth[6 + k] = ACCELERATION_MPS2[k];
        }
        let mut filter = Filter::<N>::new(layout, model, liftoff(), SVector::zeros(), p0).unwrap();
        filter.set_guard(None);
        let sensor = LinearChannel::<N>::position(SIGMA_M);
        let id = filter
            .add_channel(
                Box::new(LinearChannel::<N>::position(SIGMA_M)),
                // No gate to speak of: the reference has none.
                GateConfig::component(1e6),
            )
            .unwrap();
        let (phi, _) = axis(q);
        for step in 1..=STEPS {
            for k in 0..3 {
                let s = Vector3::new(truth[k], truth[3 + k], truth[6 + k]);
                let next = phi * s;
                (truth[k], truth[3 + k], truth[6 + k]) = (next[0], next[1], next[2]);
            }
            let obs = sensor.observe(at(liftoff(), step as f64 * DT_S), &truth, &mut rng);
            assert!(filter.process(id, &obs, &ctx).is_used());
            if step > SETTLED {
                let (x, p) = (filter.state(), filter.covariance());
                for k in 0..3 {
                    for (d, i) in [k, 3 + k, 6 + k].into_iter().enumerate() {
                        sum[d] += (x[i] - truth[i]).powi(2) / p[(i, i)];
                    }
                }
                n += 3.0;
            }
        }
    }
    sum / n
}

#[test]
fn a_filter_noisier_than_its_truth_is_conservative_by_a_ratio_q_does_not_set() {
    for q in [1e-4, 1e-2] {
        let expected = expected_ratio(q);
        let measured = measured_ratio(q);
        eprintln!(
            "q {q:e} m²/s⁵: (error/σ)² position / velocity / acceleration {:.3} / {:.3} / {:.3}, \
             theory {:.3} / {:.3} / {:.3}",
            measured[0], measured[1], measured[2], expected[0], expected[1], expected[2]
        );
        // The floor itself, as quoted above.
        assert!((expected[0] - 0.84).abs() < 0.01, "{expected}");
        assert!((expected[1] - 0.50).abs() < 0.015, "{expected}");
        for d in 0..3 {
            assert!(
                (measured[d] / expected[d] - 1.0).abs() < 0.06,
                "axis {d}: {measured} vs {expected}"
            );
        }
    }
}
