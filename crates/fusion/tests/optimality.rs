//! The filter against closed-form optimal estimates of linear problems.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{Context, Filter, Gate, GateConfig, Kinematics, ProcessModel};
use common::{at, liftoff, pva_clock, toy_nominal, LinearChannel};
use nalgebra::{Cholesky, SMatrix, SVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const OPEN: GateConfig = GateConfig { gate: Gate::Open };

/// A deterministic (q = 0) constant-velocity state measured in position:
/// the filter's final estimate equals the batch weighted least squares with
/// the same prior, propagated to the final epoch.
#[test]
fn static_state_matches_batch_weighted_least_squares() {
    let nominal = toy_nominal();
    let layout = StateLayout::PV;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.0 });
    let t0 = liftoff();
    let x0_prior = SVector::<f64, 6>::from_column_slice(&[10.0, -5.0, 3.0, 1.0, 0.5, -0.2]);
    let p0 = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::from_column_slice(&[
        1e4, 1e4, 1e4, 100.0, 100.0, 100.0,
    ]));
    let truth0 = SVector::<f64, 6>::from_column_slice(&[40.0, -80.0, 20.0, 3.0, -2.0, 1.0]);
    let mut filter = Filter::<6>::new(layout, model, t0, x0_prior, p0).unwrap();
    let channel = LinearChannel::<6>::position(5.0);
    let (h, r) = (
        channel.h.fixed_rows::<3>(0).into_owned(),
        channel.r().fixed_view::<3, 3>(0, 0).into_owned(),
    );
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut observations = Vec::new();
    for k in 1..=50 {
        let t = k as f64 * 2.0;
        let truth = transition(t) * truth0;
        observations.push((t, channel.observe(at(t0, t), &truth, &mut rng)));
    }
    let id = filter.add_channel(Box::new(channel), OPEN).unwrap();
    for (_, obs) in &observations {
        assert!(filter.process(id, obs, &ctx).is_used());
    }
    // Batch: information form about x(t0), propagated to the last epoch.
    let r_inv = r.try_inverse().unwrap();
    let mut info = p0.try_inverse().unwrap();
    let mut rhs = info * x0_prior;
    for (t, obs) in &observations {
        let hk = h * transition(*t);
        let z = obs.value.fixed_rows::<3>(0).into_owned();
        info += hk.transpose() * r_inv * hk;
        rhs += hk.transpose() * r_inv * z;
    }
    let chol = Cholesky::new(info).unwrap();
    let x0_hat = chol.solve(&rhs);
    let phi = transition(100.0);
    let x_batch = phi * x0_hat;
    let p_batch = phi * chol.inverse() * phi.transpose();
    let dx = (filter.state() - x_batch).norm() / x_batch.norm();
    let dp = (filter.covariance() - p_batch).norm() / p_batch.norm();
    assert!(
        dx < 1e-9 && dp < 1e-9,
        "relative differences x {dx:e}, P {dp:e}"
    );
}

fn transition(t: f64) -> SMatrix<f64, 6, 6> {
    let mut phi = SMatrix::<f64, 6, 6>::identity();
    for k in 0..3 {
        phi[(k, 3 + k)] = t;
    }
    phi
}

/// A scalar random walk (the GLONASS − GPS offset state) measured directly
/// converges to the analytic steady state of the Riccati equation:
/// P⁻ = (qT + √(q²T² + 4qTR))/2, P⁺ = P⁻R/(P⁻ + R).
#[test]
fn scalar_random_walk_reaches_the_riccati_steady_state() {
    let nominal = toy_nominal();
    let (q, dt, sigma) = (0.5, 2.0, 3.0);
    let layout = pva_clock(q);
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let t0 = liftoff();
    let p0 = SMatrix::<f64, 12, 12>::identity() * 100.0;
    let mut filter = Filter::<12>::new(layout, model, t0, SVector::zeros(), p0).unwrap();
    let g = layout.block("offset").unwrap();
    let channel = LinearChannel::<12>::scalar(g, sigma);
    let id = filter.add_channel(Box::new(channel), OPEN).unwrap();
    for k in 1..=200 {
        let obs = ascent_fusion::Observation::full(at(t0, k as f64 * dt), &[0.7]);
        assert!(filter.process(id, &obs, &ctx).is_used());
    }
    let (qt, rr) = (q * dt, sigma * sigma);
    let p_minus = 0.5 * (qt + (qt * qt + 4.0 * qt * rr).sqrt());
    let p_plus = p_minus * rr / (p_minus + rr);
    let got = filter.covariance()[(g, g)];
    assert!(
        (got - p_plus).abs() < 1e-12 * p_plus,
        "P⁺ = {got}, Riccati {p_plus}"
    );
    // The other states are unaffected by this channel: still their priors grown by Q.
    assert!(filter.covariance()[(g, 0)].abs() < 1e-15);
}

/// The prediction-error decomposition: the dispositions' log-likelihoods
/// summed over a run are ln N(z; H x̄, S) of all measurements at once, S
/// the covariance of the stacked measurements of a deterministic
/// constant-velocity state (per axis S_ij = σr² + tᵢtⱼσv² + δᵢⱼσ²), up to
/// the (3n/2)·ln 2π the dispositions leave out.
#[test]
fn log_likelihoods_sum_to_the_batch_density() {
    let nominal = toy_nominal();
    let layout = StateLayout::PV;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.0 });
    let (sigma_r, sigma_v, sigma) = (100.0, 10.0, 5.0);
    let p0 = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::from_column_slice(&[
        sigma_r * sigma_r,
        sigma_r * sigma_r,
        sigma_r * sigma_r,
        sigma_v * sigma_v,
        sigma_v * sigma_v,
        sigma_v * sigma_v,
    ]));
    let t0 = liftoff();
    let mut filter = Filter::<6>::new(layout, model, t0, SVector::zeros(), p0).unwrap();
    let channel = LinearChannel::<6>::position(sigma);
    let truth0 = SVector::<f64, 6>::from_column_slice(&[40.0, -80.0, 20.0, 3.0, -2.0, 1.0]);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let times: Vec<f64> = (1..=20).map(|k| k as f64 * 3.0).collect();
    let obs: Vec<_> = times
        .iter()
        .map(|&t| channel.observe(at(t0, t), &(transition(t) * truth0), &mut rng))
        .collect();
    let id = filter.add_channel(Box::new(channel), OPEN).unwrap();
    let summed: f64 = obs
        .iter()
        .map(|o| filter.process(id, o, &ctx).log_likelihood)
        .sum();
    let n = times.len();
    let batch: f64 = (0..3)
        .map(|axis| {
            let s = nalgebra::DMatrix::from_fn(n, n, |i, j| {
                sigma_r * sigma_r
                    + times[i] * times[j] * sigma_v * sigma_v
                    + if i == j { sigma * sigma } else { 0.0 }
            });
            let z = nalgebra::DVector::from_fn(n, |i, _| obs[i].value[axis]);
            let chol = nalgebra::Cholesky::new(s).unwrap();
            let ln_det: f64 = chol.l().diagonal().iter().map(|d| 2.0 * d.ln()).sum();
            -0.5 * (z.dot(&chol.solve(&z)) + ln_det)
        })
        .sum();
    assert!(
        (summed - batch).abs() < 1e-8 * batch.abs(),
        "sequential {summed}, batch {batch}"
    );
}
