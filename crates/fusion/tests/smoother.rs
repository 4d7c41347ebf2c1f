//! The RTS smoother: never less certain than the filter, and equal to the
//! batch (whole-trajectory) least-squares solution of a linear problem.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{Context, Filter, Gate, GateConfig, Kinematics, ProcessModel, Smoother};
use common::{at, liftoff, sample_psd, toy_nominal, LinearChannel};
use nalgebra::{DMatrix, DVector, SMatrix, SVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 6;

#[test]
fn smoother_matches_batch_and_never_exceeds_the_filter_covariance() {
    let nominal = toy_nominal();
    let layout = StateLayout::PV;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.05 });
    let t0 = liftoff();
    let m0 = SVector::<f64, N>::from_column_slice(&[5.0, -3.0, 1.0, 0.1, 0.0, -0.2]);
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        100.0, 100.0, 100.0, 1.0, 1.0, 1.0,
    ]));
    let mut filter = Filter::<N>::new(layout, model, t0, m0, p0).unwrap();
    filter.record_history(64);
    let channel = LinearChannel::<N>::position(4.0);
    let h = channel.h.fixed_rows::<3>(0).into_owned();
    let r = channel.r().fixed_view::<3, 3>(0, 0).into_owned();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let (mut phi, mut q) = (SMatrix::zeros(), SMatrix::zeros());
    let mut truth = SVector::<f64, N>::zeros();
    let mut data = Vec::new();
    let mut t_prev = 0.0;
    for k in 1..=30 {
        let t = k as f64 * 1.0;
        model.discretize(&layout, t - t_prev, &mut phi, &mut q);
        truth = phi * truth + sample_psd(&q, &mut rng);
        data.push((t, channel.observe(at(t0, t), &truth, &mut rng)));
        t_prev = t;
    }
    let id = filter
        .add_channel(Box::new(channel), GateConfig { gate: Gate::Open })
        .unwrap();
    for (k, (t, obs)) in data.iter().enumerate() {
        assert!(filter.process(id, obs, &ctx).is_used());
        if k % 4 == 1 {
            // A prediction-only step between measurements.
            filter.predict_to(at(t0, t + 0.5)).unwrap();
        }
    }
    let history = filter.take_history().unwrap();
    let steps = history.steps.clone();
    let smoothed = Smoother::new(history).smooth().unwrap();
    assert_eq!(smoothed.len(), steps.len());

    // P_f − P_s ⪰ 0 at every epoch; equal at the last.
    for (s, f) in smoothed.iter().zip(&steps) {
        let diff = DMatrix::from_column_slice(N, N, (f.p_filt - s.p).as_slice());
        let min = diff.symmetric_eigenvalues().min();
        assert!(
            min >= -1e-9 * f.p_filt.norm(),
            "eigenvalue {min} at {}",
            s.epoch
        );
    }
    let last = smoothed.len() - 1;
    assert_eq!(smoothed[last].x, steps[last].x_filt);

    // Batch over every step's state: prior, dynamics and measurements.
    let k = steps.len();
    let dim = k * N;
    let mut info = DMatrix::<f64>::zeros(dim, dim);
    let mut rhs = DVector::<f64>::zeros(dim);
    let add_block = |info: &mut DMatrix<f64>, i: usize, j: usize, b: &SMatrix<f64, N, N>| {
        let mut v = info.view_mut((i * N, j * N), (N, N));
        v += b;
    };
    let p0_inv = p0.try_inverse().unwrap();
    add_block(&mut info, 0, 0, &p0_inv);
    rhs.rows_mut(0, N).copy_from(&(p0_inv * m0));
    for i in 1..k {
        let dt = (steps[i].epoch - steps[i - 1].epoch).to_seconds();
        model.discretize(&layout, dt, &mut phi, &mut q);
        let q_inv = q.try_inverse().unwrap();
        add_block(&mut info, i, i, &q_inv);
        add_block(&mut info, i - 1, i - 1, &(phi.transpose() * q_inv * phi));
        add_block(&mut info, i, i - 1, &(-q_inv * phi));
        add_block(&mut info, i - 1, i, &(-phi.transpose() * q_inv));
    }
    let r_inv = r.try_inverse().unwrap();
    for (_, obs) in &data {
        let i = steps.iter().position(|s| s.epoch == obs.epoch).unwrap();
        let z = obs.value.fixed_rows::<3>(0).into_owned();
        add_block(&mut info, i, i, &(h.transpose() * r_inv * h));
        let mut seg = rhs.rows_mut(i * N, N);
        seg += h.transpose() * r_inv * z;
    }
    let chol = info.cholesky().unwrap();
    let x_batch = chol.solve(&rhs);
    let p_batch = chol.inverse();
    let mut worst = (0.0f64, 0.0f64);
    for (i, s) in smoothed.iter().enumerate() {
        let xb = x_batch.rows(i * N, N);
        let pb = p_batch.view((i * N, i * N), (N, N));
        let dx = (s.x - xb).norm() / xb.norm().max(1.0);
        let dp = (s.p - pb).norm() / pb.norm();
        worst = (worst.0.max(dx), worst.1.max(dp));
    }
    println!(
        "smoother vs batch over {k} steps: max relative dx {:.1e}, dP {:.1e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-8 && worst.1 < 1e-8);
}

