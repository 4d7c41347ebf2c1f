//! Property (issue #10): the covariance stays symmetric positive definite
//! through any sequence of predicts and updates, extreme values included,
//! and every update either is used or is rejected cleanly (x and P
//! unchanged, no NaN anywhere).
//!
//! Random sequences of 1–40 steps on the 9-state PVA filter: predicts over
//! dt from 1 ns to 10⁴ s; updates of 1–6 rows with random, partly sparse H
//! (entries up to 10³ in size) and R from 10⁻⁶ to 10¹² (σ from 10⁻³ to 10⁶),
//! innovations within 2σ of R or gross (10³ σ); initial σ from 10⁻¹ to 10³
//! with random correlations; random-walk or Gauss–Markov acceleration.
//!
//! The property holds with each row's σ floored at 10⁻⁵ of its prior σ
//! (H P Hᵀ / R ≤ 10¹⁰ per update), and — since the predict restores
//! definiteness lost to rounding — without the floor and with initial σ
//! spread over 10⁻² … 10⁵ too (the last two tests: both failed before).
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{
    Channel, ChannelError, Context, Filter, GateConfig, Kinematics, Linearization, Observation,
    ProcessModel,
};
use common::{liftoff, toy_nominal};
use nalgebra::{SMatrix, SVector};
use proptest::prelude::*;

const N: usize = 9;

/// z = H x + η with the H and R of one step.
struct Rows {
    h: Vec<[f64; N]>,
    sigma: Vec<f64>,
}

impl Channel<N> for Rows {
    fn name(&self) -> &str {
        "rows"
    }

    fn linearize(
        &self,
        obs: &Observation,
        _ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        out.dim = self.h.len();
        for (i, row) in self.h.iter().enumerate() {
            let predicted: f64 = row.iter().zip(x.iter()).map(|(h, x)| h * x).sum();
            out.component[i] = i as u8;
            out.innovation[i] = obs.value[i] - predicted;
            for (j, h) in row.iter().enumerate() {
                out.h[(i, j)] = *h;
            }
            out.r[(i, i)] = self.sigma[i] * self.sigma[i];
        }
        Ok(())
    }
}

#[derive(Debug, Clone)]
enum Step {
    Predict {
        dt_s: f64,
    },
    Update {
        h: Vec<[f64; N]>,
        sigma: Vec<f64>,
        /// Innovation in σ of R per row.
        offset: Vec<f64>,
    },
}

fn log_uniform(lo_exp: f64, hi_exp: f64) -> impl Strategy<Value = f64> {
    (lo_exp..hi_exp).prop_map(|e| 10f64.powf(e))
}

fn dt() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(1e-9),
        log_uniform(-6.0, -2.0),
        log_uniform(-2.0, 1.5),
        log_uniform(1.5, 4.0),
    ]
}

fn h_entry() -> impl Strategy<Value = f64> {
    prop_oneof![
        2 => Just(0.0),
        3 => (-1.0..1.0f64, -3i32..=3).prop_map(|(m, e)| m * 10f64.powi(e)),
    ]
}

fn update() -> impl Strategy<Value = Step> {
    (1usize..=6)
        .prop_flat_map(|m| {
            (
                prop::collection::vec(prop::array::uniform9(h_entry()), m),
                prop::collection::vec(log_uniform(-3.0, 6.0), m),
                prop::collection::vec(
                    prop_oneof![9 => -2.0..2.0f64, 1 => Just(1e3), 1 => Just(-1e3)],
                    m,
                ),
            )
        })
        .prop_map(|(mut h, sigma, offset)| {
            // A row of zeros is a measurement of nothing; keep one entry.
            for row in &mut h {
                if row.iter().all(|v| *v == 0.0) {
                    row[0] = 1.0;
                }
            }
            Step::Update { h, sigma, offset }
        })
}

