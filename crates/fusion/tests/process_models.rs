//! Φ and Q: closed forms (a)/(b) against Van Loan's matrix exponential, and
//! model (c) (gravity gradient, Coriolis, centrifugal) against Van Loan and
//! an independent fine-step integration of Φ̇ = AΦ, Q̇ = AQ + QAᵀ + LQcLᵀ.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::dynamics::{continuous_kinematics, expm, van_loan};
use ascent_fusion::state::StateLayout;
use ascent_fusion::{Dynamics, Kinematics, ProcessModel};
use common::pva_clock;
use nalgebra::{Matrix3, SMatrix, Vector3};

fn rel(a: f64, b: f64) -> f64 {
    a / b.max(1e-300)
}

fn closed_vs_van_loan<const N: usize>(layout: StateLayout, kin: Kinematics, dt: f64) -> (f64, f64) {
    let model = ProcessModel::new(kin);
    let (mut p1, mut q1) = (SMatrix::<f64, N, N>::zeros(), SMatrix::<f64, N, N>::zeros());
    let (mut p2, mut q2) = (p1, q1);
    model.discretize(&layout, dt, &mut p1, &mut q1);
    model.discretize_with(&layout, dt, &Dynamics::none(), &mut p2, &mut q2);
    (
        rel((p1 - p2).norm(), p1.norm()),
        rel((q1 - q2).norm(), q1.norm()),
    )
}

#[test]
fn closed_forms_equal_van_loan_without_gravity_and_rotation() {
    let cases: [(Kinematics, f64); 6] = [
        (Kinematics::RandomWalkAcceleration { q_m2ps5: 0.3 }, 0.5),
        (Kinematics::RandomWalkAcceleration { q_m2ps5: 0.3 }, 20.0),
        (
            Kinematics::GaussMarkovAcceleration {
                tau_s: 30.0,
                sigma_mps2: 0.5,
            },
            0.1,
        ),
        (
            Kinematics::GaussMarkovAcceleration {
                tau_s: 30.0,
                sigma_mps2: 0.5,
            },
            29.0,
        ),
        (
            Kinematics::GaussMarkovAcceleration {
                tau_s: 30.0,
                sigma_mps2: 0.5,
            },
            31.0,
        ),
        (
            Kinematics::GaussMarkovAcceleration {
                tau_s: 5.0,
                sigma_mps2: 0.5,
            },
            60.0,
        ),
    ];
    for (kin, dt) in cases {
        let (dp, dq) = closed_vs_van_loan::<12>(pva_clock(1e-4), kin, dt);
        assert!(
            dp < 1e-12 && dq < 1e-11,
            "{kin:?} dt={dt}: Φ {dp:e}, Q {dq:e}"
        );
    }
    for dt in [0.1, 1.0, 30.0] {
        let kin = Kinematics::WhiteAcceleration { q_m2ps3: 2.0 };
        let (dp, dq) = closed_vs_van_loan::<6>(StateLayout::PV, kin, dt);
        assert!(
            dp < 1e-13 && dq < 1e-12,
            "white dt={dt}: Φ {dp:e}, Q {dq:e}"
        );
    }
}

/// A deliberately strong gradient and fast rotation so that every term
/// matters over the step.
fn strong_dynamics() -> Dynamics {
    let r_hat = Vector3::new(0.3, 0.9, 0.2).normalize();
    let g = (3.0 * r_hat * r_hat.transpose() - Matrix3::identity()) * 4e-3;
    Dynamics {
        gravity_gradient_ssk: g,
        omega_ssk_radps: Vector3::new(0.02, 0.05, -0.03),
    }
}

/// RK4 on (Φ, Q) with a fine step: an independent check of Van Loan.
fn integrate<const K: usize>(
    a: &SMatrix<f64, K, K>,
    lql: &SMatrix<f64, K, K>,
    t: f64,
    steps: usize,
) -> (SMatrix<f64, K, K>, SMatrix<f64, K, K>) {
    let h = t / steps as f64;
    let f = |phi: &SMatrix<f64, K, K>, q: &SMatrix<f64, K, K>| {
        (a * phi, a * q + q * a.transpose() + lql)
    };
    let (mut phi, mut q) = (
        SMatrix::<f64, K, K>::identity(),
        SMatrix::<f64, K, K>::zeros(),
    );
    for _ in 0..steps {
        let (k1p, k1q) = f(&phi, &q);
        let (k2p, k2q) = f(&(phi + k1p * (h / 2.0)), &(q + k1q * (h / 2.0)));
        let (k3p, k3q) = f(&(phi + k2p * (h / 2.0)), &(q + k2q * (h / 2.0)));
        let (k4p, k4q) = f(&(phi + k3p * h), &(q + k3q * h));
        phi += (k1p + k2p * 2.0 + k3p * 2.0 + k4p) * (h / 6.0);
        q += (k1q + k2q * 2.0 + k3q * 2.0 + k4q) * (h / 6.0);
    }
    (phi, q)
}

