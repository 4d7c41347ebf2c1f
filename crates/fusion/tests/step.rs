//! The acceleration-step test: a staging off the nominal's time is taken as
//! a step within two fixes; a sensor's bias is not.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_core::nominal::Nominal;
use ascent_fusion::consistency;
use ascent_fusion::state::{StateLayout, POS, VEL};
use ascent_fusion::{
    ChannelId, Context, Filter, GateConfig, Kinematics, LockoutGuard, ProcessModel, RecoveryRule,
};
use common::{at, liftoff, toy_nominal, LinearChannel};
use nalgebra::{SMatrix, SVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 9;
/// When the unmodelled step comes, s (between two fixes).
const STEP_S: f64 = 20.4;
/// The step: a stage that cut off early, m/s² (a stage-1 thrust of ~3 g).
const STEP_MPS2: [f64; 3] = [-25.0, 18.0, 4.0];

/// An unmodelled step: its onset, s, and size, m/s².
#[derive(Clone, Copy)]
struct TrueStep {
    onset_s: f64,
    b_mps2: [f64; 3],
}

const THE_STEP: TrueStep = TrueStep {
    onset_s: STEP_S,
    b_mps2: STEP_MPS2,
};

/// The true deviation: zero, then the step's ½ b τ², b τ, b.
fn truth(t_s: f64) -> SVector<f64, N> {
    truth_of(&THE_STEP, t_s)
}

fn truth_of(step: &TrueStep, t_s: f64) -> SVector<f64, N> {
    let mut x = SVector::<f64, N>::zeros();
    let tau = t_s - step.onset_s;
    if tau > 0.0 {
        for k in 0..3 {
            x[POS + k] = 0.5 * step.b_mps2[k] * tau * tau;
            x[VEL + k] = step.b_mps2[k] * tau;
            x[6 + k] = step.b_mps2[k];
        }
    }
    x
}

/// What a run gives: the filter, the fix dispositions by second, and the
/// worst position error over the 10 s after the step's first fix.
struct Run {
    filter: Filter<N>,
    fix_rejected: Vec<u32>,
    worst_after_m: f64,
}

/// A fix (2 m, 0.05 m/s) and a coarse 60-m position channel half a second
/// apart, 1 Hz for 60 s; `fix_bias_m` is added to the fix's x from
/// `STEP_S` on, and the truth steps only when `stepping`.
fn run(guard: LockoutGuard, stepping: bool, fix_bias_m: f64) -> Run {
    run_with(guard, stepping.then_some(THE_STEP), fix_bias_m, 7).0
}

/// As [`run`], the truth stepping by `step` (if any), noise from `seed`;
/// also the NEES of the estimate at each whole second.
fn run_with(
    guard: LockoutGuard,
    step: Option<TrueStep>,
    fix_bias_m: f64,
    seed: u64,
) -> (Run, Vec<f64>) {
    let nominal: Nominal = toy_nominal();
    let layout = StateLayout::PVA;
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        4.0, 4.0, 4.0, 0.01, 0.01, 0.01, 0.01, 0.01, 0.01,
    ]));
    let mut f = Filter::new(layout, model, liftoff(), SVector::zeros(), p0).unwrap();
    f.set_guard(Some(guard));
    let fix = LinearChannel::<N>::fix(2.0, 0.05);
    let coarse = LinearChannel::<N>::position(60.0);
    let fix_id = f
        .add_channel(
            Box::new(LinearChannel::<N>::fix(2.0, 0.05)),
            GateConfig::default(),
        )
        .unwrap();
    let coarse_id = f
        .add_channel(
            Box::new(LinearChannel::<N>::position(60.0)),
            GateConfig::default(),
        )
        .unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let x_true = |t: f64| step.map_or(SVector::zeros(), |s| truth_of(&s, t));
    let (mut fix_rejected, mut worst_after_m, mut nees) = (Vec::new(), 0.0_f64, Vec::new());
    for k in 1..=60 {
        let t = k as f64;
        let mut obs = coarse.observe(at(liftoff(), t - 0.5), &x_true(t - 0.5), &mut rng);
        f.process(coarse_id, &obs, &ctx);
        obs = fix.observe(at(liftoff(), t), &x_true(t), &mut rng);
        if t > STEP_S {
            obs.value[0] += fix_bias_m;
        }
        if !f.process(fix_id, &obs, &ctx).is_used() {
            fix_rejected.push(k);
        }
        if t > STEP_S + 2.0 && t < STEP_S + 12.0 {
            let e = (f.state() - x_true(t)).fixed_rows::<3>(POS).norm();
            worst_after_m = worst_after_m.max(e);
        }
        nees.push(consistency::nees(&x_true(t), f.state(), f.covariance()).unwrap());
    }
    let run = Run {
        filter: f,
        fix_rejected,
        worst_after_m,
    };
    (run, nees)
}

