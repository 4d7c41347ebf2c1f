//! Model (c)'s Φ and Q by the K × K series with doubling
//! ([`kinematic_transition`], what the filter uses) against the Van Loan
//! reference, a fine-step RK4 integration, and the defining differential
//! equations by central finite differences.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common;

use ascent_fusion::dynamics::{continuous_kinematics, kinematic_transition, van_loan};
use ascent_fusion::state::StateLayout;
use ascent_fusion::{Dynamics, Kinematics, ProcessModel};
use common::pva_clock_bias;
use nalgebra::{Matrix3, SMatrix, Vector3};

fn rel<const K: usize>(a: &SMatrix<f64, K, K>, b: &SMatrix<f64, K, K>) -> f64 {
    (a - b).norm() / b.norm().max(1e-300)
}

/// The flight's terms: point-mass gradient 300 km up, the Earth's rotation.
fn flight_dynamics() -> Dynamics {
    let r = Vector3::new(0.2, 0.95, 0.1).normalize();
    let mu = 3.986004418e14;
    let rad: f64 = 6.678e6;
    let g = (3.0 * r * r.transpose() - Matrix3::identity()) * (mu / rad.powi(3));
    Dynamics {
        gravity_gradient_ssk: g,
        omega_ssk_radps: Vector3::new(3.5e-5, 5.2e-5, 1.0e-5),
    }
}

/// Every term large over the step.
fn strong_dynamics() -> Dynamics {
    let r_hat = Vector3::new(0.3, 0.9, 0.2).normalize();
    Dynamics {
        gravity_gradient_ssk: (3.0 * r_hat * r_hat.transpose() - Matrix3::identity()) * 4e-3,
        omega_ssk_radps: Vector3::new(0.02, 0.05, -0.03),
    }
}

fn kinematics() -> [Kinematics; 3] {
    [
        Kinematics::GaussMarkovAcceleration {
            tau_s: 30.0,
            sigma_mps2: 0.3,
        },
        Kinematics::GaussMarkovAcceleration {
            tau_s: 2.0,
            sigma_mps2: 25.0,
        },
        Kinematics::RandomWalkAcceleration { q_m2ps5: 0.3 },
    ]
}

/// The isotropic noise shape.
const ISO: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

const DTS: [f64; 9] = [1e-3, 0.05, 0.5, 1.0, 2.0, 7.3, 30.0, 120.0, 600.0];
/// Van Loan itself is the reference only up to here (and βT ≤ 4): its
/// 2K × 2K exponential holds e^{−AT}, which grows like e^{βT}, and loses
/// digits as T or βT grows (2e−8 in Q at 600 s, or at βT = 15; 1e−13 in Φ
/// at 120 s with the strong terms). The closed-form test below shows the
/// series keeps them; the semigroup and finite-difference tests cover the
/// strong terms.
const VAN_LOAN_MAX_DT: f64 = 30.0;

/// Van Loan on unit noise, Q scaled after: Q is linear in q, and a large q
/// in the 2K × 2K matrix costs Van Loan squarings, each doubling its
/// rounding error (2¹² ε ≈ 2e−13 in Φ for q = 625 m²/s⁵ over 1 s).
fn reference<const K: usize, const K2: usize>(
    a: &SMatrix<f64, K, K>,
    l: &SMatrix<f64, K, K>,
    q: f64,
    dt: f64,
) -> (SMatrix<f64, K, K>, SMatrix<f64, K, K>) {
    let (p, unit) = van_loan::<K, K2>(a, &(l / q), dt);
    (p, unit * q)
}

#[test]
fn series_equals_van_loan() {
    let mut worst = (0.0f64, 0.0f64);
    for d in [Dynamics::none(), flight_dynamics(), strong_dynamics()] {
        for kin in kinematics() {
            let (a, l) = continuous_kinematics::<9>(&kin, &ISO, &d);
            let usable = |dt: f64| dt <= VAN_LOAN_MAX_DT && kin.beta() * dt <= 4.0;
            for dt in DTS.into_iter().filter(|&dt| usable(dt)) {
                let (pv, qv) = reference::<9, 18>(&a, &l, kin.q(), dt);
                let (ps, qs) = kinematic_transition::<9>(&kin, &ISO, &d, dt);
                let (dp, dq) = (rel(&ps, &pv), rel(&qs, &qv));
                worst = (worst.0.max(dp), worst.1.max(dq));
                assert!(
                    dp < 1e-13 && dq < 1e-12,
                    "{kin:?} dt={dt}: Φ {dp:e}, Q {dq:e}"
                );
                assert_eq!(qs, qs.transpose());
            }
        }
        let kin = Kinematics::WhiteAcceleration { q_m2ps3: 2.0 };
        let (a, l) = continuous_kinematics::<6>(&kin, &ISO, &d);
        for dt in DTS.into_iter().filter(|&dt| dt <= VAN_LOAN_MAX_DT) {
            let (pv, qv) = reference::<6, 12>(&a, &l, kin.q(), dt);
            let (ps, qs) = kinematic_transition::<6>(&kin, &ISO, &d, dt);
            let (dp, dq) = (rel(&ps, &pv), rel(&qs, &qv));
            assert!(
                dp < 1e-13 && dq < 1e-12,
                "white dt={dt}: Φ {dp:e}, Q {dq:e}"
            );
        }
    }
    println!(
        "worst relative difference to Van Loan: Φ {:e}, Q {:e}",
        worst.0, worst.1
    );
}