#[test]
fn model_c_matches_fine_step_integration() {
    let d = strong_dynamics();
    for kin in [
        Kinematics::RandomWalkAcceleration { q_m2ps5: 0.3 },
        Kinematics::GaussMarkovAcceleration {
            tau_s: 8.0,
            sigma_mps2: 0.5,
        },
    ] {
        let (a, lql) = continuous_kinematics::<9>(&kin, &I3, &d);
        for dt in [1.0, 10.0] {
            let (pv, qv) = van_loan::<9, 18>(&a, &lql, dt);
            let (pi, qi) = integrate(&a, &lql, dt, 20_000);
            let (dp, dq) = (
                rel((pv - pi).norm(), pi.norm()),
                rel((qv - qi).norm(), qi.norm()),
            );
            assert!(
                dp < 1e-11 && dq < 1e-11,
                "{kin:?} dt={dt}: Φ {dp:e}, Q {dq:e}"
            );
            // The full-state version embeds the same block (by the series
            // of `kinematic_transition`, equal to Van Loan's to rounding)
            // and keeps the clock.
            let model = ProcessModel::new(kin);
            let (mut phi, mut q) = (
                SMatrix::<f64, 12, 12>::zeros(),
                SMatrix::<f64, 12, 12>::zeros(),
            );
            model.discretize_with(&pva_clock(1e-4), dt, &d, &mut phi, &mut q);
            assert!((phi.fixed_view::<9, 9>(0, 0) - pv).norm() < 1e-13 * pv.norm());
            assert_eq!(phi[(9, 10)], dt);
        }
    }
    let kin = Kinematics::WhiteAcceleration { q_m2ps3: 2.0 };
    let (a, lql) = continuous_kinematics::<6>(&kin, &I3, &d);
    let (pv, qv) = van_loan::<6, 12>(&a, &lql, 5.0);
    let (pi, qi) = integrate(&a, &lql, 5.0, 20_000);
    assert!(rel((pv - pi).norm(), pi.norm()) < 1e-11 && rel((qv - qi).norm(), qi.norm()) < 1e-11);
}

/// The isotropic shape.
const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// A noise shaped along a thrust direction (Σ = û ûᵀ σ∥² + …): the closed
/// form (Q_axis ⊗ Σ) against the fine-step integration of the same
/// continuous model without gravity gradient or rotation, and against the
/// isotropic Q rotated into the thrust axes.
#[test]
fn shaped_acceleration_noise_matches_integration_and_rotation() {
    let u = Vector3::new(0.6, 0.8, 0.0);
    let n = Vector3::new(-0.8, 0.6, 0.0);
    let z = Vector3::z();
    let shape_m = u * u.transpose() * 4.0 + n * n.transpose() * 0.25 + z * z.transpose() * 0.01;
    let shape: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|j| shape_m[(i, j)]));
    let kin = Kinematics::GaussMarkovAcceleration {
        tau_s: 30.0,
        sigma_mps2: 0.3,
    };
    let mut model = ProcessModel::new(kin);
    model.acceleration_shape_ssk = shape;
    let dt = 7.0;
    let (mut phi, mut q) = (SMatrix::<f64, 9, 9>::zeros(), SMatrix::<f64, 9, 9>::zeros());
    model.discretize(&StateLayout::PVA, dt, &mut phi, &mut q);
    let (a, lql) = continuous_kinematics::<9>(&kin, &shape, &Dynamics::none());
    let (_, qi) = integrate(&a, &lql, dt, 20_000);
    assert!(
        rel((q - qi).norm(), qi.norm()) < 1e-11,
        "{:e}",
        rel((q - qi).norm(), qi.norm())
    );
    // In thrust axes (u, n, z) the blocks are the isotropic ones scaled.
    let (mut phi1, mut q1) = (SMatrix::<f64, 9, 9>::zeros(), SMatrix::<f64, 9, 9>::zeros());
    ProcessModel::new(kin).discretize(&StateLayout::PVA, dt, &mut phi1, &mut q1);
    assert_eq!(phi, phi1);
    let r = nalgebra::Matrix3::from_rows(&[u.transpose(), n.transpose(), z.transpose()]);
    for (j, l) in [(0, 0), (1, 2), (2, 2)] {
        let block = r * q.fixed_view::<3, 3>(3 * j, 3 * l) * r.transpose();
        let iso = q1[(3 * j, 3 * l)];
        for (k, w) in [4.0, 0.25, 0.01].iter().enumerate() {
            assert!((block[(k, k)] - iso * w).abs() < 1e-12 * iso.abs().max(1e-300));
        }
        assert!(block[(0, 1)].abs() < 1e-12 * iso.abs().max(1e-300));
    }
    // An asymmetric or indefinite shape is refused.
    let mut bad = ProcessModel::new(kin);
    bad.acceleration_shape_ssk = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(bad.check(&StateLayout::PVA).is_err());
}

