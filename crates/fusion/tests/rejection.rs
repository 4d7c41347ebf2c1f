//! Gross errors are rejected; good data are rejected at the gate's
//! theoretical rate; every measurement ends with a disposition.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{
    ChannelError, ChannelStats, Context, Disposition, Filter, Gate, GateConfig, Kinematics,
    Observation, ProcessModel, RejectReason,
};
use common::{at, liftoff, sample_psd, toy_nominal, LinearChannel};
use nalgebra::{SMatrix, SVector};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const N: usize = 9;
const STEPS: usize = 20_000;

struct Outcome {
    gross: usize,
    gross_rejected: usize,
    good: usize,
    good_rejected: usize,
    stats: ChannelStats,
}

/// 20 000 3-component position measurements at 1 Hz on a linear-Gaussian
/// truth; 1 % carry a gross error of 20–50 σ on one random component.
fn run(gate: GateConfig, seed: u64) -> Outcome {
    let nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let p0 = SMatrix::<f64, N, N>::identity() * 100.0;
    let t0 = liftoff();
    let mut filter = Filter::<N>::new(layout, model, t0, SVector::zeros(), p0).unwrap();
    let sigma = 10.0;
    let channel = LinearChannel::<N>::position(sigma);
    let observe = |truth: &SVector<f64, N>, t, rng: &mut ChaCha8Rng| channel.observe(t, truth, rng);
    let (mut phi, mut q) = (SMatrix::zeros(), SMatrix::zeros());
    model.discretize(&layout, 1.0, &mut phi, &mut q);
    let mut truth = SVector::<f64, N>::zeros();
    let mut data = Vec::with_capacity(STEPS);
    for k in 1..=STEPS {
        truth = phi * truth + sample_psd(&q, &mut rng);
        let mut obs = observe(&truth, at(t0, k as f64), &mut rng);
        let gross = rng.random_bool(0.01);
        if gross {
            let c = rng.random_range(0..3);
            let size = rng.random_range(20.0..50.0) * sigma;
            obs.value[c] += if rng.random_bool(0.5) { size } else { -size };
        }
        data.push((gross, obs));
    }
    let id = filter
        .add_channel(Box::new(LinearChannel::<N>::position(sigma)), gate)
        .unwrap();
    let mut out = Outcome {
        gross: 0,
        gross_rejected: 0,
        good: 0,
        good_rejected: 0,
        stats: ChannelStats::default(),
    };
    for (k, (gross, obs)) in data.iter().enumerate() {
        let d = filter.process(id, obs, &ctx);
        let rejected = !d.is_used();
        if k < 100 {
            continue; // let the filter converge before counting
        }
        if *gross {
            out.gross += 1;
            out.gross_rejected += rejected as usize;
        } else {
            out.good += 1;
            out.good_rejected += rejected as usize;
        }
    }
    out.stats = *filter.stats(id).unwrap();
    out
}

fn check(gate: GateConfig, seed: u64, label: &str) {
    let o = run(gate, seed);
    let theory = gate.gate.false_alarm_rate(3);
    let rate = o.good_rejected as f64 / o.good as f64;
    println!(
        "{label}: gross {}/{} rejected; good rejected {:.4} (theory {:.4}, ratio {:.2}); mean NIS/dof {:.3}",
        o.gross_rejected, o.gross, rate, theory, rate / theory, o.stats.mean_nis_per_dof()
    );
    assert!(o.gross > 150, "too few gross errors drawn: {}", o.gross);
    assert_eq!(
        o.gross_rejected, o.gross,
        "every gross error must be rejected"
    );
    assert!(
        rate <= 1.5 * theory,
        "good data rejected at {rate}, theory {theory}"
    );
    assert!(
        rate >= 0.5 * theory,
        "gate suspiciously loose: {rate} vs {theory}"
    );
    assert_eq!(o.stats.used + o.stats.rejected, STEPS as u64);
    assert_eq!(
        o.stats.recoveries, 0,
        "isolated outliers must not trip the guard"
    );
}

#[test]
fn paper_gate_rejects_gross_errors_and_few_good_ones() {
    // k = 3 per component of a 3-vector: 1 − 0.9973³ ≈ 0.0081.
    let gate = GateConfig::component(3.0);
    assert!(
        (gate.gate.false_alarm_rate(3) - (1.0 - 0.997_300_203_936_74_f64.powi(3))).abs() < 1e-12
    );
    check(gate, 7, "component k=3");
}

