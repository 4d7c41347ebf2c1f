//! Rauch–Tung–Striebel smoothing of a stored run.
//!
//! Backwards from the last step: C_k = P⁺_k Φ_{k+1}ᵀ (P⁻_{k+1})⁻¹ (by a
//! Cholesky solve, no inverse), x̂ˢ_k = x̂⁺_k + C_k (x̂ˢ_{k+1} − x̂⁻_{k+1}),
//! Pˢ_k = P⁺_k + C_k (Pˢ_{k+1} − P⁻_{k+1}) C_kᵀ.

use crate::error::FusionError;
use crate::history::History;
use hifitime::Epoch;
use nalgebra::{Cholesky, SMatrix, SVector};

/// One smoothed epoch.
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed<const N: usize> {
    /// The epoch.
    pub epoch: Epoch,
    /// Smoothed deviation state.
    pub x: SVector<f64, N>,
    /// Its covariance.
    pub p: SMatrix<f64, N, N>,
}

/// The RTS smoother; it consumes a [`History`].
#[derive(Debug, Clone)]
pub struct Smoother<const N: usize> {
    history: History<N>,
}

impl<const N: usize> Smoother<N> {
    /// A smoother over a recorded run.
    pub fn new(history: History<N>) -> Self {
        Self { history }
    }

    /// Smooths the run; the result is in time order, one entry per step.
    pub fn smooth(self) -> Result<Vec<Smoothed<N>>, FusionError> {
        let steps = &self.history.steps;
        let Some(last) = steps.last() else {
            return Err(FusionError::Smoother("empty history"));
        };
        let mut out = Vec::with_capacity(steps.len());
        let mut next = Smoothed {
            epoch: last.epoch,
            x: last.x_filt,
            p: last.p_filt,
        };
        out.push(next.clone());
        for k in (0..steps.len() - 1).rev() {
            let (cur, after) = (&steps[k], &steps[k + 1]);
            let chol = Cholesky::new(after.p_pred).ok_or(FusionError::Smoother(
                "a predicted covariance is not positive definite",
            ))?;
            // C = P⁺ Φᵀ (P⁻)⁻¹  ⇔  Cᵀ = (P⁻)⁻¹ Φ P⁺.
            let c = chol.solve(&(after.phi * cur.p_filt)).transpose();
            let x = cur.x_filt + c * (next.x - after.x_pred);
            let p = cur.p_filt + c * (next.p - after.p_pred) * c.transpose();
            next = Smoothed {
                epoch: cur.epoch,
                x,
                p: (p + p.transpose()) * 0.5,
            };
            out.push(next.clone());
        }
        out.reverse();
        Ok(out)
    }
}
