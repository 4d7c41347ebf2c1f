//! Filter consistency: NEES and NIS with their χ² bounds.
//!
//! For a consistent filter the normalized estimation error squared
//! ε = (x − x̂)ᵀ P⁻¹ (x − x̂) of an n-state estimate is χ²(n); the mean of M
//! independent values is χ²(M n)/M, so its two-sided band at confidence c is
//! [χ²_{(1−c)/2}(Mn)/M, χ²_{(1+c)/2}(Mn)/M] (Bar-Shalom et al., §5.4).
//! The same holds for the NIS of m-dimensional innovations.

use crate::chi2::chi2_quantile;
use nalgebra::{Cholesky, SMatrix, SVector};

/// NEES (x_true − x̂)ᵀ P⁻¹ (x_true − x̂), by a Cholesky solve; `None` if P
/// is not positive definite.
pub fn nees<const N: usize>(
    x_true: &SVector<f64, N>,
    x_est: &SVector<f64, N>,
    p: &SMatrix<f64, N, N>,
) -> Option<f64> {
    let chol = Cholesky::new(*p)?;
    let e = x_true - x_est;
    let w = chol.l().solve_lower_triangular(&e)?;
    Some(w.norm_squared())
}

/// The two-sided band [lo, hi] for the mean of `samples` χ²(`dof`) values
/// at `confidence` (e.g. 0.95).
pub fn mean_chi2_band(samples: usize, dof: usize, confidence: f64) -> (f64, f64) {
    let m = samples as f64;
    let k = m * dof as f64;
    let tail = 0.5 * (1.0 - confidence);
    (chi2_quantile(tail, k) / m, chi2_quantile(1.0 - tail, k) / m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn nees_of_a_diagonal_covariance() {
        let p = Matrix2::new(4.0, 0.0, 0.0, 9.0);
        let v = nees(&Vector2::new(2.0, 3.0), &Vector2::zeros(), &p);
        assert!(v.is_some_and(|v| (v - 2.0).abs() < 1e-14));
        assert!(nees(&Vector2::zeros(), &Vector2::zeros(), &Matrix2::zeros()).is_none());
    }

    #[test]
    fn band_brackets_the_dof() {
        let (lo, hi) = mean_chi2_band(100, 6, 0.95);
        assert!((lo - 5.340_185_504_659).abs() < 1e-9 && (hi - 6.697_691_522_164).abs() < 1e-9);
    }
}