#[test]
fn empty_history_is_an_error() {
    let s = Smoother::<6>::new(ascent_fusion::History::default()).smooth();
    assert!(s.is_err());
}

/// The smoothed histories of a filter changed at t = 2 s by `change` and
/// of one started afresh there from the changed estimate, both then fed
/// the same position fixes of a still truth at 3–20 s (every step of both
/// is smoothed; the first holds t = 0, 1 and 2 s before the data).
fn changed_and_fresh(change: impl FnOnce(&mut Filter<N>)) -> [Vec<ascent_fusion::Smoothed<N>>; 2] {
    let nominal = toy_nominal();
    let layout = StateLayout::PV;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.05 });
    let t0 = liftoff();
    let p0 = SMatrix::<f64, N, N>::identity() * 4.0;
    let mut filter = Filter::<N>::new(layout, model, t0, SVector::zeros(), p0).unwrap();
    filter.record_history(64);
    let channel = LinearChannel::<N>::position(4.0);
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let truth = SVector::<f64, N>::from_column_slice(&[40.0, -25.0, 10.0, 0.0, 0.0, 0.0]);
    let data: Vec<_> = (3..=20)
        .map(|k| channel.observe(at(t0, k as f64), &truth, &mut rng))
        .collect();
    let id = filter
        .add_channel(
            Box::new(LinearChannel::<N>::position(4.0)),
            GateConfig { gate: Gate::Open },
        )
        .unwrap();
    filter.predict_to(at(t0, 1.0)).unwrap();
    filter.predict_to(at(t0, 2.0)).unwrap();
    change(&mut filter);
    let (x, p) = (*filter.state(), *filter.covariance());
    let mut fresh = Filter::<N>::new(layout, model, at(t0, 2.0), x, p).unwrap();
    fresh.record_history(64);
    let fresh_id = fresh
        .add_channel(Box::new(channel), GateConfig { gate: Gate::Open })
        .unwrap();
    for obs in &data {
        assert!(filter.process(id, obs, &ctx).is_used());
        assert!(fresh.process(fresh_id, obs, &ctx).is_used());
    }
    assert_eq!(filter.state(), fresh.state());
    let history = filter.take_history().unwrap();
    let at_2 = &history.steps[2];
    assert_eq!((at_2.epoch, at_2.x_filt, at_2.p_filt), (at(t0, 2.0), x, p));
    let whole = Smoother::new(history).smooth().unwrap();
    let tail = Smoother::new(fresh.take_history().unwrap())
        .smooth()
        .unwrap();
    assert_eq!(whole.len(), 3 + data.len(), "t = 0, 1, 2 and every datum");
    for (w, f) in whole[2..].iter().zip(&tail) {
        assert_eq!(w.epoch, f.epoch);
        assert!((w.x - f.x).norm() < 1e-9 * f.x.norm().max(1.0));
        assert!((w.p - f.p).norm() < 1e-9 * f.p.norm());
    }
    [whole, tail]
}

/// A prior widened mid-run (`Filter::widen`, as acquisition does) stays in
/// the history as process noise at its epoch: the smoother runs across it,
/// and from there on agrees with a filter started afresh from the widened
/// prior (the data before it say nothing the widened prior does not).
#[test]
fn widening_keeps_the_history_and_acts_as_a_fresh_prior() {
    let [whole, _] = changed_and_fresh(|filter| {
        let widened = filter.covariance() * 400.0;
        filter.widen(widened).unwrap();
        assert_eq!(*filter.covariance(), widened);
    });
    // Back across the widening the data pass only in the ratio of the
    // priors: x̂ˢ(0) ≈ Φ⁻¹ x̂ˢ(2) / 400 when Q is small beside P.
    for k in 0..3 {
        let (early, late) = (whole[0].x[k], whole[2].x[k] - 2.0 * whole[2].x[k + 3]);
        let ratio = early / late;
        assert!(
            (1.0 / 800.0..1.0 / 200.0).contains(&ratio),
            "axis {k}: {early} / {late}"
        );
    }
}

/// An estimate replaced mid-run (`Filter::replace_estimate`, acquisition's
/// mixture of two explanations) is that epoch's filtered estimate in the
/// history; from there on filter and smoother agree with a filter started
/// afresh from it (`changed_and_fresh` asserts both). A covariance that is
/// not positive definite is refused and the filter left as it was.
#[test]
fn a_replaced_estimate_is_the_epochs_filtered_one() {
    changed_and_fresh(|filter| {
        let x = SVector::<f64, N>::from_column_slice(&[20.0, -12.0, 5.0, 0.5, 0.0, 0.0]);
        let p = SMatrix::<f64, N, N>::identity() * 300.0;
        let before = (*filter.state(), *filter.covariance());
        let mut indefinite = p;
        indefinite[(0, 0)] = -1.0;
        assert!(filter.replace_estimate(x, indefinite).is_err());
        assert_eq!((*filter.state(), *filter.covariance()), before);
        filter.replace_estimate(x, p).unwrap();
        assert_eq!((*filter.state(), *filter.covariance()), (x, p));
    });
}
