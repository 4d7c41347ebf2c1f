//! Closed-form transition and process noise for one axis of the kinematic
//! chain (position → velocity [→ acceleration]) whose last state is driven
//! by white noise, optionally through a first-order Gauss–Markov decay.
//!
//! For a chain of orders p = (chain length − 1 − j) from state j to the
//! driven state, with β = 1/τ (β = 0: a pure integrator / random walk) and
//! x = βT, every entry is a function of x that is entire in x:
//!
//! * Φ_{j,last}(T) = T^p g_p(x), g_p(x) = Σ_k (−x)^k/(k+p)! (g_0 = e^{−x});
//!   other entries are T^{l−j}/(l−j)!;
//! * Q_{ij}(T) = q T^{p_i+p_j+1} S_{ij}(x),
//!   S_{ij}(x) = Σ_m (−x)^m/(m+p_i+p_j+1) Σ_{k=0}^{m} 1/((k+p_i)!(m−k+p_j)!),
//!   the integral ∫₀ᵀ Φ_{i,last}(s) Φ_{j,last}(s) q ds (paper eq. 9).
//!
//! The series is used for x ≤ 1; for x > 1 the classical closed forms
//! (Singer 1970) are used, where they no longer suffer cancellation.
//! At x = 0 the series gives the white-acceleration model (paper eq. 5,
//! Q = q[[T³/3, T²/2], [T²/2, T]]) and the acceleration random walk.

use nalgebra::Matrix3;
use std::sync::OnceLock;

/// Number of series terms; at x = 1 the next term is below 1e-30.
const TERMS: usize = 30;

fn factorial(n: usize) -> f64 {
    (1..=n).fold(1.0, |f, k| f * k as f64)
}

/// g_p(x) = Σ_k (−x)^k/(k+p)!, evaluated stably for x ≥ 0.
fn g(p: usize, x: f64) -> f64 {
    if x <= 1.0 {
        let mut sum = 0.0;
        let mut term = 1.0 / factorial(p);
        for k in 0..TERMS {
            sum += term;
            term *= -x / (k + p + 1) as f64;
        }
        return sum;
    }
    // Closed form: (−1)^p (e^{−x} − Σ_{k<p} (−x)^k/k!) / x^p.
    let em1 = (-x).exp_m1(); // e^{−x} − 1
    match p {
        0 => (-x).exp(),
        1 => -em1 / x,
        2 => (x + em1) / (x * x),
        _ => {
            let partial: f64 = (0..p).map(|k| (-x).powi(k as i32) / factorial(k)).sum();
            let sign = if p % 2 == 0 { 1.0 } else { -1.0 };
            sign * ((-x).exp() - partial) / x.powi(p as i32)
        }
    }
}

/// Series coefficients c_m(p_i, p_j) = Σ_k 1/((k+p_i)!(m−k+p_j)!)/(m+p_i+p_j+1),
/// computed once (no heap: the table lives in the `OnceLock`).
fn coefficients() -> &'static [[[f64; TERMS]; 3]; 3] {
    static TABLE: OnceLock<[[[f64; TERMS]; 3]; 3]> = OnceLock::new();
    TABLE.get_or_init(|| {
        let mut t = [[[0.0; TERMS]; 3]; 3];
        for (pi, row) in t.iter_mut().enumerate() {
            for (pj, c) in row.iter_mut().enumerate() {
                for (m, cm) in c.iter_mut().enumerate() {
                    let inner: f64 = (0..=m)
                        .map(|k| 1.0 / (factorial(k + pi) * factorial(m - k + pj)))
                        .sum();
                    *cm = inner / (m + pi + pj + 1) as f64;
                }
            }
        }
        t
    })
}

/// S_ij(x) by its series (x ≤ 1), Horner in −x.
fn s_series(pi: usize, pj: usize, x: f64) -> f64 {
    coefficients()[pi][pj]
        .iter()
        .rev()
        .fold(0.0, |acc, c| acc * -x + c)
}

/// S_ij(x) for the three-state chain (orders 2, 1, 0) in closed form, x > 1.
fn s_closed_pva(pi: usize, pj: usize, x: f64) -> f64 {
    let e1 = (-x).exp();
    let e2 = (-2.0 * x).exp();
    let (lo, hi) = if pi < pj { (pi, pj) } else { (pj, pi) };
    let bracket = match (hi, lo) {
        (2, 2) => 1.0 - e2 + 2.0 * x + 2.0 * x.powi(3) / 3.0 - 2.0 * x * x - 4.0 * x * e1,
        (2, 1) => e2 + 1.0 - 2.0 * e1 + 2.0 * x * e1 - 2.0 * x + x * x,
        (2, 0) => 1.0 - e2 - 2.0 * x * e1,
        (1, 1) => 4.0 * e1 - 3.0 - e2 + 2.0 * x,
        (1, 0) => e2 + 1.0 - 2.0 * e1,
        _ => 1.0 - e2,
    };
    // Singer's q_ij = q/(2β^{p_i+p_j+1}) · bracket = q T^{p_i+p_j+1} S_ij.
    bracket / (2.0 * x.powi((pi + pj + 1) as i32))
}

