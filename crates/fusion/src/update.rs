//! The measurement update (paper eq. 10–13) on const-size kernels: a
//! linearization of `dim` rows runs on an M-row kernel, M ∈ {1, 2, 3, 6}
//! (4 and 5 rows are padded to 6 with H = 0, R = I, ν = 0 rows, which change
//! nothing), so a scalar update never pays for a 6 × 6 one. V is factored by
//! Cholesky and every V⁻¹ is a triangular solve; the covariance update is in
//! Joseph form, P⁺ = (I − KH) P (I − KH)ᵀ + K R Kᵀ, then symmetrized and
//! checked positive definite. (I − KH) is never formed: it is applied
//! through its rank-M structure, so the update costs O(N²M), not O(N³).

use crate::channel::{Linearization, MAX_OBS_DIM};
use crate::gate::RejectReason;
use crate::small_chol::SmallCholesky;
use nalgebra::{Cholesky, SMatrix, SVector};

/// A linearization cut to M rows, with V factored and the NIS computed.
pub(crate) struct Prepared<const N: usize, const M: usize> {
    h: SMatrix<f64, M, N>,
    r: SMatrix<f64, M, M>,
    pub(crate) nu: SVector<f64, M>,
    pht: SMatrix<f64, N, M>,
    /// V = H P Hᵀ + R (rows ≥ dim: identity).
    pub(crate) v: SMatrix<f64, M, M>,
    chol: SmallCholesky<M>,
    /// √V_qq per row (rows ≥ dim are 0).
    pub(crate) sigma: SVector<f64, MAX_OBS_DIM>,
    /// ν_q / √V_qq per row (rows ≥ dim are 0).
    pub(crate) normalized: SVector<f64, MAX_OBS_DIM>,
    /// νᵀ V⁻¹ ν.
    pub(crate) nis: f64,
}

/// Forms V = H P Hᵀ + R and its Cholesky factor for the first `lin.dim`
/// rows, on an M-row kernel (M ≥ dim).
pub(crate) fn prepare<const N: usize, const M: usize>(
    p: &SMatrix<f64, N, N>,
    lin: &Linearization<N>,
) -> Result<Prepared<N, M>, RejectReason> {
    let dim = lin.dim.min(M);
    let mut h = SMatrix::<f64, M, N>::zeros();
    let mut r = SMatrix::<f64, M, M>::identity();
    let mut nu = SVector::<f64, M>::zeros();
    for i in 0..dim {
        h.set_row(i, &lin.h.row(i));
        nu[i] = lin.innovation[i];
        for j in 0..dim {
            r[(i, j)] = lin.r[(i, j)];
        }
    }
    let pht = p * h.transpose();
    let v = h * pht + r;
    let v = (v + v.transpose()) * 0.5;
    let chol = SmallCholesky::new(&v).ok_or(RejectReason::InnovationNotSpd)?;
    let nis = chol.mahalanobis(&nu);
    let mut sigma = SVector::<f64, MAX_OBS_DIM>::zeros();
    let mut normalized = SVector::<f64, MAX_OBS_DIM>::zeros();
    for i in 0..dim {
        sigma[i] = v[(i, i)].sqrt();
        normalized[i] = nu[i] / sigma[i];
    }
    Ok(Prepared {
        h,
        r,
        nu,
        pht,
        v,
        chol,
        sigma,
        normalized,
        nis,
    })
}

impl<const N: usize, const M: usize> Prepared<N, M> {
    /// ln N(ν; 0, V) up to the constant −(dim/2)·ln 2π, which every
    /// member of a bank shares: −(νᵀV⁻¹ν + ln det V)/2.
    pub(crate) fn log_likelihood(&self) -> f64 {
        -0.5 * (self.nis + self.chol.log_det())
    }

    /// Applies the update to (x, P) in Joseph form. On a covariance that is
    /// not symmetric positive definite (or not finite) x and P are left
    /// unchanged and the reason is returned.
    pub(crate) fn apply(
        &self,
        x: &mut SVector<f64, N>,
        p: &mut SMatrix<f64, N, N>,
    ) -> Result<(), RejectReason> {
        // A working copy: P itself is only written once the update passed.
        let mut updated = *p;
        let dx = self.update_in_place(&mut updated)?;
        *x += dx;
        *p = updated;
        Ok(())
    }

