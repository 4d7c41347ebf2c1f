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
use nalgebra::{Cholesky, Const, SMatrix, SVector};

/// A linearization cut to M rows, with V factored and the NIS computed.
pub(crate) struct Prepared<const N: usize, const M: usize> {
    h: SMatrix<f64, M, N>,
    r: SMatrix<f64, M, M>,
    nu: SVector<f64, M>,
    pht: SMatrix<f64, N, M>,
    chol: Cholesky<f64, Const<M>>,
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
    let chol = Cholesky::new(v).ok_or(RejectReason::InnovationNotSpd)?;
    let whitened = chol
        .l()
        .solve_lower_triangular(&nu)
        .ok_or(RejectReason::InnovationNotSpd)?;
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
        chol,
        sigma,
        normalized,
        nis: whitened.norm_squared(),
    })
}

impl<const N: usize, const M: usize> Prepared<N, M> {
    /// Applies the update to (x, P) in Joseph form. On a covariance that is
    /// not symmetric positive definite (or not finite) x and P are left
    /// unchanged and the reason is returned.
    pub(crate) fn apply(
        &self,
        x: &mut SVector<f64, N>,
        p: &mut SMatrix<f64, N, N>,
    ) -> Result<(), RejectReason> {
        // Kᵀ = V⁻¹ (P Hᵀ)ᵀ by two triangular solves.
        let kt = self.chol.solve(&self.pht.transpose());
        let k = kt.transpose();
        // Joseph form with A = I − KH applied through its rank-M structure:
        // B = A P = P − K (H P); A P Aᵀ + K R Kᵀ = B − (B Hᵀ − K R) Kᵀ.
        let b = *p - k * self.pht.transpose();
        let c = b * self.h.transpose() - k * self.r;
        let joseph = b - c * kt;
        let updated = (joseph + joseph.transpose()) * 0.5;
        let dx = k * self.nu;
        if !is_spd(&updated) || !dx.iter().all(|v| v.is_finite()) {
            return Err(RejectReason::CovarianceNotSpd);
        }
        *x += dx;
        *p = updated;
        Ok(())
    }
}

/// Whether `p` is finite and (symmetric) positive definite: a Cholesky
/// factorization of its lower triangle runs to the end with positive pivots.
/// Hand-written on the stack (cheaper than building a `Cholesky` value).
pub fn is_spd<const N: usize>(p: &SMatrix<f64, N, N>) -> bool {
    if !p.iter().all(|v| v.is_finite()) {
        return false;
    }
    let mut l = [[0.0f64; N]; N];
    for j in 0..N {
        let row_j = &mut l[j];
        let d = p[(j, j)] - dot(&row_j[..j], &row_j[..j]);
        if !(d > 0.0 && d.is_finite()) {
            return false;
        }
        let d = d.sqrt();
        row_j[j] = d;
        let lj = *row_j;
        let inv_d = 1.0 / d;
        for (i, row_i) in l.iter_mut().enumerate().skip(j + 1) {
            let s = p[(i, j)] - dot(&row_i[..j], &lj[..j]);
            row_i[j] = s * inv_d;
        }
    }
    true
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