#[test]
fn model_c_structure_is_coriolis_and_centrifugal() {
    let d = strong_dynamics();
    let kin = Kinematics::RandomWalkAcceleration { q_m2ps5: 0.1 };
    let (a, _) = continuous_kinematics::<9>(&kin, &I3, &d);
    let w = d.omega_ssk_radps;
    let r = Vector3::new(100.0, -50.0, 30.0);
    let v = Vector3::new(1.0, 2.0, -3.0);
    let mut x = SMatrix::<f64, 9, 1>::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&r);
    x.fixed_rows_mut::<3>(3).copy_from(&v);
    let dv = (a * x).fixed_rows::<3>(3).into_owned();
    let expected = d.gravity_gradient_ssk * r - w.cross(&w.cross(&r)) - 2.0 * w.cross(&v);
    assert!((dv - expected).norm() < 1e-12 * expected.norm());
}

#[test]
fn expm_of_a_rotation_generator_is_the_rotation() {
    let theta: f64 = 2.5;
    let mut a = SMatrix::<f64, 3, 3>::zeros();
    a[(0, 1)] = -theta;
    a[(1, 0)] = theta;
    let e = expm(&a);
    let (s, c) = theta.sin_cos();
    let expected = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    assert!((e - expected).norm() < 1e-14);
    let big = SMatrix::<f64, 2, 2>::new(-30.0, 0.0, 0.0, 4.0);
    let e = expm(&big);
    assert!(rel((e[(0, 0)] - (-30f64).exp()).abs(), (-30f64).exp()) < 1e-12);
    assert!(rel((e[(1, 1)] - 4f64.exp()).abs(), 4f64.exp()) < 1e-13);
}

/// White velocity noise S (a velocity kick of unknown instant): Q gains
/// S·T on velocity, S·T²/2 across and S·T³/3 on position. Checked against
/// the fine-step integration of Q̇ = AQ + QAᵀ + LQcLᵀ with S entering at the
/// velocity rows, for the closed forms and for model (c) without dynamics;
/// an indefinite S is refused.
#[test]
fn velocity_noise_matches_integration() {
    let j = Vector3::new(20.0, 12.0, -1.0);
    let s_m = j * j.transpose() * 0.3 + Matrix3::identity() * 0.05;
    let s: [[f64; 3]; 3] = std::array::from_fn(|i| std::array::from_fn(|k| s_m[(i, k)]));
    let kin = Kinematics::GaussMarkovAcceleration {
        tau_s: 900.0,
        sigma_mps2: 0.4,
    };
    let mut model = ProcessModel::new(kin);
    model.velocity_noise_ssk_m2ps3 = s;
    assert!(model.check(&StateLayout::PVA).is_ok());
    let (a, mut lql) = continuous_kinematics::<9>(&kin, &I3, &Dynamics::none());
    for r in 0..3 {
        for c in 0..3 {
            lql[(3 + r, 3 + c)] += s_m[(r, c)];
        }
    }
    for dt in [0.3, 1.0, 4.0] {
        let (_, qi) = integrate(&a, &lql, dt, 20_000);
        let (mut phi, mut q) = (SMatrix::<f64, 9, 9>::zeros(), SMatrix::<f64, 9, 9>::zeros());
        model.discretize(&StateLayout::PVA, dt, &mut phi, &mut q);
        let closed = rel((q - qi).norm(), qi.norm());
        model.discretize_with(&StateLayout::PVA, dt, &Dynamics::none(), &mut phi, &mut q);
        let series = rel((q - qi).norm(), qi.norm());
        assert!(
            closed < 1e-11 && series < 1e-11,
            "dt={dt}: {closed:e} {series:e}"
        );
    }
    let mut bad = ProcessModel::new(kin);
    bad.velocity_noise_ssk_m2ps3 = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]];
    assert!(bad.check(&StateLayout::PVA).is_err());
}
