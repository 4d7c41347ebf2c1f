//! Acquisition: the prior at lift-off is the vehicle on its pad, known to
//! metres, but recorded data may start in flight or from a nominal that
//! is off by hundreds of metres. Until the filter has used its first
//! measurement, a measurement the gate rejects is taken as evidence
//! against the prior: the position and velocity covariance is widened
//! until that innovation sits at 1σ, and the measurement is processed
//! again.
//!
//! One measurement cannot tell a wrong prior from a gross measurement
//! (default launch, seed 16: the first radar row, 49σ off in azimuth, was
//! taken in whole; the next four good rows were gated out and the 20-s
//! report had NEES 2004). So the estimate after it is the moment-matched
//! mixture of both explanations, the prior as it was and the prior
//! corrected by the measurement, in equal parts: it covers either, and the
//! next measurement decides.
//!
//! Only the first: a longer warm-up (Orekit's `DynamicOutlierFilter`
//! lets 10 through) widened for a gross error among the first ten of a
//! default launch (seed 3, a 60σ range at 32 s) and the estimate never
//! came back.

use ascent_fusion::{moment_match, Disposition, Filter};
use nalgebra::{SMatrix, SVector};

/// Measurements used before the filter counts as acquired.
pub const WARM_UP_USED: u32 = 1;
/// Position and velocity states (SSK) whose prior acquisition widens.
const POS_VEL: usize = 6;
/// Weight of "the prior was right, the measurement gross" in the mixture
/// after a contradicted prior: one measurement favours neither
/// explanation.
pub const PRIOR_WEIGHT: f64 = 0.5;

/// The acquisition state of one tracking run.
#[derive(Debug, Clone, Copy, Default)]
pub struct Acquisition {
    used: u32,
}

/// The estimate a first measurement contradicted, before widening.
#[derive(Debug, Clone, Copy)]
pub struct Contradicted<const N: usize> {
    x: SVector<f64, N>,
    p: SMatrix<f64, N, N>,
    /// The innovation's worst |ν|/σ against it.
    pub worst_sigma: f64,
}

impl Acquisition {
    /// After disposition `d`: if the filter is still acquiring and the gate
    /// rejected the measurement, widens the filter's position-velocity
    /// covariance by the innovation's worst (ν/σ)² and returns the prior
    /// it replaced (the caller then processes the measurement again, and
    /// [`Contradicted::hedge`]s once it is used).
    pub fn widen<const N: usize>(
        &mut self,
        filter: &mut Filter<N>,
        d: &Disposition,
    ) -> Option<Contradicted<N>> {
        let gated = matches!(&d.outcome, Err(r) if r.is_gate());
        if self.used >= WARM_UP_USED || !gated {
            return None;
        }
        let worst = (0..d.dim)
            .map(|q| (d.innovation[q] / d.sigma[q]).powi(2))
            .filter(|r| r.is_finite())
            .fold(1.0, f64::max);
        let prior = Contradicted {
            x: *filter.state(),
            p: *filter.covariance(),
            worst_sigma: worst.sqrt(),
        };
        let scale = |i: usize| if i < POS_VEL { worst.sqrt() } else { 1.0 };
        let p = prior.p.map_with_location(|i, j, v| v * scale(i) * scale(j));
        filter.widen(p).is_ok().then_some(prior)
    }

    /// Counts a used measurement towards the warm-up.
    pub fn count(&mut self, d: &Disposition) {
        self.used += d.is_used() as u32;
    }
}

impl<const N: usize> Contradicted<N> {
    /// After the measurement was used against the widened prior: the
    /// filter's estimate becomes the mixture of this prior (weight
    /// [`PRIOR_WEIGHT`]) and the filter's posterior, moment-matched
    /// (mean, and the members' covariances plus their spread). A convex
    /// sum of positive definite matrices is one, so only a non-finite
    /// estimate is refused, and the posterior then stays.
    pub fn hedge(&self, filter: &mut Filter<N>) -> bool {
        let (x, p) = moment_match(
            &[PRIOR_WEIGHT, 1.0 - PRIOR_WEIGHT],
            &[self.x, *filter.state()],
            &[self.p, *filter.covariance()],
        );
        filter.replace_estimate(x, p).is_ok()
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;
    use ascent_fusion::{Kinematics, ProcessModel, StateLayout};
    use hifitime::Epoch;

    /// Two equal-weight Gaussians, means Δ apart: the mixture's mean is
    /// halfway and its covariance (P₀ + P₁)/2 + ΔΔᵀ/4 (the closed form of
    /// moment matching for two components).
    #[test]
    fn the_hedge_is_the_two_explanations_moment_matched() {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2020, 6, 25);
        let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.01 });
        let p0 = SMatrix::<f64, 6, 6>::identity() * 25.0;
        let mut filter =
            Filter::<6>::new(StateLayout::PV, model, t0, SVector::zeros(), p0).unwrap();
        let prior = Contradicted {
            x: SVector::zeros(),
            p: p0,
            worst_sigma: 40.0,
        };
        // What the measurement against the widened prior left.
        let x1 = SVector::<f64, 6>::from_column_slice(&[400.0, -120.0, 60.0, 8.0, 0.0, -2.0]);
        let p1 = SMatrix::<f64, 6, 6>::from_diagonal_element(9.0);
        filter.replace_estimate(x1, p1).unwrap();
        assert!(prior.hedge(&mut filter));
        let expected_p = (p0 + p1) * 0.5 + x1 * x1.transpose() * 0.25;
        assert!((filter.state() - x1 * 0.5).norm() < 1e-12);
        assert!((filter.covariance() - expected_p).norm() < 1e-9 * expected_p.norm());
        // Along Δ the mixture is wide enough for either explanation: the
        // prior's mean and the measurement's lie within 1σ.
        let sigma_along = (x1.transpose() * filter.covariance() * x1)[0].sqrt() / x1.norm();
        assert!(sigma_along >= 0.5 * x1.norm(), "{sigma_along}");
    }
}
