//! Acquisition: the prior at lift-off is the vehicle on its pad, known to
//! metres, but recorded data may start in flight or from a nominal that
//! is off by hundreds of metres. Until the filter has used its first
//! measurement, a measurement the gate rejects is taken as evidence
//! against the prior, not against the measurement: the position and
//! velocity covariance is widened until that innovation sits at 1σ, and
//! the measurement is processed again.
//!
//! Only the first: a longer warm-up (Orekit's `DynamicOutlierFilter`
//! lets 10 through) widened for a gross error among the first ten of a
//! default launch (seed 3, a 60σ range at 32 s) and the estimate never
//! came back. A gross error as the very first measurement is still taken
//! in; the lock-out guard then has to recover.

use ascent_fusion::{Disposition, Filter};

/// Measurements used before the filter counts as acquired.
pub const WARM_UP_USED: u32 = 1;
/// Position and velocity states (SSK) whose prior acquisition widens.
const POS_VEL: usize = 6;

/// The acquisition state of one tracking run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Acquisition {
    used: u32,
}

impl Acquisition {
    /// After disposition `d`: if the filter is still acquiring and the gate
    /// rejected the measurement, widens the filter's position-velocity
    /// covariance by the innovation's worst (ν/σ)² and says so (the caller
    /// then processes the measurement again).
    pub fn widen<const N: usize>(&mut self, filter: &mut Filter<N>, d: &Disposition) -> bool {
        let gated = matches!(&d.outcome, Err(r) if r.is_gate());
        if self.used >= WARM_UP_USED || !gated {
            return false;
        }
        let worst = (0..d.dim)
            .map(|q| (d.innovation[q] / d.sigma[q]).powi(2))
            .filter(|r| r.is_finite())
            .fold(1.0, f64::max);
        let scale = |i: usize| if i < POS_VEL { worst.sqrt() } else { 1.0 };
        let p = filter
            .covariance()
            .map_with_location(|i, j, v| v * scale(i) * scale(j));
        filter.widen(p).is_ok()
    }

    /// Counts a used measurement towards the warm-up.
    pub fn count(&mut self, d: &Disposition) {
        self.used += d.is_used() as u32;
    }
}
