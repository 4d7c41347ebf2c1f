//! The lock-out guard: a drifted, over-confident filter recovers; a single
//! faulty channel does not make the filter give up its estimate.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_core::nominal::Nominal;
use ascent_fusion::state::StateLayout;
use ascent_fusion::{
    Context, Filter, GateConfig, Kinematics, LockoutGuard, ProcessModel, RecoveryRule,
};
use common::{at, liftoff, toy_nominal, LinearChannel};
use nalgebra::{SMatrix, SVector};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

const N: usize = 9;

/// The toy nominal and the PVA layout the channels are linearized on.
struct Scene {
    nominal: Nominal,
    layout: StateLayout,
}

impl Scene {
    fn new() -> Self {
        Self {
            nominal: toy_nominal(),
            layout: StateLayout::PVA,
        }
    }

    fn ctx(&self) -> Context<'_> {
        Context {
            nominal: Some(&self.nominal),
            layout: &self.layout,
        }
    }
}

/// A filter at `x0` (the truth is at zero) that believes itself to 1 m
/// and 0.01 m/s.
fn overconfident(x0: SVector<f64, N>) -> Filter<N> {
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-8 });
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        1.0, 1.0, 1.0, 1e-4, 1e-4, 1e-4, 1e-8, 1e-8, 1e-8,
    ]));
    Filter::new(StateLayout::PVA, model, liftoff(), x0, p0).unwrap()
}

/// A filter 500 m off in every axis that believes itself to 1 m.
fn drifted() -> Filter<N> {
    let mut x0 = SVector::<f64, N>::zeros();
    x0.fixed_rows_mut::<3>(0).fill(500.0);
    overconfident(x0)
}

/// Runs `channels` position channels (σ 5 m, `bias` added to channel i's x)
/// at `rate_hz` for `seconds` on a truth at zero deviation; returns the
/// filter and the number of uses of each channel in the last 20 s.
fn run(
    mut f: Filter<N>,
    channels: usize,
    bias: &[f64],
    rate_hz: f64,
    seconds: f64,
) -> (Filter<N>, Vec<u64>) {
    let scene = Scene::new();
    let ctx = scene.ctx();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let sensors: Vec<_> = (0..channels)
        .map(|_| LinearChannel::<N>::position(5.0))
        .collect();
    let ids: Vec<_> = (0..channels)
        .map(|_| {
            f.add_channel(
                Box::new(LinearChannel::<N>::position(5.0)),
                GateConfig::default(),
            )
            .unwrap()
        })
        .collect();
    let truth = SVector::<f64, N>::zeros();
    let mut late_uses = vec![0u64; channels];
    let steps = (seconds * rate_hz) as usize;
    for k in 1..=steps {
        let t = k as f64 / rate_hz;
        for c in 0..channels {
            let mut obs = sensors[c].observe(at(liftoff(), t + 1e-3 * c as f64), &truth, &mut rng);
            obs.value[0] += bias[c];
            let d = f.process(ids[c], &obs, &ctx);
            if t > seconds - 20.0 && d.is_used() {
                late_uses[c] += 1;
            }
        }
    }
    (f, late_uses)
}

#[test]
fn without_the_guard_a_drifted_filter_stays_locked_out() {
    let mut f = drifted();
    f.set_guard(None);
    let (f, late) = run(f, 1, &[0.0], 1.0, 120.0);
    assert_eq!(late, [0]);
    assert_eq!(f.stats(ascent_fusion::ChannelId(0)).unwrap().used, 0);
    assert!(f.state()[0] > 400.0);
}

#[test]
fn stall_rule_recovers_a_drifted_filter_with_one_channel() {
    let (f, late) = run(drifted(), 1, &[0.0], 1.0, 120.0);
    let events = f.recoveries();
    println!(
        "stall: {} recoveries at {:?}; final x error {:.2} m (σ {:.2} m)",
        events.len(),
        events
            .iter()
            .map(|e| (e.epoch - liftoff()).to_seconds())
            .collect::<Vec<_>>(),
        f.state()[0],
        f.sigma()[0]
    );
    assert!(!events.is_empty() && events.iter().all(|e| e.rule == RecoveryRule::Stall));
    assert!(
        events.len() <= 4,
        "recovered in a few inflations, not {}",
        events.len()
    );
    // The first firing waited the stall window.
    assert!((events[0].epoch - liftoff()).to_seconds() >= 10.0);
    assert!(late[0] >= 19, "channel used again at the end: {late:?}");
    for axis in 0..3 {
        assert!(
            f.state()[axis].abs() < 3.0 * f.sigma()[axis] + 1.0,
            "axis {axis}: {}",
            f.state()[axis]
        );
    }
    let s = f.stats(ascent_fusion::ChannelId(0)).unwrap();
    assert_eq!(s.recoveries as usize, events.len());
}