fn steps(f: &Filter<N>) -> Vec<f64> {
    (f.recoveries().iter())
        .filter(|e| e.rule == RecoveryRule::Step)
        .map(|e| (e.epoch - liftoff()).to_seconds())
        .collect()
}

#[test]
fn an_unmodelled_step_is_taken_at_the_second_rejected_fix() {
    let r = run(LockoutGuard::default(), true, 0.0);
    println!(
        "rejected fixes {:?}, steps at {:?} s, worst error after {:.2} m",
        r.fix_rejected,
        steps(&r.filter),
        r.worst_after_m
    );
    // The fixes at 21 and 22 s see the step (½ b τ² = 5 m and 40 m); the
    // second one is taken with it.
    assert_eq!(steps(&r.filter), [22.0]);
    assert_eq!(r.fix_rejected[0], 21);
    // Later rejections are the gate's false alarms (1.6 % of 6-row fixes).
    assert!(
        r.fix_rejected.iter().all(|&k| k == 21 || k > 25),
        "{:?}",
        r.fix_rejected
    );
    // The step's estimate: within 3σ of the truth from then on.
    let (x, s) = (r.filter.state(), r.filter.sigma());
    let e = x - truth(60.0);
    for k in 0..N {
        assert!(
            e[k].abs() < 3.0 * s[k],
            "state {k}: {} against σ {}",
            e[k],
            s[k]
        );
    }
    let b = Vector3::from_column_slice(&STEP_MPS2);
    assert!((x.fixed_rows::<3>(6) - b).norm() < 0.05 * b.norm());
    assert!(r.worst_after_m < 10.0, "{}", r.worst_after_m);

    // Without the test, the guard waits five rejections and widens P.
    let off = LockoutGuard {
        acceleration_step: false,
        ..LockoutGuard::default()
    };
    let r_off = run(off, true, 0.0);
    println!(
        "without: rejected {:?}, worst {:.1} m",
        r_off.fix_rejected, r_off.worst_after_m
    );
    assert!(r_off.fix_rejected.len() >= 5 && r_off.worst_after_m > 100.0);
}

#[test]
fn a_fix_bias_is_not_a_step() {
    // 30 m on x from 21 s on, velocity untouched: no τ² growth, and the
    // velocity rows say nothing moved. The guard's rules judge it as
    // before (a 60-m channel cannot refute 30 m: the unrefuted rule
    // believes the fix after five rejections).
    let r = run(LockoutGuard::default(), false, 30.0);
    println!(
        "rejected {} fixes, recoveries {:?}",
        r.fix_rejected.len(),
        r.filter.recoveries()
    );
    assert!(steps(&r.filter).is_empty());
    assert!(r.filter.stats(ChannelId(0)).unwrap().rejected >= 5);
    assert!((r.filter.recoveries().iter()).all(|e| e.rule == RecoveryRule::Unrefuted));
}

#[test]
fn after_a_step_the_filter_is_not_overconfident() {
    // 200 flights, each with its own step: onset anywhere in a second,
    // 10–40 m/s² in a random direction. The NEES over the nine states, 3 s
    // and 20 s after the onset, against the band of a consistent filter:
    // in it soon after the step (8.63), below it later (6.32: the toy's
    // random-walk acceleration is noisier than the constant truth).
    use rand::Rng;
    let runs = 200;
    let mut rng = ChaCha8Rng::seed_from_u64(2026);
    let (mut soon, mut later, mut taken) = (0.0, 0.0, 0);
    for seed in 0..runs {
        let dir = Vector3::from_fn(|_, _| rng.random_range(-1.0..1.0)).normalize();
        let b = dir * rng.random_range(10.0..40.0);
        let step = TrueStep {
            onset_s: 20.0 + rng.random_range(0.0..1.0),
            b_mps2: [b.x, b.y, b.z],
        };
        let (r, nees) = run_with(LockoutGuard::default(), Some(step), 0.0, seed);
        taken += usize::from(!steps(&r.filter).is_empty());
        soon += nees[23] / runs as f64; // at 24 s
        later += nees[40] / runs as f64; // at 41 s
    }
    let (lo, hi) = consistency::mean_chi2_band(runs as usize, N, 0.95);
    println!("steps taken {taken}/{runs}; mean NEES at 24 s {soon:.2}, at 41 s {later:.2}, band {lo:.2}–{hi:.2}");
    assert_eq!(taken, runs as usize);
    assert!(lo < soon && soon < hi, "{soon} outside {lo}–{hi}");
    assert!(later < hi, "{later} above {hi}");
}
