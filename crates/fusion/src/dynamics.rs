//! Model (c): the deviation dynamics with the gravity gradient and the
//! Earth-rotation terms (paper eq. 6), discretized by Van Loan's method.
//!
//! In the Earth-fixed launch frame SSK the deviation obeys
//! δṙ = δv, δv̇ = (G − [ω×]²) δr − 2[ω×] δv + δa (+ w), δȧ = −β δa + w,
//! so with the kinematic block ordered (r, v[, a]):
//!
//! A = [[0, I, 0], [G − [ω×]², −2[ω×], I], [0, 0, −β I]].
//!
//! Van Loan (1978): with M = [[−A, L Q_c Lᵀ], [0, Aᵀ]]·T and
//! e^M = [[·, E₁₂], [0, E₂₂]], Φ = E₂₂ᵀ and Q = Φ E₁₂. The exponential is
//! computed by scaling and squaring with a degree-14 Taylor polynomial on the
//! fixed-size 2K × 2K matrix (K = 6 or 9), no allocation.

use crate::process::{set, Kinematics, ProcessModel};
use crate::state::StateLayout;
use nalgebra::{Matrix3, SMatrix, Vector3};

/// The gravity gradient and the Earth's rotation in SSK, supplied by the
/// caller for each prediction step (fusion itself has no gravity model).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dynamics {
    /// G = ∂g/∂r at the nominal position, in SSK axes, 1/s².
    pub gravity_gradient_ssk: Matrix3<f64>,
    /// The Earth's angular velocity in SSK axes, rad/s.
    pub omega_ssk_radps: Vector3<f64>,
}

impl Dynamics {
    /// No gravity gradient, no rotation: model (c) reduces to (a)/(b).
    pub fn none() -> Self {
        Self {
            gravity_gradient_ssk: Matrix3::zeros(),
            omega_ssk_radps: Vector3::zeros(),
        }
    }
}

/// e^A by scaling and squaring with a Taylor polynomial.
pub fn expm<const M: usize>(a: &SMatrix<f64, M, M>) -> SMatrix<f64, M, M> {
    const DEGREE: usize = 14;
    // ‖A/2^s‖₁ ≤ 1/4 makes the truncation error below (1/4)^15/15! ≈ 1e-21.
    let norm = a.column_iter().map(|c| c.lp_norm(1)).fold(0.0, f64::max);
    let squarings = if norm > 0.25 {
        (norm / 0.25).log2().ceil() as i32
    } else {
        0
    };
    let b = a / 2f64.powi(squarings);
    // Horner: I + B(I + B/2(I + B/3(…))).
    let identity = SMatrix::<f64, M, M>::identity();
    let mut e = identity;
    for k in (1..=DEGREE).rev() {
        e = identity + (b * e) / k as f64;
    }
    for _ in 0..squarings {
        e *= e;
    }
    e
}

/// Φ and Q over `dt` for ẋ = A x + L w, E[w wᵀ] = Q_c δ, by Van Loan's
/// method; `lqlt` is L Q_c Lᵀ. `K2` must be 2·K (checked at compile time).
pub fn van_loan<const K: usize, const K2: usize>(
    a: &SMatrix<f64, K, K>,
    lqlt: &SMatrix<f64, K, K>,
    dt: f64,
) -> (SMatrix<f64, K, K>, SMatrix<f64, K, K>) {
    const { assert!(K2 == 2 * K, "van_loan needs K2 = 2K") };
    let mut m = SMatrix::<f64, K2, K2>::zeros();
    for i in 0..K {
        for j in 0..K {
            m[(i, j)] = -a[(i, j)] * dt;
            m[(i, K + j)] = lqlt[(i, j)] * dt;
            m[(K + i, K + j)] = a[(j, i)] * dt;
        }
    }
    let e = expm(&m);
    let mut phi = SMatrix::<f64, K, K>::zeros();
    let mut e12 = SMatrix::<f64, K, K>::zeros();
    for i in 0..K {
        for j in 0..K {
            phi[(i, j)] = e[(K + j, K + i)];
            e12[(i, j)] = e[(i, K + j)];
        }
    }
    let q = phi * e12;
    (phi, (q + q.transpose()) * 0.5)
}

/// The skew matrix [ω×].
pub fn skew(w: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0)
}

/// Continuous A and L Q_c Lᵀ of the kinematic block (K = 3 · chain length);
/// the driving noise is `kin.q()` · `shape` across the axes.
pub fn continuous_kinematics<const K: usize>(
    kin: &Kinematics,
    shape: &[[f64; 3]; 3],
    dynamics: &Dynamics,
) -> (SMatrix<f64, K, K>, SMatrix<f64, K, K>) {
    let len = kin.chain_len();
    let mut a = SMatrix::<f64, K, K>::zeros();
    let mut lqlt = SMatrix::<f64, K, K>::zeros();
    let w = skew(&dynamics.omega_ssk_radps);
    let a_vr = dynamics.gravity_gradient_ssk - w * w;
    let a_vv = -2.0 * w;
    for i in 0..3 {
        set(&mut a, i, 3 + i, 1.0);
        for j in 0..3 {
            set(&mut a, 3 + i, j, a_vr[(i, j)]);
            set(&mut a, 3 + i, 3 + j, a_vv[(i, j)]);
        }
        if len == 3 {
            set(&mut a, 3 + i, 6 + i, 1.0);
            set(&mut a, 6 + i, 6 + i, -kin.beta());
        }
        let driven = 3 * (len - 1);
        for (j, s) in shape[i].iter().enumerate() {
            set(&mut lqlt, driven + i, driven + j, kin.q() * s);
        }
    }
    (a, lqlt)
}

impl ProcessModel {
    /// Φ and Q over `dt_s` for model (c): the kinematic block by Van Loan
    /// with `dynamics`, the clock blocks in closed form.
    pub fn discretize_with<const N: usize>(
        &self,
        layout: &StateLayout,
        dt_s: f64,
        dynamics: &Dynamics,
        phi: &mut SMatrix<f64, N, N>,
        q: &mut SMatrix<f64, N, N>,
    ) {
        phi.fill_with_identity();
        q.fill(0.0);
        if self.kinematics.chain_len() == 3 {
            let (a, l) = continuous_kinematics::<9>(
                &self.kinematics,
                &self.acceleration_shape_ssk,
                dynamics,
            );
            let (pk, qk) = van_loan::<9, 18>(&a, &l, dt_s);
            embed(&pk, &qk, phi, q);
        } else {
            let (a, l) = continuous_kinematics::<6>(
                &self.kinematics,
                &self.acceleration_shape_ssk,
                dynamics,
            );
            let (pk, qk) = van_loan::<6, 12>(&a, &l, dt_s);
            embed(&pk, &qk, phi, q);
        }
        self.discretize_receiver(layout, dt_s, phi, q);
    }
}

/// Copies the K × K kinematic blocks into the top-left of the N × N ones.
fn embed<const K: usize, const N: usize>(
    pk: &SMatrix<f64, K, K>,
    qk: &SMatrix<f64, K, K>,
    phi: &mut SMatrix<f64, N, N>,
    q: &mut SMatrix<f64, N, N>,
) {
    for i in 0..K {
        for j in 0..K {
            set(phi, i, j, pk[(i, j)]);
            set(q, i, j, qk[(i, j)]);
        }
    }
}