/// S_ij(x) for a chain whose orders are `pi`, `pj` (≤ 2).
fn s(pi: usize, pj: usize, x: f64) -> f64 {
    if x <= 1.0 {
        s_series(pi, pj, x)
    } else {
        s_closed_pva(pi, pj, x)
    }
}

/// Per-axis Φ and Q for a chain of `len` states (2: position, velocity;
/// 3: position, velocity, acceleration) whose last state is driven by white
/// noise of spectral density `q` and decays with rate `beta` (1/s, ≥ 0).
/// Only the leading `len × len` block of the returned matrices is used.
pub(crate) fn axis_blocks(len: usize, beta: f64, q: f64, dt: f64) -> (Matrix3<f64>, Matrix3<f64>) {
    let x = beta * dt;
    let last = len - 1;
    let mut phi = Matrix3::identity();
    let mut qm = Matrix3::zeros();
    for j in 0..len {
        for l in j..len {
            let p = l - j;
            phi[(j, l)] = if l == last {
                dt.powi(p as i32) * g(p, x)
            } else {
                dt.powi(p as i32) / factorial(p)
            };
        }
    }
    for i in 0..len {
        for j in i..len {
            let (pi, pj) = (last - i, last - j);
            let v = q * dt.powi((pi + pj + 1) as i32) * s(pi, pj, x);
            qm[(i, j)] = v;
            qm[(j, i)] = v;
        }
    }
    (phi, qm)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn white_acceleration_is_paper_eq_5() {
        let (phi, q) = axis_blocks(2, 0.0, 2.0, 3.0);
        assert_eq!(
            phi.fixed_view::<2, 2>(0, 0),
            nalgebra::Matrix2::new(1.0, 3.0, 0.0, 1.0)
        );
        let expected = nalgebra::Matrix2::new(18.0, 9.0, 9.0, 6.0);
        assert!((q.fixed_view::<2, 2>(0, 0) - expected).norm() < 1e-12);
    }

    #[test]
    fn random_walk_acceleration_matches_polynomials() {
        let t: f64 = 2.0;
        let (phi, q) = axis_blocks(3, 0.0, 1.0, t);
        let e_phi = Matrix3::new(1.0, t, t * t / 2.0, 0.0, 1.0, t, 0.0, 0.0, 1.0);
        let e_q = Matrix3::new(
            t.powi(5) / 20.0,
            t.powi(4) / 8.0,
            t.powi(3) / 6.0,
            t.powi(4) / 8.0,
            t.powi(3) / 3.0,
            t * t / 2.0,
            t.powi(3) / 6.0,
            t * t / 2.0,
            t,
        );
        assert!((phi - e_phi).norm() < 1e-14);
        assert!((q - e_q).norm() < 1e-13);
    }

    #[test]
    fn series_and_closed_form_agree_where_they_meet() {
        for (pi, pj) in [(2, 2), (2, 1), (2, 0), (1, 1), (1, 0), (0, 0)] {
            let a = s_series(pi, pj, 1.0);
            let b = s_closed_pva(pi, pj, 1.0);
            assert!((a - b).abs() < 1e-12 * a.abs(), "S{pi}{pj}: {a} vs {b}");
        }
        for p in 0..4 {
            let series = {
                let mut sum = 0.0;
                let mut term = 1.0 / factorial(p);
                for k in 0..TERMS {
                    sum += term;
                    term *= -1.0 / (k + p + 1) as f64;
                }
                sum
            };
            assert!((g(p, 1.0 + 1e-12) - series).abs() < 1e-11, "g{p}");
        }
    }

    #[test]
    fn gauss_markov_acceleration_variance_is_stationary() {
        // Over many τ the acceleration variance tends to q/(2β) = σ².
        let (tau, sigma) = (20.0, 0.3);
        let (_, q) = axis_blocks(3, 1.0 / tau, 2.0 * sigma * sigma / tau, 1000.0);
        assert!((q[(2, 2)] - sigma * sigma).abs() < 1e-12);
    }
}