#[test]
fn agreement_rule_fires_first_when_several_channels_disagree_with_the_filter() {
    let (f, late) = run(drifted(), 3, &[0.0, 0.0, 0.0], 5.0, 60.0);
    let events = f.recoveries();
    assert!(!events.is_empty());
    assert_eq!(events[0].rule, RecoveryRule::Agreement);
    // 5 rejections on 2 channels at 5 Hz: within ~1.2 s, long before the stall window.
    assert!((events[0].epoch - liftoff()).to_seconds() < 2.0);
    assert!(late.iter().all(|&u| u >= 95), "{late:?}");
    assert!(f.state()[0].abs() < 5.0);
}

/// A healthy filter at the truth, σ `sigma` on every state, with the
/// default guard.
fn healthy(sigma: f64) -> Filter<N> {
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-6 });
    let p0 = SMatrix::<f64, N, N>::identity() * sigma * sigma;
    let mut f = Filter::new(StateLayout::PVA, model, liftoff(), SVector::zeros(), p0).unwrap();
    f.set_guard(Some(LockoutGuard::default()));
    f
}

#[test]
fn one_faulty_channel_does_not_trip_the_guard() {
    // A healthy filter, one good channel and one with a 300 m bias in x.
    let (f, late) = run(healthy(5.0), 2, &[0.0, 300.0], 1.0, 300.0);
    assert!(f.recoveries().is_empty());
    assert_eq!(late[1], 0);
    assert!(late[0] >= 19);
    let bad = f.stats(ascent_fusion::ChannelId(1)).unwrap();
    assert_eq!((bad.used, bad.consecutive_rejections), (0, 300));
    assert!(f.state()[0].abs() < 10.0);
}

#[test]
fn reset_restarts_the_estimate() {
    let mut f = drifted();
    f.record_history(8);
    let t = at(liftoff(), 3.0);
    let p = SMatrix::<f64, N, N>::identity() * 1e4;
    f.reset(t, SVector::zeros(), p).unwrap();
    assert_eq!(
        (f.epoch(), *f.state(), *f.covariance()),
        (t, SVector::zeros(), p)
    );
    assert_eq!(f.take_history().unwrap().steps.len(), 1);
    assert!(
        f.reset(liftoff(), SVector::zeros(), p).is_err(),
        "backwards"
    );
    assert!(f.reset(t, SVector::zeros(), -p).is_err(), "not PD");
    let (f, late) = run(f, 1, &[0.0], 1.0, 30.0);
    assert!(f.recoveries().is_empty() && late[0] >= 19);
}

/// A filter off by `x0` (it believes itself to 1 m and 0.01 m/s), a
/// precise channel (σ `precise_m`) it rejects and a coarse one (σ 300 m) it
/// keeps using: at 1 Hz for `seconds`, the uses of the precise channel in
/// the last 10 s.
fn precise_against_coarse(
    guard: LockoutGuard,
    x0: SVector<f64, N>,
    precise_m: f64,
    seconds: f64,
) -> (Filter<N>, u64) {
    precise_against(guard, x0, &[precise_m, 300.0], seconds)
}

/// As [`precise_against_coarse`], the precise channel's σ first in
/// `sigmas`, one coarser channel per further entry.
fn precise_against(
    guard: LockoutGuard,
    x0: SVector<f64, N>,
    sigmas: &[f64],
    seconds: f64,
) -> (Filter<N>, u64) {
    let mut f = overconfident(x0);
    f.set_guard(Some(guard));
    let scene = Scene::new();
    let ctx = scene.ctx();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let ids: Vec<_> = sigmas
        .iter()
        .map(|&s| {
            f.add_channel(
                Box::new(LinearChannel::<N>::position(s)),
                GateConfig::default(),
            )
            .unwrap()
        })
        .collect();
    let truth = SVector::<f64, N>::zeros();
    let mut late = 0;
    for k in 1..=seconds as usize {
        let t = k as f64;
        for c in 0..sigmas.len() {
            let sensor = LinearChannel::<N>::position(sigmas[c]);
            let obs = sensor.observe(at(liftoff(), t + 1e-3 * c as f64), &truth, &mut rng);
            if f.process(ids[c], &obs, &ctx).is_used() && c == 0 && t > seconds - 10.0 {
                late += 1;
            }
        }
    }
    (f, late)
}