    /// Turns `p` into the updated covariance, in Joseph form, and returns
    /// the state's correction K ν. When the result is not symmetric positive
    /// definite (or not finite) the reason is returned, `p` then holding
    /// that rejected result.
    pub(crate) fn update_in_place(
        &self,
        p: &mut SMatrix<f64, N, N>,
    ) -> Result<SVector<f64, N>, RejectReason> {
        // Kᵀ = V⁻¹ (P Hᵀ)ᵀ by two triangular solves.
        let k = self.chol.right_solve(&self.pht);
        // Joseph form with A = I − KH applied through its rank-M structure:
        // B = A P = P − K (H P); A P Aᵀ + K R Kᵀ = B − (B Hᵀ − K R) Kᵀ,
        // updated in place (B, then the Joseph form, then symmetrized).
        sub_outer(p, &k, &self.pht);
        let c = *p * self.h.transpose() - k * self.r;
        sub_outer(p, &c, &k);
        symmetrize(p);
        let dx = k * self.nu;
        if !is_spd(p) || !all_finite(dx.as_slice()) {
            return Err(RejectReason::CovarianceNotSpd);
        }
        Ok(dx)
    }
}

/// m ← (m + mᵀ)/2 in place, entry for entry the same numbers as the
/// expression (the sum is commutative; the diagonal is (a + a)/2 too).
fn symmetrize<const N: usize>(m: &mut SMatrix<f64, N, N>) {
    for j in 0..N {
        for i in j..N {
            let s = (m[(i, j)] + m[(j, i)]) * 0.5;
            m[(i, j)] = s;
            m[(j, i)] = s;
        }
    }
}

/// out −= u vᵀ for N × M factors, as contiguous fixed-length column axpys
/// (faster than nalgebra's general product at these sizes).
fn sub_outer<const N: usize, const M: usize>(
    out: &mut SMatrix<f64, N, N>,
    u: &SMatrix<f64, N, M>,
    v: &SMatrix<f64, N, M>,
) {
    let (us, vs) = (u.as_slice(), v.as_slice());
    for (j, col) in out.as_mut_slice().chunks_exact_mut(N).enumerate() {
        for m in 0..M {
            let s = vs[m * N + j];
            let um = &us[m * N..(m + 1) * N];
            for (o, x) in col.iter_mut().zip(um) {
                *o -= x * s;
            }
        }
    }
}

/// Whether the symmetric matrix `p` (its lower triangle is read) is finite
/// and positive definite: its Cholesky factor exists and has a finite
/// diagonal. A NaN fails a pivot; an infinity off the diagonal drives a
/// later pivot to −∞, and one on it gives an infinite factor diagonal.
///
/// This check runs after every update of every member of a bank, so it
/// first tries a square-root-free LDLᵀ, 1.2–1.3× faster
/// than nalgebra's `Cholesky` (`cargo bench -p ascent-fusion --bench filter
/// -- spd`); only a matrix that is not clearly positive definite — a pivot
/// not finite, or below 10⁻⁸ of its diagonal entry — goes to
/// nalgebra's factorization, whose verdict then stands. Near singular the
/// sign of a pivot is rounding's, and two factorizations may disagree:
/// the one the filter's smoother and bound use decides.
pub fn is_spd<const N: usize>(p: &SMatrix<f64, N, N>) -> bool {
    clearly_spd(p)
        || Cholesky::new(*p).is_some_and(|c| c.l_dirty().diagonal().iter().all(|d| d.is_finite()))
}

/// A pivot of LDLᵀ at least this fraction of its diagonal entry is clearly
/// positive: far above the factorization's rounding (≈ Nε, Higham,
/// *Accuracy and Stability of Numerical Algorithms*, 2nd ed., thm. 10.3),
/// where Cholesky succeeds too (no proof: the tests hold it on 12,000
/// random matrices, conditioned up to 10¹²). A filter's covariance sits
/// far above it: a pivot of 10⁻⁸ is a state known 10⁴ times better given
/// the others than alone.
const CLEAR_PIVOT: f64 = 1e-8;

/// Whether every pivot of the LDLᵀ factorization of `p` (lower triangle) is
/// finite and at least [`CLEAR_PIVOT`] of its diagonal entry. Right-looking
/// on a copy, column-major: the critical path is one division per pivot,
/// where a Cholesky factorization chains a square root and a division.
fn clearly_spd<const N: usize>(p: &SMatrix<f64, N, N>) -> bool {
    let mut a = *p;
    for j in 0..N {
        let d = a[(j, j)];
        if !(d >= CLEAR_PIVOT * p[(j, j)] && d > 0.0 && d < f64::INFINITY) {
            return false;
        }
        let inv = 1.0 / d;
        // Column j updates the trailing lower triangle, column by column.
        let pivot: [f64; N] = std::array::from_fn(|i| a[(i, j)]);
        for k in j + 1..N {
            let f = pivot[k] * inv;
            let column = &mut a.as_mut_slice()[k * N..(k + 1) * N];
            for i in k..N {
                column[i] -= f * pivot[i];
            }
        }
    }
    true
}

