//! Measurement noise from the data: a channel whose σ was given too small
//! (a receiver noisier than its specification, the wrong setting in a
//! study) would otherwise be rejected by its own gate most of the time,
//! the rest used with too much weight, and the lock-out guard would
//! inflate the whole covariance again and again.
//!
//! Per channel and observation component, the filter keeps the last
//! [`WINDOW`] differences of successive innovations. A difference cancels
//! what the innovations share from one epoch to the next (the state's
//! error, a bias) and keeps the white part: the mean of Δν² is ≈ 2R + p, p the two
//! epochs' prediction variances H P⁻ Hᵀ (a consistent filter's
//! innovations are white). The robust mean (median, so gross errors do
//! not count) of Δν²/(2R + p) is ρ; R too small by λ gives
//! ρ = (2λR + p)/(2R + p), solved for λ. When λ exceeds
//! [`NoiseAdaptation::threshold`] the component's R is scaled by it (at
//! most `max_scale`), otherwise it stays as given. A precise channel that
//! the *filter* disagrees with is never de-weighted: its innovations are
//! large but agree from one epoch to the next; nor is one whose
//! innovations jump because the prediction is uncertain (an event
//! window): p carries that.

use crate::channel::{Linearization, MAX_OBS_DIM};
use hifitime::Epoch;
use serde::{Deserialize, Serialize};

/// Innovation differences kept per component.
pub const WINDOW: usize = 32;
/// Differences needed before the estimate is used.
const MIN_SAMPLES: usize = 16;
/// median(Δ²) = (0.6745 σ_Δ)² for a normal Δ.
const MEDIAN_TO_VARIANCE: f64 = 1.0 / (0.674_489_750_196_081_7 * 0.674_489_750_196_081_7);

/// Parameters of the adaptation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct NoiseAdaptation {
    /// λ above which R is scaled: 10 (σ more than 3.2× too small). A
    /// channel that dominates the estimate makes its successive
    /// innovations correlated, which can read as up to 3; and while the
    /// filter is wrong and being pulled between stations their
    /// innovations jump too: at 4, the default launch with Baikonur's
    /// ranges 1 km long from lift-off recovered at 320 s instead of 212 s.
    /// A σ up to 3× too small is left to the gate and the guard.
    pub threshold: f64,
    /// Largest factor on R (400: σ × 20).
    pub max_scale: f64,
    /// Successive innovations further apart than this are not
    /// differenced (the state moves on between them), s.
    pub max_gap_s: f64,
}

impl Default for NoiseAdaptation {
    fn default() -> Self {
        Self {
            threshold: 10.0,
            max_scale: 400.0,
            max_gap_s: 5.0,
        }
    }
}

/// One channel's running estimate.
#[derive(Debug, Clone)]
pub(crate) struct NoiseEstimate {
    /// Epoch, innovation and prediction variance H P⁻ Hᵀ of the last one.
    last: [Option<(Epoch, f64, f64)>; MAX_OBS_DIM],
    /// Δν² / (2R + p) of the last ones.
    squares: [[f64; WINDOW]; MAX_OBS_DIM],
    count: [usize; MAX_OBS_DIM],
    /// The factor on R per observation component.
    scale: [f64; MAX_OBS_DIM],
}

impl Default for NoiseEstimate {
    fn default() -> Self {
        Self {
            last: [None; MAX_OBS_DIM],
            squares: [[0.0; WINDOW]; MAX_OBS_DIM],
            count: [0; MAX_OBS_DIM],
            scale: [1.0; MAX_OBS_DIM],
        }
    }
}

impl NoiseEstimate {
    /// The factor on R of observation component `c`.
    pub(crate) fn scale(&self, c: usize) -> f64 {
        self.scale.get(c).copied().unwrap_or(1.0)
    }

    /// Scales R of `lin` by the current factors (R_qj · √(λ_q λ_j)).
    pub(crate) fn apply<const N: usize>(&self, lin: &mut Linearization<N>) {
        let dim = lin.dim.min(MAX_OBS_DIM);
        for q in 0..dim {
            for j in 0..dim {
                let (cq, cj) = (lin.component[q] as usize, lin.component[j] as usize);
                lin.r[(q, j)] *= (self.scale(cq) * self.scale(cj)).sqrt();
            }
        }
    }