#[test]
fn a_precise_channel_the_others_cannot_check_is_believed() {
    // The coarse channel is used throughout, so neither the stall rule nor
    // the agreement rule fires: without the unrefuted rule the precise
    // channel stays locked out.
    let off = LockoutGuard {
        refute_sigma: 0.0,
        ..LockoutGuard::default()
    };
    let mut x0 = SVector::<f64, N>::zeros();
    x0[0] = 50.0;
    let (f, late) = precise_against_coarse(off, x0, 1.0, 60.0);
    assert!(f.recoveries().is_empty() && late == 0, "{late}");
    assert!(f.state()[0] > 40.0);

    let (f, late) = precise_against_coarse(LockoutGuard::default(), x0, 1.0, 60.0);
    let events = f.recoveries();
    assert!(!events.is_empty() && events.iter().all(|e| e.rule == RecoveryRule::Unrefuted));
    // Five agreeing rejections a firing: back within seconds, not minutes.
    let last_s = (events[events.len() - 1].epoch - liftoff()).to_seconds();
    assert!(last_s < 20.0, "{events:?}");
    assert_eq!(late, 10);
    assert!(
        f.state()[0].abs() < 3.0 * f.sigma()[0] + 0.5,
        "{}",
        f.state()[0]
    );
}

#[test]
fn a_filter_drifting_away_from_a_precise_channel_is_caught_too() {
    // 5 m/s off: the rejected innovations grow by 5 m a second, far more
    // than the channel's 0.3 m noise, yet smoothly (a gross error jumps).
    let mut x0 = SVector::<f64, N>::zeros();
    x0[3] = 5.0;
    let (f, late) = precise_against_coarse(LockoutGuard::default(), x0, 0.3, 60.0);
    assert_believed_soon(&f, late, 3, 0.05);
}

/// The unrefuted rule, and only it, fired within 15 s; the precise
/// channel was used at least 8 times in the last 10 s; state `axis` is
/// back within 3σ (+ `slack`) of the truth.
fn assert_believed_soon(f: &Filter<N>, late: u64, axis: usize, slack: f64) {
    let events = f.recoveries();
    assert!(!events.is_empty() && events.iter().all(|e| e.rule == RecoveryRule::Unrefuted));
    assert!(
        (events[0].epoch - liftoff()).to_seconds() < 15.0,
        "{events:?}"
    );
    assert!(late >= 8, "{late} of the last 10 used");
    let (x, s) = (f.state()[axis], f.sigma()[axis]);
    assert!(x.abs() < 3.0 * s + slack, "{x} against σ {s}");
}

#[test]
fn coarse_channels_the_shift_would_fit_better_do_not_refute_it() {
    // 100 m off in x: four channels of 60 m still pass their gates (1.7σ)
    // and are used, barely moving a filter that believes itself to 1 m. The
    // shift the precise channel asks for would move each of them by 1.7σ,
    // 11.1 in Σ (H δx / σ)² together, past the refutation's 9 — but
    // towards what they measured: it is evidence for the shift, not against.
    let mut x0 = SVector::<f64, N>::zeros();
    x0[0] = 100.0;
    let (f, late) = precise_against(
        LockoutGuard::default(),
        x0,
        &[1.0, 60.0, 60.0, 60.0, 60.0],
        60.0,
    );
    assert_believed_soon(&f, late, 0, 0.5);
}

