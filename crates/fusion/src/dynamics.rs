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
//! e^M = [[·, E₁₂], [0, E₂₂]], Φ = E₂₂ᵀ and Q = Φ E₁₂. [`van_loan`] computes
//! that exponential by scaling and squaring with a degree-14 Taylor
//! polynomial on the fixed-size 2K × 2K matrix (K = 6 or 9), no allocation;
//! it is kept as the reference.
//!
//! The filter uses [`kinematic_transition`], the same Φ and Q without the
//! 2K × 2K matrix: Taylor series of Φ(h) = e^{Ah} and of
//! Q(h) = Σ_{k≥1} h^k/k! D_k (D₁ = L Q_c Lᵀ, D_{k+1} = A D_k + D_k Aᵀ, the
//! derivatives at 0 of Q̇ = AQ + QAᵀ + L Q_c Lᵀ) over h = T/2^s, then s
//! doublings Φ(2h) = Φ(h)², Q(2h) = Φ(h) Q(h) Φ(h)ᵀ + Q(h). A is applied
//! through its 3 × 3 block structure (an identity, G − [ω×]², −2[ω×], −β),
//! so a series term costs ≈ 6K² multiply-adds instead of K³; the series
//! stops when two terms in a row are below 2⁻⁶⁰ of the sum (Frobenius) (a zero term
//! ends it exactly: the kinematic chain is nilpotent). The scaling only has
//! to tame the rates of A besides the chain — β, ‖G − [ω×]²‖^½, ‖2[ω×]‖ —
//! which are small in flight (1/τ, ≈ 1e−3 /s, ≈ 1.5e−4 /s), so one step of
//! up to tens of seconds usually needs no doubling at all.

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

/// The continuous kinematic block of model (c) by its 3 × 3 blocks:
/// A = [[0, I, 0], [F, V, I], [0, 0, −β I]] with F = G − [ω×]², V = −2[ω×]
/// (K = 6: the leading [[0, I], [F, V]]); q drives the last block.
#[derive(Debug, Clone, Copy)]
struct BlockA {
    f: Matrix3<f64>,
    v: Matrix3<f64>,
    beta: f64,
    q: f64,
}

impl BlockA {
    fn new(kin: &Kinematics, dynamics: &Dynamics) -> Self {
        let w = skew(&dynamics.omega_ssk_radps);
        Self {
            f: dynamics.gravity_gradient_ssk - w * w,
            v: -2.0 * w,
            beta: kin.beta(),
            q: kin.q(),
        }
    }

    /// out = A x for a K × K x (K = 6 or 9), block by block.
    fn apply<const K: usize>(&self, x: &SMatrix<f64, K, K>, out: &mut SMatrix<f64, K, K>) {
        let x0 = x.fixed_rows::<3>(0);
        let x1 = x.fixed_rows::<3>(3);
        let mut mid = self.f * x0 + self.v * x1;
        if K == 9 {
            mid += x.fixed_rows::<3>(6);
            let x2 = x.fixed_rows::<3>(6) * -self.beta;
            out.fixed_rows_mut::<3>(6).copy_from(&x2);
        }
        out.fixed_rows_mut::<3>(0).copy_from(&x1);
        out.fixed_rows_mut::<3>(3).copy_from(&mid);
    }

    /// The rate that sets the step of the series (the chain itself is
    /// nilpotent and needs no scaling), 1/s.
    fn rate(&self) -> f64 {
        let inf = |m: &Matrix3<f64>| m.row_iter().map(|r| r.abs().sum()).fold(0.0, f64::max);
        self.beta.abs().max(inf(&self.f).sqrt()).max(inf(&self.v))
    }
}

/// Squared Frobenius norm, with four partial sums (not latency-bound).
fn norm2<const K: usize>(m: &SMatrix<f64, K, K>) -> f64 {
    let mut acc = [0.0f64; 4];
    let chunks = m.as_slice().chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().map(|v| v * v).sum();
    for c in chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v * v;
        }
    }
    acc.iter().sum::<f64>() + rest
}

/// Φ and Q over `dt` of the kinematic block of model (c) (K = 6 for (r, v),
/// 9 for (r, v, a)): the same matrices as [`van_loan`] on
/// [`continuous_kinematics`], by series on the K × K block with scaling
/// and doubling (see the module documentation); the driving noise is
/// `kin.q()` · `shape` across the axes. No allocation.
pub fn kinematic_transition<const K: usize>(
    kin: &Kinematics,
    shape: &[[f64; 3]; 3],
    dynamics: &Dynamics,
    dt: f64,
) -> (SMatrix<f64, K, K>, SMatrix<f64, K, K>) {
    const { assert!(K == 6 || K == 9, "kinematic_transition needs K = 6 or 9") };
    const MAX_TERMS: usize = 40;
    const TOL2: f64 = 7.52316384526264e-37; // (2⁻⁶⁰)²
    let a = BlockA::new(kin, dynamics);
    // h · rate ≤ 1/2: the terms then fall at least like 2^−k/k!.
    let x = a.rate() * dt.abs();
    let doublings = if x.is_finite() && x > 0.5 {
        ((x / 0.5).log2().ceil() as i32).min(1100)
    } else {
        0
    };
    let h = dt / 2f64.powi(doublings);

    let mut phi = SMatrix::<f64, K, K>::identity();
    let mut term = phi;
    let mut next = SMatrix::<f64, K, K>::zeros();
    let mut small = 0;
    for k in 1..=MAX_TERMS {
        a.apply(&term, &mut next);
        term = next * (h / k as f64);
        phi += term;
        small = if norm2(&term) <= TOL2 * norm2(&phi) {
            small + 1
        } else {
            0
        };
        if small == 2 {
            break;
        }
    }

    let mut term = SMatrix::<f64, K, K>::zeros();
    for (i, row) in shape.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            term[(K - 3 + i, K - 3 + j)] = a.q * h * s;
        }
    }
    let mut q = term;
    small = 0;
    for k in 1..MAX_TERMS {
        a.apply(&term, &mut next);
        // U_{k+1} = h/(k+1) (A U_k + U_k Aᵀ); U_k is symmetric.
        term = (next + next.transpose()) * (h / (k + 1) as f64);
        q += term;
        small = if norm2(&term) <= TOL2 * norm2(&q) {
            small + 1
        } else {
            0
        };
        if small == 2 {
            break;
        }
    }

    for _ in 0..doublings {
        q += phi * q * phi.transpose();
        phi *= phi;
    }
    (phi, (q + q.transpose()) * 0.5)
}

impl ProcessModel {
    /// Φ and Q over `dt_s` for model (c): the kinematic block by
    /// [`kinematic_transition`] with `dynamics`, the layout's blocks in
    /// closed form.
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
            let shape = &self.acceleration_shape_ssk;
            let (pk, qk) = kinematic_transition::<9>(&self.kinematics, shape, dynamics, dt_s);
            embed(&pk, &qk, phi, q);
        } else {
            let shape = &self.acceleration_shape_ssk;
            let (pk, qk) = kinematic_transition::<6>(&self.kinematics, shape, dynamics, dt_s);
            embed(&pk, &qk, phi, q);
        }
        self.add_velocity_noise(dt_s, q);
        crate::process::discretize_blocks(layout, dt_s, phi, q);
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
