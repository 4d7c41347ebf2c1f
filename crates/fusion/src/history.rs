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

/// Most memory a recorded history may take, bytes (1 GiB): a run longer
/// than that (millions of filter epochs) is not smoothed, and says so,
/// rather than exhausting memory.
pub const MAX_HISTORY_BYTES: usize = 1 << 30;

/// A stored filter run, oldest first.
///
/// Each state is the deviation from the nominal in force at its epoch: a
/// nominal swap shifts the step at which it happens (both x̂⁻ and x̂⁺), so
/// the smoother's differences x̂ₛ − x̂⁻ stay consistent across it.
///
/// At most [`History::max_steps`] steps are kept: at the next one the
/// history is dropped, its memory freed, and [`History::overflowed`] says
/// so; nothing more is recorded.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History<const N: usize> {
    /// The steps, in time order.
    pub steps: Vec<Step<N>>,
    /// Set when the run outgrew the limit (the steps are then dropped).
    overflowed: bool,
    /// The limit; 0 stands for [`History::max_steps`]'s default.
    limit: usize,
}

impl<const N: usize> History<N> {
    /// An empty history with room for `capacity` steps (recording within
    /// the capacity does not allocate), kept within [`MAX_HISTORY_BYTES`].
    pub fn with_capacity(capacity: usize) -> Self {
        Self::with_limit(capacity, Self::default_max_steps())
    }

    /// As [`History::with_capacity`], keeping at most `max_steps` steps.
    pub fn with_limit(capacity: usize, max_steps: usize) -> Self {
        let max_steps = max_steps.max(1);
        Self {
            steps: Vec::with_capacity(capacity.min(max_steps)),
            overflowed: false,
            limit: max_steps,
        }
    }

    fn default_max_steps() -> usize {
        MAX_HISTORY_BYTES / std::mem::size_of::<Step<N>>().max(1)
    }

    /// The most steps this history keeps.
    pub fn max_steps(&self) -> usize {
        match self.limit {
            0 => Self::default_max_steps(),
            n => n,
        }
    }

    /// Whether the run outgrew [`History::max_steps`] (and was dropped).
    pub fn overflowed(&self) -> bool {
        self.overflowed
    }

    /// Starts a new step at `epoch` reached through `phi`.
    pub(crate) fn push_predicted(
        &mut self,
        epoch: Epoch,
        phi: &SMatrix<f64, N, N>,
        x: &SVector<f64, N>,
        p: &SMatrix<f64, N, N>,
    ) {
        if self.overflowed {
            return;
        }
        if self.steps.len() >= self.max_steps() {
            // Dropped whole: a smoother over part of a run would be
            // mistaken for one over all of it.
            self.overflowed = true;
            self.steps = Vec::new();
            return;
        }
        self.steps.push(Step {
            epoch,
            phi: *phi,
            x_pred: *x,
            p_pred: *p,
            x_filt: *x,
            p_filt: *p,
        });
    }

    /// Drops every step and the overflow (a reset: nothing before it is
    /// smoothed).
    pub(crate) fn clear(&mut self) {
        self.steps.clear();
        self.overflowed = false;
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

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn a_history_past_its_limit_is_dropped_and_says_so() {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let (phi, x, p) = (
            SMatrix::<f64, 2, 2>::identity(),
            SVector::zeros(),
            SMatrix::identity(),
        );
        let mut h = History::<2>::with_limit(1000, 3);
        for k in 0..3 {
            h.push_predicted(
                t0 + hifitime::Duration::from_seconds(k as f64),
                &phi,
                &x,
                &p,
            );
        }
        assert_eq!((h.steps.len(), h.overflowed()), (3, false));
        h.push_predicted(t0 + hifitime::Duration::from_seconds(3.0), &phi, &x, &p);
        assert!(h.overflowed() && h.steps.is_empty() && h.steps.capacity() == 0);
        // Nothing more is recorded, and the other updates do nothing.
        h.push_predicted(t0 + hifitime::Duration::from_seconds(4.0), &phi, &x, &p);
        h.set_filtered(&x, &p);
        assert!(h.steps.is_empty());
        // A reset starts afresh.
        h.clear();
        h.push_predicted(t0, &phi, &x, &p);
        assert_eq!((h.steps.len(), h.overflowed()), (1, false));
        // The default limit is a gigabyte's worth: 15-state steps.
        let big = History::<15>::with_capacity(16);
        let step_bytes = std::mem::size_of::<Step<15>>();
        assert_eq!(big.max_steps(), MAX_HISTORY_BYTES / step_bytes);
        assert!(big.max_steps() > 100_000, "{}", big.max_steps());
    }
}