    /// Takes the innovations of a gated measurement (`lin`, with R as the
    /// channel gave it; `prediction_variance[q]` = H P⁻ Hᵀ of row q) and
    /// updates the factors.
    pub(crate) fn record<const N: usize>(
        &mut self,
        cfg: &NoiseAdaptation,
        epoch: Epoch,
        lin: &Linearization<N>,
        prediction_variance: &[f64; MAX_OBS_DIM],
    ) {
        for (q, &p) in prediction_variance.iter().enumerate().take(lin.dim) {
            let c = (lin.component[q] as usize).min(MAX_OBS_DIM - 1);
            let (nu, r) = (lin.innovation[q], lin.r[(q, q)]);
            let previous = self.last[c].replace((epoch, nu, p));
            let Some((t, nu_then, p_then)) = previous else {
                continue;
            };
            if (epoch - t).to_seconds().abs() > cfg.max_gap_s || r <= 0.0 {
                continue;
            }
            let slot = self.count[c] % WINDOW;
            self.squares[c][slot] = (nu - nu_then).powi(2) / (2.0 * r + p + p_then);
            self.count[c] += 1;
            let n = self.count[c].min(WINDOW);
            if n >= MIN_SAMPLES {
                let mut window = self.squares[c];
                let (_, median, _) = window[..n].select_nth_unstable_by(n / 2, f64::total_cmp);
                let rho = *median * MEDIAN_TO_VARIANCE;
                let k = (p + p_then) / (2.0 * r);
                let lambda = rho * (1.0 + k) - k;
                self.scale[c] = if lambda > cfg.threshold {
                    lambda.min(cfg.max_scale)
                } else {
                    1.0
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use hifitime::Duration;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    fn lin(nu: f64, r: f64) -> Linearization<6> {
        let mut l = Linearization::<6> {
            dim: 1,
            ..Default::default()
        };
        l.innovation[0] = nu;
        l.r[(0, 0)] = r;
        l
    }

    /// White noise 8× larger than told is found to within its sampling
    /// error (a 32-sample median: ±25 % in variance); noise as told, or a
    /// constant bias on top of it (the filter's error, not noise), is left
    /// alone; so are jumps the prediction's own variance explains.
    #[test]
    fn finds_white_noise_larger_than_told_and_ignores_a_bias() {
        let t0 = Epoch::from_gregorian_utc_at_midnight(2025, 1, 1);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let cfg = NoiseAdaptation::default();
        for (true_sigma, bias, expect) in [(8.0, 0.0, 64.0), (1.0, 0.0, 1.0), (1.0, 50.0, 1.0)] {
            let mut e = NoiseEstimate::default();
            let normal = Normal::new(0.0, true_sigma).unwrap();
            for k in 0..200 {
                let nu = bias + normal.sample(&mut rng);
                e.record(
                    &cfg,
                    t0 + Duration::from_seconds(k as f64),
                    &lin(nu, 1.0),
                    &[0.0; 6],
                );
            }
            let s = e.scale(0);
            assert!(
                (s / expect - 1.0).abs() < 0.5,
                "σ {true_sigma}, bias {bias}: {s}"
            );
        }
        // Innovations of σ 8 where the prediction itself is uncertain by
        // 8 (H P⁻ Hᵀ = 63, R = 1): as expected, nothing to scale.
        let mut e = NoiseEstimate::default();
        let normal = Normal::new(0.0, 8.0).unwrap();
        for k in 0..200 {
            let p = [63.0, 0.0, 0.0, 0.0, 0.0, 0.0];
            let nu = normal.sample(&mut rng);
            e.record(
                &cfg,
                t0 + Duration::from_seconds(k as f64),
                &lin(nu, 1.0),
                &p,
            );
        }
        assert_eq!(e.scale(0), 1.0);
    }

    #[test]
    fn scales_r_by_the_factors_of_its_components() {
        let mut e = NoiseEstimate::default();
        e.scale[0] = 4.0;
        e.scale[1] = 9.0;
        let mut l = Linearization::<6> {
            dim: 2,
            component: [0, 1, 0, 0, 0, 0],
            ..Default::default()
        };
        l.r[(0, 0)] = 1.0;
        l.r[(1, 1)] = 1.0;
        l.r[(0, 1)] = 0.5;
        l.r[(1, 0)] = 0.5;
        e.apply(&mut l);
        assert_eq!((l.r[(0, 0)], l.r[(1, 1)], l.r[(0, 1)]), (4.0, 9.0, 3.0));
    }
}
