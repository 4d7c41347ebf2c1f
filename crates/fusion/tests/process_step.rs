//! `Filter::apply_step`: a discrete process step at the current epoch.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use ascent_fusion::state::StateLayout;
use ascent_fusion::{Filter, Kinematics, ProcessModel};
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};

fn filter() -> Filter<9> {
    let model = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
        tau_s: 60.0,
        sigma_mps2: 0.3,
    });
    let x = SVector::<f64, 9>::from_fn(|i, _| i as f64 + 1.0);
    let p = SMatrix::<f64, 9, 9>::from_diagonal_element(4.0);
    let t = Epoch::from_gpst_seconds(1.0e9);
    Filter::new(StateLayout::PVA, model, t, x, p).unwrap()
}

#[test]
fn a_step_maps_the_state_and_adds_its_noise() {
    let mut f = filter();
    // Scale the acceleration states by 2 and add 1 to the velocity variance.
    let phi = SMatrix::<f64, 9, 9>::from_fn(|i, j| match (i == j, i >= 6) {
        (true, true) => 2.0,
        (true, false) => 1.0,
        _ => 0.0,
    });
    let q = SMatrix::<f64, 9, 9>::from_fn(|i, j| {
        if i == j && (3..6).contains(&i) {
            1.0
        } else {
            0.0
        }
    });
    let epoch = f.epoch();
    f.apply_step(&phi, &q).unwrap();
    assert_eq!(f.epoch(), epoch);
    assert_eq!(f.state()[0], 1.0);
    assert_eq!(f.state()[6], 14.0);
    assert_eq!(f.covariance()[(0, 0)], 4.0);
    assert_eq!(f.covariance()[(3, 3)], 5.0);
    assert_eq!(f.covariance()[(8, 8)], 16.0);
}

#[test]
fn a_step_that_breaks_positive_definiteness_is_refused() {
    let mut f = filter();
    let before = (*f.state(), *f.covariance());
    let q = SMatrix::<f64, 9, 9>::from_diagonal_element(-5.0);
    assert!(f.apply_step(&SMatrix::identity(), &q).is_err());
    let mut nan = SMatrix::<f64, 9, 9>::identity();
    nan[(0, 0)] = f64::NAN;
    assert!(f.apply_step(&nan, &SMatrix::zeros()).is_err());
    assert_eq!((*f.state(), *f.covariance()), before);
}