/// Scalar "satellite" channels z = uᵀ δr + η along the unit vectors `los`
/// (σ 1 m; `bias` added to channel i, and over the first 10 s `jitter`
/// with a sign that alternates each second), at 1 Hz for `seconds` on a
/// truth at zero deviation; returns the filter and each channel's uses in
/// the last 20 s.
fn satellites(
    mut f: Filter<N>,
    los: &[[f64; 3]],
    bias: &[f64],
    jitter: &[f64],
    seconds: f64,
) -> (Filter<N>, Vec<u64>) {
    let scene = Scene::new();
    let ctx = scene.ctx();
    let channel = |u: &[f64; 3]| {
        let norm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
        let mut h = SMatrix::<f64, 6, N>::zeros();
        for k in 0..3 {
            h[(0, k)] = u[k] / norm;
        }
        LinearChannel::<N> {
            name: format!("sat{:?}", u),
            dim: 1,
            h,
            sigma: [1.0; 6],
        }
    };
    let ids: Vec<_> = los
        .iter()
        .map(|u| {
            f.add_channel(Box::new(channel(u)), GateConfig::default())
                .unwrap()
        })
        .collect();
    let mut rng = ChaCha8Rng::seed_from_u64(17);
    let truth = SVector::<f64, N>::zeros();
    let mut late = vec![0u64; los.len()];
    for k in 1..=seconds as usize {
        let t = k as f64;
        for (c, u) in los.iter().enumerate() {
            let mut obs = channel(u).observe(at(liftoff(), t + 1e-3 * c as f64), &truth, &mut rng);
            let jump = if k > 10 {
                0.0
            } else if k % 2 == 0 {
                jitter[c]
            } else {
                -jitter[c]
            };
            obs.value[0] += bias[c] + jump;
            if f.process(ids[c], &obs, &ctx).is_used() && t > seconds - 20.0 {
                late[c] += 1;
            }
        }
    }
    (f, late)
}

/// Twelve lines of sight over the upper half-space.
const SKY: [[f64; 3]; 12] = [
    [0.0, 1.0, 0.0],
    [0.9, 0.44, 0.0],
    [-0.9, 0.44, 0.0],
    [0.0, 0.44, 0.9],
    [0.0, 0.44, -0.9],
    [0.6, 0.6, 0.53],
    [-0.6, 0.6, 0.53],
    [0.6, 0.6, -0.53],
    [-0.6, 0.6, -0.53],
    [0.3, 0.9, 0.3],
    [-0.3, 0.2, 0.93],
    [0.93, 0.2, -0.3],
];

#[test]
fn two_satellites_with_biased_orbits_among_many_do_not_trip_the_guard() {
    // A broadcast orbit 4 m off on two satellites (4σ), ten good ones: each
    // rejection of the two asks for a shift the ten would see together,
    // though none of them alone by 3σ. Before the others refuted jointly,
    // the two runs made the agreement rule widen P again and again.
    let mut bias = [0.0; 12];
    bias[3] = 4.0;
    bias[7] = -4.0;
    let (f, late) = satellites(healthy(2.0), &SKY, &bias, &[0.0; 12], 120.0);
    assert!(f.recoveries().is_empty(), "{:?}", f.recoveries());
    for (c, uses) in late.iter().enumerate() {
        if bias[c] == 0.0 {
            assert!(*uses >= 19, "channel {c}: {late:?}");
        }
    }
    for axis in 0..3 {
        assert!(
            f.state()[axis].abs() < 1.5,
            "axis {axis}: {}",
            f.state()[axis]
        );
    }
}

#[test]
fn a_filter_drifted_along_one_axis_recovers_though_satellites_across_it_are_used() {
    // 30 m off in x, believing 1 m: the satellites across x (y–z plane)
    // keep being used, the four oblique ones reject. For the first 10 s
    // their innovations jump by ±10 m from one second to the next, so
    // their runs do not agree among themselves and the unrefuted rule
    // cannot act. The correction they ask for together is, to within a
    // metre, the drift itself, which the used ones cannot see: the
    // agreement rule must still fire.
    let mut x0 = SVector::<f64, N>::zeros();
    x0[0] = 30.0;
    let mut f = overconfident(x0);
    f.set_guard(Some(LockoutGuard::default()));
    let los = [
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 0.6, 0.8],
        [0.0, -0.6, 0.8],
        [0.8, 0.6, 0.0],
        [0.8, 0.0, 0.6],
        [0.8, -0.6, 0.0],
        [0.8, 0.0, -0.6],
    ];
    let jitter = [0.0, 0.0, 0.0, 0.0, 10.0, 10.0, 10.0, 10.0];
    let (f, late) = satellites(f, &los, &[0.0; 8], &jitter, 60.0);
    let events = f.recoveries();
    assert!(!events.is_empty(), "never recovered");
    assert_eq!(events[0].rule, RecoveryRule::Agreement);
    assert!(
        (events[0].epoch - liftoff()).to_seconds() < 10.0,
        "{events:?}"
    );
    assert!(late.iter().all(|&u| u >= 19), "{late:?}");
    assert!(
        f.state()[0].abs() < 3.0 * f.sigma()[0] + 0.5,
        "{}",
        f.state()[0]
    );
}
