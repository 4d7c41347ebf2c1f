//! Per-channel statistics kept by the filter.

use serde::{Deserialize, Serialize};

/// What a channel's measurements have come to so far.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct ChannelStats {
    /// Measurements used in the update.
    pub used: u64,
    /// Measurements rejected by the gate, or excluded by their epoch's
    /// joint test ([`crate::epoch_test`]).
    pub rejected: u64,
    /// Measurements that could not be processed (channel error, time going
    /// backwards, a covariance that is not positive definite…).
    pub failed: u64,
    /// Current run of consecutive gate rejections (0 after a use).
    pub consecutive_rejections: u32,
    /// Longest run of consecutive gate rejections so far.
    pub longest_rejection_run: u32,
    /// Sum of the NIS νᵀV⁻¹ν of the used measurements.
    pub nis_sum: f64,
    /// Sum of the dimensions of the used measurements (the NIS's expected sum).
    pub nis_dof: u64,
    /// Times the lock-out guard fired on one of this channel's measurements.
    pub recoveries: u32,
}

impl ChannelStats {
    /// Mean NIS per degree of freedom of the used measurements (≈ 1 for a
    /// consistent filter, a little less because the gate cuts the tail);
    /// NaN before the first use.
    pub fn mean_nis_per_dof(&self) -> f64 {
        if self.nis_dof == 0 {
            f64::NAN
        } else {
            self.nis_sum / self.nis_dof as f64
        }
    }

    /// Fraction of gated measurements that the gate rejected.
    pub fn rejection_rate(&self) -> f64 {
        let gated = self.used + self.rejected;
        if gated == 0 {
            0.0
        } else {
            self.rejected as f64 / gated as f64
        }
    }

    pub(crate) fn record_used(&mut self, nis: f64, dim: usize) {
        self.used += 1;
        self.consecutive_rejections = 0;
        self.nis_sum += nis;
        self.nis_dof += dim as u64;
    }

    pub(crate) fn record_rejected(&mut self) {
        self.rejected += 1;
        self.consecutive_rejections += 1;
        self.longest_rejection_run = self.longest_rejection_run.max(self.consecutive_rejections);
    }
}