fn step() -> impl Strategy<Value = Step> {
    prop_oneof![dt().prop_map(|dt_s| Step::Predict { dt_s }), update()]
}

fn model() -> impl Strategy<Value = ProcessModel> {
    prop_oneof![
        log_uniform(-8.0, 2.0).prop_map(|q| Kinematics::RandomWalkAcceleration { q_m2ps5: q }),
        (log_uniform(0.0, 3.0), log_uniform(-3.0, 1.0)).prop_map(|(tau_s, sigma_mps2)| {
            Kinematics::GaussMarkovAcceleration { tau_s, sigma_mps2 }
        }),
    ]
    .prop_map(ProcessModel::new)
}

/// An SPD P0 = S C S: σ from 10^lo to 10^hi per state, C a random
/// correlation.
fn p0(lo: f64, hi: f64) -> impl Strategy<Value = SMatrix<f64, N, N>> {
    (
        prop::array::uniform9(log_uniform(lo, hi)),
        prop::collection::vec(-1.0..1.0f64, N * N),
    )
        .prop_map(|(s, a)| {
            let a = SMatrix::<f64, N, N>::from_column_slice(&a);
            let mut c = a * a.transpose() + SMatrix::identity() * 0.1;
            let d = c.diagonal().map(f64::sqrt);
            for i in 0..N {
                for j in 0..N {
                    c[(i, j)] *= s[i] * s[j] / (d[i] * d[j]);
                }
            }
            (c + c.transpose()) * 0.5
        })
}

/// Symmetric to 1e-12 of the diagonal scale, finite, positive definite:
/// Cholesky succeeds, and no eigenvalue of the correlation matrix is below
/// −N ε λ_max (the eigensolver's own rounding: at the extremes the
/// correlation matrix reaches λ_min/λ_max ≈ 10⁻¹⁶ and the computed λ_min
/// can come out at −10⁻¹⁶ while Cholesky succeeds).
fn check_spd(p: &SMatrix<f64, N, N>, what: &str) -> Result<(), TestCaseError> {
    prop_assert!(p.iter().all(|v| v.is_finite()), "{what}: P not finite");
    let d = p.diagonal();
    prop_assert!(d.iter().all(|v| *v > 0.0), "{what}: diagonal {d:?}");
    for i in 0..N {
        for j in 0..i {
            let scale = (d[i] * d[j]).sqrt();
            prop_assert!(
                (p[(i, j)] - p[(j, i)]).abs() <= 1e-12 * scale,
                "{what}: P not symmetric at ({i}, {j})"
            );
        }
    }
    prop_assert!(nalgebra::Cholesky::new(*p).is_some(), "{what}: no Cholesky");
    let inv_s = d.map(|v| 1.0 / v.sqrt());
    let corr = SMatrix::<f64, N, N>::from_fn(|i, j| p[(i, j)] * inv_s[i] * inv_s[j]);
    let eig = corr.symmetric_eigenvalues();
    let (min, max) = (eig.min(), eig.max());
    let floor = -(N as f64) * f64::EPSILON * max;
    prop_assert!(
        min > floor,
        "{what}: smallest correlation eigenvalue {min} (largest {max})"
    );
    Ok(())
}