/// Whether every value is finite: NaN and ±∞ propagate through a sum
/// (four independent partial sums, so it is not latency-bound; a sum that
/// overflows is rejected too, harmlessly).
pub(crate) fn all_finite(values: &[f64]) -> bool {
    let mut acc = [0.0f64; 4];
    let chunks = values.chunks_exact(4);
    let rest: f64 = chunks.remainder().iter().sum();
    for c in chunks {
        for (a, v) in acc.iter_mut().zip(c) {
            *a += v;
        }
    }
    (acc.iter().sum::<f64>() + rest).is_finite()
}

#[cfg(test)]
mod tests {
    use super::{clearly_spd, is_spd};
    use nalgebra::{Matrix3, SMatrix, SVector};

    #[test]
    fn spd_check_agrees_with_nalgebra() {
        let a = Matrix3::new(4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0);
        assert!(is_spd(&a));
        let mut b = a;
        b[(2, 2)] = 0.2; // indefinite
        assert_eq!(is_spd(&b), nalgebra::Cholesky::new(b).is_some());
        assert!(!is_spd(&b));
        let singular = SMatrix::<f64, 2, 2>::new(1.0, 1.0, 1.0, 1.0);
        assert!(!is_spd(&singular));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for (i, j) in [(0, 0), (1, 0), (2, 1), (2, 2)] {
                let mut m = a;
                m[(i, j)] = bad;
                m[(j, i)] = bad;
                assert!(!is_spd(&m), "{bad} at ({i}, {j})");
            }
        }
        assert!(
            super::all_finite(&[1.0; 7]) && !super::all_finite(&[1.0, 2.0, 3.0, 4.0, f64::NAN])
        );
    }

    /// nalgebra's Cholesky, the check this one replaced.
    fn reference<const N: usize>(p: &SMatrix<f64, N, N>) -> bool {
        nalgebra::Cholesky::new(*p)
            .is_some_and(|c| c.l_dirty().diagonal().iter().all(|d| d.is_finite()))
    }

    /// Q diag(λ) Qᵀ with a random orthogonal Q (a product of N Householder
    /// reflections about normal vectors).
    fn with_eigenvalues<const N: usize>(
        rng: &mut impl rand::Rng,
        lambda: &[f64; N],
    ) -> SMatrix<f64, N, N> {
        let mut q = SMatrix::<f64, N, N>::identity();
        for _ in 0..N {
            let v = SVector::<f64, N>::from_fn(|_, _| rng.sample(rand_distr::StandardNormal));
            q -= (q * v) * (v.transpose() * (2.0 / v.norm_squared()));
        }
        let d = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(lambda));
        let m = q * d * q.transpose();
        (m + m.transpose()) * 0.5
    }

    /// On covariances of every shape a filter meets (variances spanning
    /// 1e12, one eigenvalue negative, zero or tiny) the verdict is
    /// nalgebra's, singular to rounding included; the fast path decides
    /// every clearly definite one.
    fn agrees_on_random<const N: usize>(seed: u64) {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut fast = 0;
        for case in 0..4000 {
            // A quarter of them conditioned to 1e4 (clear), the rest to 1e12.
            let span = if case % 4 == 0 { 2.0 } else { 6.0 };
            let mut lambda = [0.0; N];
            for l in &mut lambda {
                *l = 10f64.powf(rng.random_range(-span..span));
            }
            let top = lambda.iter().copied().fold(0.0, f64::max);
            lambda[0] = match case % 4 {
                0 => lambda[0],
                1 => -top * 10f64.powf(rng.random_range(-18.0..0.0)),
                2 => 0.0,
                _ => top * 10f64.powf(rng.random_range(-18.0..-8.0)),
            };
            let m = with_eigenvalues(&mut rng, &lambda);
            let verdict = is_spd(&m);
            assert_eq!(
                verdict,
                reference(&m),
                "case {case}: λ {:e}, λ_max {top:e}",
                lambda[0]
            );
            if clearly_spd(&m) {
                assert!(verdict);
                fast += 1;
            }
        }
        // Every case conditioned to 1e4 is clear.
        assert!(fast >= 1000, "{fast}");
    }

    #[test]
    fn spd_check_agrees_with_nalgebra_on_random_covariances() {
        agrees_on_random::<3>(1);
        agrees_on_random::<12>(2);
        agrees_on_random::<16>(3);
    }

    /// A NaN or an infinity anywhere in the lower triangle fails the check.
    #[test]
    fn spd_check_refuses_every_non_finite_entry() {
        let m = SMatrix::<f64, 16, 16>::from_fn(|i, j| {
            if i == j {
                2.0
            } else {
                0.5 / (1.0 + (i + j) as f64)
            }
        });
        assert!(is_spd(&m) && reference(&m));
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            for i in 0..16 {
                for j in 0..=i {
                    let mut b = m;
                    b[(i, j)] = bad;
                    b[(j, i)] = bad;
                    assert!(!is_spd(&b), "{bad} at ({i}, {j})");
                }
            }
        }
    }
}
