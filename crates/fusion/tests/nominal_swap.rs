//! Swapping the nominal in flight keeps the estimate: the absolute state
//! (nominal + deviation) is unchanged and measurements keep being used.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::state::StateLayout;
use ascent_fusion::{Context, Filter, GateConfig, Kinematics, Observation, ProcessModel};
use common::{at, liftoff, toy_nominal, toy_nominal_shifted, AbsolutePosition};
use nalgebra::{SMatrix, SVector, Vector3};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

const N: usize = 9;

fn absolute(f: &Filter<N>, nominal: &ascent_core::nominal::Nominal) -> SVector<f64, N> {
    let (r, v, a) = nominal.state_ssk(nominal.t_s(f.epoch())).unwrap();
    let mut s = *f.state();
    for k in 0..3 {
        s[k] += r[k];
        s[3 + k] += v[k];
        s[6 + k] += a[k];
    }
    s
}

fn run(swap: bool, guard: bool) -> (Filter<N>, usize, f64) {
    let old = toy_nominal();
    let new = toy_nominal_shifted(
        Vector3::new(1500.0, -700.0, 300.0),
        Vector3::new(3.0, -1.0, 0.5),
    );
    let layout = StateLayout::PVA;
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let p0 = SMatrix::<f64, N, N>::identity() * 100.0;
    let mut f = Filter::<N>::new(layout, model, liftoff(), SVector::zeros(), p0).unwrap();
    if !guard {
        f.set_guard(None);
    }
    let id = f
        .add_channel(
            Box::new(AbsolutePosition { sigma: 5.0 }),
            GateConfig::default(),
        )
        .unwrap();
    // The real flight: the old nominal plus a 40 m offset.
    let truth_offset = Vector3::new(40.0, -25.0, 10.0);
    let noise = Normal::new(0.0, 5.0).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut rejected_after = 0;
    let mut jump = 0.0;
    for k in 1..=120 {
        let t = at(liftoff(), k as f64);
        let r = old.state_ssk(old.t_s(t)).unwrap().0 + truth_offset;
        let z: Vec<f64> = (0..3).map(|i| r[i] + noise.sample(&mut rng)).collect();
        let obs = Observation::full(t, &z);
        let in_force = if k > 60 { &new } else { &old };
        if k == 61 && swap {
            f.predict_to(t).unwrap();
            let before = absolute(&f, &old);
            f.swap_nominal(&old, &new).unwrap();
            jump = (absolute(&f, &new) - before).norm();
        }
        let ctx = Context {
            nominal: Some(in_force),
            layout: &layout,
        };
        let d = f.process(id, &obs, &ctx);
        if k > 60 && !d.is_used() {
            rejected_after += 1;
        }
    }
    (f, rejected_after, jump)
}

#[test]
fn swap_keeps_the_absolute_estimate() {
    let (f, rejected_after, jump) = run(true, false);
    assert!(jump < 1e-9, "absolute state moved by {jump}");
    assert!(
        rejected_after <= 2,
        "{rejected_after} rejected after the swap"
    );
    // Deviation now relative to the new nominal: 40 − 1500 etc.
    let expected = Vector3::new(40.0 - 1500.0, -25.0 + 700.0, 10.0 - 300.0)
        - Vector3::new(3.0, -1.0, 0.5) * 120.0;
    let err = (f.state().fixed_rows::<3>(0) - expected).norm();
    assert!(err < 10.0, "position deviation off by {err} m");
}

#[test]
fn without_the_swap_the_new_table_would_reject_everything() {
    let (_, rejected_after, _) = run(false, false);
    assert_eq!(rejected_after, 60, "control: {rejected_after}");
}

#[test]
fn swap_outside_either_table_is_an_error() {
    let old = toy_nominal();
    let new = toy_nominal();
    let model = ProcessModel::new(Kinematics::RandomWalkAcceleration { q_m2ps5: 1e-4 });
    let mut f = Filter::<N>::new(
        StateLayout::PVA,
        model,
        at(liftoff(), 5000.0),
        SVector::zeros(),
        SMatrix::identity(),
    )
    .unwrap();
    assert!(f.swap_nominal(&old, &new).is_err());
    assert_eq!(*f.state(), SVector::<f64, N>::zeros());
}
