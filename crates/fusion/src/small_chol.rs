//! Cholesky factorization and solves for the small innovation covariance
//! V (M ≤ 6), written out on fixed-size arrays: at these sizes nalgebra's
//! general triangular solves cost more than the arithmetic. Index loops
//! mirror the textbook recurrences.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

/// V = L Lᵀ with L lower triangular, `l[i][j]` for j ≤ i.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SmallCholesky<const M: usize> {
    l: [[f64; M]; M],
}

impl<const M: usize> SmallCholesky<M> {
    /// Factors the lower triangle of `v`; `None` if a pivot is not positive
    /// (or not finite).
    pub(crate) fn new(v: &SMatrix<f64, M, M>) -> Option<Self> {
        let mut l = [[0.0f64; M]; M];
        for j in 0..M {
            let mut d = v[(j, j)];
            for k in 0..j {
                d -= l[j][k] * l[j][k];
            }
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            let ljj = d.sqrt();
            l[j][j] = ljj;
            let inv = 1.0 / ljj;
            for i in j + 1..M {
                let mut s = v[(i, j)];
                for k in 0..j {
                    s -= l[i][k] * l[j][k];
                }
                l[i][j] = s * inv;
            }
        }
        Some(Self { l })
    }

    /// Solves L y = b in place.
    pub(crate) fn forward(&self, b: &mut [f64; M]) {
        for i in 0..M {
            let mut s = b[i];
            for k in 0..i {
                s -= self.l[i][k] * b[k];
            }
            b[i] = s / self.l[i][i];
        }
    }

    /// Solves Lᵀ x = y in place.
    pub(crate) fn backward(&self, y: &mut [f64; M]) {
        for i in (0..M).rev() {
            let mut s = y[i];
            for k in i + 1..M {
                s -= self.l[k][i] * y[k];
            }
            y[i] = s / self.l[i][i];
        }
    }

    /// ln det V = 2 Σ ln Lᵢᵢ.
    pub(crate) fn log_det(&self) -> f64 {
        2.0 * (0..M).map(|i| self.l[i][i].ln()).sum::<f64>()
    }

    /// ‖L⁻¹ ν‖² = νᵀ V⁻¹ ν.
    pub(crate) fn mahalanobis(&self, nu: &SVector<f64, M>) -> f64 {
        let mut y = [0.0; M];
        y.copy_from_slice(nu.as_slice());
        self.forward(&mut y);
        y.iter().map(|v| v * v).sum()
    }

    /// K = B V⁻¹ for B (N × M), row by row: K[n, :] = V⁻¹ B[n, :]ᵀ.
    pub(crate) fn right_solve<const N: usize>(&self, b: &SMatrix<f64, N, M>) -> SMatrix<f64, N, M> {
        let mut k = SMatrix::<f64, N, M>::zeros();
        for n in 0..N {
            let mut row = [0.0; M];
            for (m, r) in row.iter_mut().enumerate() {
                *r = b[(n, m)];
            }
            self.forward(&mut row);
            self.backward(&mut row);
            for (m, r) in row.iter().enumerate() {
                k[(n, m)] = *r;
            }
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::SmallCholesky;
    use nalgebra::{Matrix3, SMatrix, Vector3};

    #[test]
    fn solves_match_a_direct_solution() {
        let v = Matrix3::new(4.0, 2.0, 0.6, 2.0, 5.0, 1.0, 0.6, 1.0, 3.0);
        let Some(c) = SmallCholesky::new(&v) else {
            panic!("SPD matrix refused")
        };
        let nu = Vector3::new(1.0, -2.0, 0.5);
        let direct = nu.dot(&v.lu().solve(&nu).unwrap_or_default());
        assert!((c.log_det() - v.determinant().ln()).abs() < 1e-14);
        assert!((c.mahalanobis(&nu) - direct).abs() < 1e-14);
        let b = SMatrix::<f64, 4, 3>::from_fn(|i, j| (i * 3 + j) as f64 - 4.0);
        let k = c.right_solve(&b);
        assert!((k * v - b).norm() < 1e-13);
        let mut bad = v;
        bad[(2, 2)] = 0.2;
        assert!(SmallCholesky::new(&bad).is_none());
        bad[(2, 2)] = f64::NAN;
        assert!(SmallCholesky::new(&bad).is_none());
    }
}