#[test]
fn chi_square_gate_rejects_gross_errors_at_its_false_alarm_rate() {
    check(GateConfig::chi_square(0.01), 8, "χ² 1 %");
}

#[test]
fn every_failure_has_a_disposition() {
    let nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let t0 = at(liftoff(), 10.0);
    let p0 = SMatrix::<f64, N, N>::identity();
    let mut filter = Filter::<N>::new(layout, model, t0, SVector::zeros(), p0).unwrap();
    let id = filter
        .add_channel(
            Box::new(LinearChannel::<N>::position(1.0)),
            GateConfig::default(),
        )
        .unwrap();
    let reason = |d: Disposition| d.outcome.unwrap_err();
    // Earlier than the filter.
    let early = Observation::full(at(liftoff(), 5.0), &[0.0, 0.0, 0.0]);
    assert!(matches!(
        reason(filter.process(id, &early, &ctx)),
        RejectReason::TimeReversed { .. }
    ));
    // No component present: the channel's own error.
    let mut empty = Observation::full(t0, &[0.0, 0.0, 0.0]);
    empty.present = 0;
    assert_eq!(
        reason(filter.process(id, &empty, &ctx)),
        RejectReason::Channel(ChannelError::Empty)
    );
    // A NaN value.
    let nan = Observation::full(t0, &[f64::NAN, 0.0, 0.0]);
    assert_eq!(
        reason(filter.process(id, &nan, &ctx)),
        RejectReason::NotFinite
    );
    // Unknown id.
    let d = filter.process(ascent_fusion::ChannelId(7), &nan, &ctx);
    assert_eq!(reason(d), RejectReason::UnknownChannel);
    // A partial observation (two of three components) is used on 2 rows.
    let mut partial = Observation::full(t0, &[0.5, 0.0, -0.5]);
    partial.present = 0b101;
    let d = filter.process(id, &partial, &ctx);
    assert!(d.is_used() && d.dim == 2 && d.component[..2] == [0, 2]);
    assert!(d.sigma[0] > 1.0 && d.sigma[2] == 0.0 && d.nis.is_finite());
    // A gross error: rejected with its component, innovation and σ.
    let gross = Observation::full(t0, &[0.0, 100.0, 0.0]);
    let d = filter.process(id, &gross, &ctx);
    match d.outcome.clone().unwrap_err() {
        RejectReason::ComponentGate { row, ratio, k } => {
            assert_eq!((row, k), (1, 3.0));
            assert!((ratio - d.innovation[1] / d.sigma[1]).abs() < 1e-12 && ratio > 50.0);
        }
        other => panic!("unexpected {other:?}"),
    }
    let s = filter.stats(id).unwrap();
    assert_eq!(
        (s.used, s.rejected, s.failed, s.consecutive_rejections),
        (1, 1, 3, 1)
    );
    // Configuration errors are typed.
    assert!(filter
        .add_channel(
            Box::new(LinearChannel::<N>::position(1.0)),
            GateConfig::component(-1.0)
        )
        .is_err());
    assert!(filter
        .add_channel(
            Box::new(LinearChannel::<N>::position(1.0)),
            GateConfig::chi_square(1.5)
        )
        .is_err());
    let _ = Gate::Open;
    assert!(Filter::<6>::new(layout, model, t0, SVector::zeros(), SMatrix::identity()).is_err());
}

#[test]
fn a_zero_variance_direction_is_reported_not_nan() {
    // R = 0 on an exactly known state with P → V singular after a first use.
    let nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 0.0 });
    let t0 = liftoff();
    let mut filter =
        Filter::<N>::new(layout, model, t0, SVector::zeros(), SMatrix::identity()).unwrap();
    let id = filter
        .add_channel(
            Box::new(LinearChannel::<N>::scalar(0, 0.0)),
            GateConfig { gate: Gate::Open },
        )
        .unwrap();
    let obs = Observation::full(t0, &[1.0]);
    let first = filter.process(id, &obs, &ctx);
    let second = filter.process(id, &obs, &ctx);
    for d in [&first, &second] {
        if let Err(r) = &d.outcome {
            assert!(
                matches!(
                    r,
                    RejectReason::InnovationNotSpd | RejectReason::CovarianceNotSpd
                ),
                "{r:?}"
            );
        }
    }
    assert!(!second.is_used() || !first.is_used());
    assert!(filter.covariance().iter().all(|v| v.is_finite()));
    assert!(ascent_fusion::is_spd(filter.covariance()));
}
