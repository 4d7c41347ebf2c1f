//! No heap allocation per measurement: a counting global allocator (from
//! `stats_alloc`, so no `unsafe` here) sees zero allocations across many
//! predict + process calls after warm-up, with history recording on.
//!
//! The allocator counts every thread, so this file runs without the libtest
//! harness (`harness = false`): the measured loop is alone in the process.
#![allow(clippy::unwrap_used, clippy::expect_used)]

mod common;

use ascent_fusion::{
    Context, Dynamics, Filter, GateConfig, Kinematics, NoiseAdaptation, Observation, ProcessModel,
};
use common::{
    at, liftoff, pva_clock, toy_nominal, two_member_bank, AbsolutePosition, LinearChannel,
};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use stats_alloc::{Region, StatsAlloc, INSTRUMENTED_SYSTEM};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

const N: usize = 12;
const STEPS: usize = 2_000;

fn main() {
    predict_and_process_do_not_allocate(false);
    // A two-member bank with its quiet chain and the noise adaptation: all
    // live in buffers made once, when they are set.
    predict_and_process_do_not_allocate(true);
    println!("no_alloc: 2 passed, 0 failed");
}

fn predict_and_process_do_not_allocate(bank: bool) {
    let nominal = toy_nominal();
    let layout = pva_clock(1e-4);
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let model = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
        tau_s: 30.0,
        sigma_mps2: 0.5,
    });
    let p0 = SMatrix::<f64, N, N>::identity() * 100.0;
    let mut f = Filter::<N>::new(layout, model, liftoff(), SVector::zeros(), p0).unwrap();
    if bank {
        let mut models = two_member_bank(10.0, 5.0);
        models.quiet = Some(ascent_fusion::QuietChain {
            nominal_sojourn_s: 3000.0,
            prior: 0.1,
            floor: 1e-3,
        });
        f.set_models(models).unwrap();
        f.set_noise_adaptation(Some(NoiseAdaptation::default()));
    }
    let pos = f
        .add_channel(
            Box::new(LinearChannel::<N>::position(5.0)),
            GateConfig::default(),
        )
        .unwrap();
    let clock = f
        .add_channel(
            Box::new(LinearChannel::<N>::scalar(9, 3.0)),
            GateConfig::chi_square(0.003),
        )
        .unwrap();
    let abs = f
        .add_channel(
            Box::new(AbsolutePosition { sigma: 5.0 }),
            GateConfig::default(),
        )
        .unwrap();
    f.record_history(4 * STEPS + 16);
    let dynamics = Dynamics {
        gravity_gradient_ssk: Matrix3::from_diagonal(&Vector3::new(-1.5e-6, 3.0e-6, -1.5e-6)),
        omega_ssk_radps: Vector3::new(3e-5, 5e-5, 4e-5),
    };
    // Precomputed observations: building them is the caller's business.
    let observations: Vec<_> = (1..=STEPS + 10)
        .map(|k| {
            let t = at(liftoff(), 0.1 * k as f64);
            let r = nominal.state_ssk(nominal.t_s(t)).unwrap().0;
            let gross = if k % 97 == 0 { 400.0 } else { 0.0 }; // some rejections too
            (
                t,
                Observation::full(t, &[1.0 + gross, -2.0, 0.5]),
                Observation::full(t, &[0.3]),
                Observation::full(t, &[r.x + 1.0, r.y, r.z]),
            )
        })
        .collect();
    let mut used = 0;
    let mut step = |f: &mut Filter<N>, k: usize| {
        let (t, p, c, a) = &observations[k];
        f.predict_to(*t).unwrap();
        used += f.process(pos, p, &ctx).is_used() as usize;
        used += f.process(clock, c, &ctx).is_used() as usize;
        let d = if k % 2 == 0 {
            f.process(abs, a, &ctx)
        } else {
            f.process_with(abs, a, &ctx, &dynamics)
        };
        used += d.is_used() as usize;
    };
    for k in 0..10 {
        step(&mut f, k); // warm-up
    }
    let region = Region::new(GLOBAL);
    for k in 10..STEPS + 10 {
        step(&mut f, k);
    }
    let change = region.change();
    println!("bank {bank}: {used} measurements used; allocations during {STEPS} steps: {change:?}");
    assert!(f.recoveries().is_empty());
    assert_eq!(change.allocations, 0);
    assert_eq!(change.reallocations, 0);
    assert!(used > 2 * STEPS, "most measurements used: {used}");
    assert!(
        f.stats(pos).unwrap().rejected > 0,
        "the rejection path ran too"
    );
}