/// RK4 on Φ̇ = AΦ, Q̇ = AQ + QAᵀ + LQcLᵀ.
fn integrate(
    a: &SMatrix<f64, 9, 9>,
    lql: &SMatrix<f64, 9, 9>,
    t: f64,
    steps: usize,
) -> (SMatrix<f64, 9, 9>, SMatrix<f64, 9, 9>) {
    let h = t / steps as f64;
    let f = |phi: &SMatrix<f64, 9, 9>, q: &SMatrix<f64, 9, 9>| {
        (a * phi, a * q + q * a.transpose() + lql)
    };
    let (mut phi, mut q) = (SMatrix::<f64, 9, 9>::identity(), SMatrix::zeros());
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
fn series_matches_fine_step_integration() {
    for d in [flight_dynamics(), strong_dynamics()] {
        for kin in kinematics() {
            let (a, l) = continuous_kinematics::<9>(&kin, &ISO, &d);
            for dt in [1.0, 10.0] {
                let (ps, qs) = kinematic_transition::<9>(&kin, &ISO, &d, dt);
                let (pi, qi) = integrate(&a, &l, dt, 20_000);
                let (dp, dq) = (rel(&ps, &pi), rel(&qs, &qi));
                assert!(
                    dp < 1e-11 && dq < 1e-11,
                    "{kin:?} dt={dt}: Φ {dp:e}, Q {dq:e}"
                );
            }
        }
    }
}

/// Central differences of the series in t satisfy the defining equations,
/// and stepping twice is stepping once (the semigroup property).
#[test]
fn series_solves_its_differential_equations() {
    for d in [flight_dynamics(), strong_dynamics()] {
        for kin in kinematics() {
            let (a, l) = continuous_kinematics::<9>(&kin, &ISO, &d);
            for t in [0.7, 3.0, 25.0] {
                let eps = 1e-4 * t;
                let (pp, qp) = kinematic_transition::<9>(&kin, &ISO, &d, t + eps);
                let (pm, qm) = kinematic_transition::<9>(&kin, &ISO, &d, t - eps);
                let (p, q) = kinematic_transition::<9>(&kin, &ISO, &d, t);
                let dphi = (pp - pm) / (2.0 * eps);
                let dq = (qp - qm) / (2.0 * eps);
                assert!(rel(&dphi, &(a * p)) < 1e-7, "{kin:?} t={t}: Φ̇");
                let rhs = a * q + q * a.transpose() + l;
                assert!(rel(&dq, &rhs) < 1e-7, "{kin:?} t={t}: Q̇");
                let (p2, q2) = kinematic_transition::<9>(&kin, &ISO, &d, 2.0 * t);
                assert!(rel(&(p * p), &p2) < 1e-13);
                assert!(rel(&(p * q * p.transpose() + q), &q2) < 1e-12);
            }
        }
    }
}

/// The filter's model (c) discretization embeds the series' block.
#[test]
fn discretize_with_embeds_the_series() {
    let d = flight_dynamics();
    let kin = kinematics()[0];
    let model = ProcessModel::new(kin);
    let (mut phi, mut q) = (SMatrix::<f64, 15, 15>::zeros(), SMatrix::zeros());
    model.discretize_with(&pva_clock_bias(), 1.0, &d, &mut phi, &mut q);
    let (pk, qk) = kinematic_transition::<9>(&kin, &ISO, &d, 1.0);
    assert_eq!(phi.fixed_view::<9, 9>(0, 0), pk);
    assert_eq!(q.fixed_view::<9, 9>(0, 0), qk);
    // dt = 0: the identity and no noise.
    let (p0, q0) = kinematic_transition::<9>(&kin, &ISO, &d, 0.0);
    assert_eq!(p0, SMatrix::<f64, 9, 9>::identity());
    assert_eq!(q0, SMatrix::<f64, 9, 9>::zeros());
}

/// Without gravity and rotation the series equals the closed forms of
/// models (a)/(b) at every step length; Van Loan's 18 × 18 exponential
/// loses digits of Q at long steps (2e−8 at 600 s), the series does not.
#[test]
fn series_equals_closed_forms_without_gravity() {
    let d = Dynamics::none();
    for kin in kinematics() {
        let model = ProcessModel::new(kin);
        for dt in DTS {
            let (mut phi, mut q) = (SMatrix::<f64, 9, 9>::zeros(), SMatrix::zeros());
            model.discretize(&StateLayout::PVA, dt, &mut phi, &mut q);
            let (ps, qs) = kinematic_transition::<9>(&kin, &ISO, &d, dt);
            let (dp, dq) = (rel(&ps, &phi), rel(&qs, &q));
            assert!(
                dp < 1e-14 && dq < 1e-13,
                "{kin:?} dt={dt}: Φ {dp:e}, Q {dq:e}"
            );
        }
    }
}

/// A prediction to the filter's own epoch is a no-op (the fast path that
/// every measurement sharing an epoch takes): state, covariance and the
/// recorded history are untouched, with model (c) and without.
#[test]
fn predict_at_dt_zero_changes_nothing() {
    use ascent_fusion::Filter;
    use hifitime::{Duration, Epoch};
    let t0 = Epoch::from_gregorian_utc_at_midnight(2025, 6, 1);
    let model = ProcessModel::new(kinematics()[0]);
    let p0 = SMatrix::<f64, 9, 9>::identity() * 100.0;
    let mut f =
        Filter::<9>::new(StateLayout::PVA, model, t0, SMatrix::zeros(), p0).expect("filter");
    f.record_history(8);
    let t1 = t0 + Duration::from_seconds(1.5);
    f.predict_to_with(t1, &flight_dynamics()).expect("predict");
    let (x, p) = (*f.state(), *f.covariance());
    f.predict_to_with(t1, &flight_dynamics())
        .expect("predict at dt = 0");
    f.predict_to(t1).expect("predict at dt = 0");
    assert_eq!((*f.state(), *f.covariance()), (x, p));
    let h = f.take_history().expect("history");
    assert_eq!(h.steps.len(), 2);
}
