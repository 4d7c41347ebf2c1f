//! The stored run an RTS smoother needs: per filter epoch, the transition
//! from the previous epoch and the predicted and filtered estimates.

use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};

/// One epoch of a stored run.
#[derive(Debug, Clone, PartialEq)]
pub struct Step<const N: usize> {
    /// The filter epoch.
    pub epoch: Epoch,
    /// Φ from the previous step's epoch to this one (I for the first step).
    pub phi: SMatrix<f64, N, N>,
    /// Predicted (a-priori) state x̂⁻, before this epoch's measurements.
    pub x_pred: SVector<f64, N>,
    /// Predicted covariance P⁻.
    pub p_pred: SMatrix<f64, N, N>,
    /// Filtered (a-posteriori) state x̂⁺, after this epoch's measurements.
    pub x_filt: SVector<f64, N>,
    /// Filtered covariance P⁺.
    pub p_filt: SMatrix<f64, N, N>,
}

/// A stored filter run, oldest first.
///
/// Each state is the deviation from the nominal in force at its epoch: a
/// nominal swap shifts the step at which it happens (both x̂⁻ and x̂⁺), so
/// the smoother's differences x̂ₛ − x̂⁻ stay consistent across it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History<const N: usize> {
    /// The steps, in time order.
    pub steps: Vec<Step<N>>,
}

impl<const N: usize> History<N> {
    /// An empty history with room for `capacity` steps (recording within
    /// the capacity does not allocate).
    pub fn with_capacity(capacity: usize) -> Self {
        Self {
            steps: Vec::with_capacity(capacity),
        }
    }

    /// Starts a new step at `epoch` reached through `phi`.
    pub(crate) fn push_predicted(
        &mut self,
        epoch: Epoch,
        phi: &SMatrix<f64, N, N>,
        x: &SVector<f64, N>,
        p: &SMatrix<f64, N, N>,
    ) {
        self.steps.push(Step {
            epoch,
            phi: *phi,
            x_pred: *x,
            p_pred: *p,
            x_filt: *x,
            p_filt: *p,
        });
    }

    /// Records the estimate after a measurement at the last step.
    pub(crate) fn set_filtered(&mut self, x: &SVector<f64, N>, p: &SMatrix<f64, N, N>) {
        if let Some(s) = self.steps.last_mut() {
            s.x_filt = *x;
            s.p_filt = *p;
        }
    }

    /// Adds `dp` to the last step's P⁻ (the guard's inflation is extra
    /// process noise at this epoch) and sets its P⁺ to `p`.
    pub(crate) fn inflate_last(&mut self, dp: &SMatrix<f64, N, N>, p: &SMatrix<f64, N, N>) {
        if let Some(s) = self.steps.last_mut() {
            s.p_pred += dp;
            s.p_filt = *p;
        }
    }

    /// Shifts the last step's states by `dx` (a nominal swap).
    pub(crate) fn shift_last(&mut self, dx: &SVector<f64, N>) {
        if let Some(s) = self.steps.last_mut() {
            s.x_pred += dx;
            s.x_filt += dx;
        }
    }
}
