//! `Filter::restart_block`: a stationary block takes a new shape at its
//! steady covariance, the other states untouched; anything else is refused.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common::{liftoff, pva_clock_bias};
use ascent_fusion::state::BlockModel;
use ascent_fusion::{Filter, GaussMarkov, Kinematics, ProcessModel};
use nalgebra::{SMatrix, SVector};

const N: usize = 15;
const BIAS: usize = 12;
const RATIO: [f64; 3] = [0.5, 1.5, 0.8];

/// A filter with every state correlated with every other (P = D C D, C
/// with 0.3 off the diagonal) and a non-zero estimate.
fn correlated() -> Filter<N> {
    let d = SVector::<f64, N>::from_fn(|i, _| 1.0 + i as f64);
    let c = SMatrix::<f64, N, N>::from_fn(|i, j| if i == j { 1.0 } else { 0.3 });
    let p0 = SMatrix::from_diagonal(&d) * c * SMatrix::from_diagonal(&d);
    let x0 = SVector::<f64, N>::from_fn(|i, _| 0.1 * i as f64);
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    Filter::new(pva_clock_bias(), model, liftoff(), x0, p0).unwrap()
}

fn shaped(ratio: [f64; 3]) -> BlockModel {
    BlockModel::GaussMarkov3 {
        axes: GaussMarkov::axes(1.5, ratio, [900.0; 3]),
    }
}

#[test]
fn a_bias_restarts_at_its_new_steady_covariance() {
    let mut f = correlated();
    let (x_before, p_before) = (*f.state(), *f.covariance());
    f.restart_block("bias", shaped(RATIO)).unwrap();
    let (x, p) = (f.state(), f.covariance());
    for i in 0..N {
        for j in 0..N {
            let (ib, jb) = (i >= BIAS, j >= BIAS);
            let want = match (ib, jb) {
                (false, false) => p_before[(i, j)],
                (true, true) if i == j => (1.5_f64 * RATIO[i - BIAS]).powi(2),
                _ => 0.0,
            };
            assert_eq!(p[(i, j)], want, "P[{i},{j}]");
        }
        let want = if i >= BIAS { 0.0 } else { x_before[i] };
        assert_eq!(x[i], want, "x[{i}]");
    }
    // The process model now drives the new shape: at its steady
    // covariance the bias stays there (with the old σ of 2 m it would move
    // towards 4 m²).
    f.predict_to(liftoff() + hifitime::Duration::from_seconds(600.0))
        .unwrap();
    for (k, r) in RATIO.iter().enumerate() {
        let want = (1.5 * r).powi(2);
        let got = f.covariance()[(BIAS + k, BIAS + k)];
        assert!((got - want).abs() < 1e-9 * want, "{k}: {got} vs {want}");
    }
}

#[test]
fn only_a_stationary_block_of_the_same_size_restarts() {
    let mut f = correlated();
    let before = *f.covariance();
    assert!(f.restart_block("nothing", shaped([1.0; 3])).is_err());
    assert!(f.restart_block("clock", shaped([1.0; 3])).is_err());
    let offset = BlockModel::RandomWalk { q_per_s: 1.0 };
    assert!(f.restart_block("offset", offset).is_err());
    assert!(f.restart_block("bias", offset).is_err());
    assert!(f
        .restart_block("bias", shaped([1.0, f64::NAN, 1.0]))
        .is_err());
    assert_eq!(*f.covariance(), before);
}