fn run(
    model: ProcessModel,
    p0: SMatrix<f64, N, N>,
    steps: &[Step],
    r_floor: f64,
) -> Result<(), TestCaseError> {
    let nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let t0 = liftoff() + hifitime::Duration::from_seconds(10.0);
    let mut filter = Filter::<N>::new(layout, model, t0, SVector::zeros(), p0).unwrap();
    // Rejections must leave the filter as it was: no guard inflation.
    filter.set_guard(None);
    check_spd(filter.covariance(), "initial")?;
    for (k, s) in steps.iter().enumerate() {
        let (x0, p0) = (*filter.state(), *filter.covariance());
        match s {
            Step::Predict { dt_s } => {
                let epoch = filter.epoch() + hifitime::Duration::from_seconds(*dt_s);
                if filter.predict_to(epoch).is_err() {
                    prop_assert_eq!(filter.state(), &x0);
                    prop_assert_eq!(filter.covariance(), &p0);
                }
            }
            Step::Update { h, sigma, offset } => {
                // σ of each row at least `r_floor` × its prior σ √(h P hᵀ).
                let sigma: Vec<f64> = h
                    .iter()
                    .zip(sigma)
                    .map(|(row, s)| {
                        let h = SVector::<f64, N>::from_column_slice(row);
                        s.max(r_floor * (h.transpose() * p0 * h)[0].sqrt())
                    })
                    .collect();
                let sigma = &sigma;
                let id = filter
                    .add_channel(
                        Box::new(Rows {
                            h: h.clone(),
                            sigma: sigma.clone(),
                        }),
                        GateConfig::component(3.0),
                    )
                    .unwrap();
                let values: Vec<f64> = h
                    .iter()
                    .zip(sigma.iter().zip(offset))
                    .map(|(row, (s, u))| {
                        row.iter().zip(x0.iter()).map(|(h, x)| h * x).sum::<f64>() + u * s
                    })
                    .collect();
                let obs = Observation::full(filter.epoch(), &values);
                let d = filter.process(id, &obs, &ctx);
                match d.outcome {
                    Ok(()) => {
                        prop_assert!(d.nis.is_finite() && d.nis >= 0.0, "step {k}: NIS {}", d.nis);
                        // An update never increases any variance.
                        let after = filter.covariance().diagonal();
                        for i in 0..N {
                            prop_assert!(
                                after[i] <= p0[(i, i)] * (1.0 + 1e-9),
                                "step {k}: variance {i} grew from {} to {}",
                                p0[(i, i)],
                                after[i]
                            );
                        }
                    }
                    Err(_) => {
                        prop_assert_eq!(filter.state(), &x0, "step {}: x changed", k);
                        prop_assert_eq!(filter.covariance(), &p0, "step {}: P changed", k);
                    }
                }
            }
        }
        prop_assert!(
            filter.state().iter().all(|v| v.is_finite()),
            "step {k}: x not finite"
        );
        check_spd(filter.covariance(), &format!("after step {k} ({s:?})"))?;
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn covariance_stays_spd_through_predicts_and_updates(
        model in model(),
        p0 in p0(-1.0, 3.0),
        steps in prop::collection::vec(step(), 1..40),
    ) {
        run(model, p0, &steps, 1e-5)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 256,
        failure_persistence: None,
        rng_seed: proptest::test_runner::RngSeed::Fixed(2),
        ..ProptestConfig::default()
    })]

    /// An initial P with σ spread over 10⁻² … 10⁵ (variance ratio 10¹⁴):
    /// one predict used to give a P whose Cholesky failed (Φ P Φᵀ + Q loses
    /// definiteness to rounding); the predict now restores it with the
    /// smallest relative inflation of the diagonal that does (≤ 10⁻⁹).
    #[test]
    fn covariance_stays_spd_with_a_wide_initial_spread(
        model in model(),
        p0 in p0(-2.0, 5.0),
        steps in prop::collection::vec(step(), 1..40),
    ) {
        run(model, p0, &steps, 1e-5)?;
    }

    /// No floor on R against H P Hᵀ: an update with H P Hᵀ / R ≈ 10¹⁵ is
    /// accepted (Cholesky of P⁺ succeeds, just), and a following predict —
    /// even over 1 ns — used to leave P indefinite, the filter carrying on
    /// with it; the predict now restores definiteness (docs/reliability.md).
    #[test]
    fn covariance_stays_spd_with_no_floor_on_r(
        model in model(),
        p0 in p0(-1.0, 3.0),
        steps in prop::collection::vec(step(), 1..40),
    ) {
        run(model, p0, &steps, 0.0)?;
    }
}
