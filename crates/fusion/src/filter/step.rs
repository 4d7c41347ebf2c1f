//! The acceleration-step test: a run of rejections that one unmodelled
//! step of the acceleration explains is a manoeuvre the filter missed, and
//! the filter takes the step instead of waiting for the guard to widen P.
//!
//! A staging that comes 21 s before or after the nominal's (CRS-9 flown
//! against CRS-14 as its nominal) changes the acceleration by 10–40 m/s²
//! in a second. The receiver's next fixes are all rejected, their
//! innovations growing as ½ b τ² in position and b τ in velocity; the
//! guard's unrefuted rule fired after five of them, six seconds and
//! 400 m later, and P × 100 took minutes to settle again.
//!
//! The test is the generalized likelihood ratio for a jump of unknown size
//! at an unknown time (Willsky & Jones, "A generalized likelihood ratio
//! approach to the detection and estimation of jumps in linear systems",
//! IEEE TAC 21(1), 1976), over the channel's rejections since its last
//! use (the last [`RUN_KEPT`], those within the guard's `stall_s`): for
//! each onset t₀ on a grid between the channel's last use and its first
//! rejection, the step b that best explains the run's innovations by
//! weighted least squares (rows weighted by 1/V). The best onset wins if
//!
//! - the run has at least [`MIN_DOF`] more rows than unknowns (b and t₀):
//!   two 6-row fixes, or four 3-row radar looks;
//! - b explains all but [`UNEXPLAINED_SHARE`] of the run's Σ ν²/V and at
//!   least [`MIN_EVIDENCE`] of it, and what it leaves is noise (χ² at
//!   [`RESIDUAL_CONFIDENCE`]): a constant bias (a sensor fault) grows
//!   neither as τ² in position nor as τ in velocity and is left to the
//!   gate and the guard;
//! - a drift (an error of position and velocity that was there all along,
//!   innovations growing as τ) does not explain the run as well, by
//!   Akaike's criterion: that is the guard's to widen P for;
//! - no other channel refutes the shift (the guard's Σ ((ε − H δx)² −
//!   ε²) / σ² ≤ `refute_sigma`², [`super::refute`]).
//!
//! The shift is δx = (½ b τ², b τ, b) at the current epoch (τ from t₀; the
//! acceleration part only where the layout carries one), and P grows by
//! the fit's own covariance (×[`STEP_COVARIANCE_FACTOR`]) and by the
//! onset grid's spacing as a timing error.

use super::refute::{Rejected, RUN_KEPT};
use super::Filter;
use crate::channel::MAX_OBS_DIM;
use crate::chi2::chi2_quantile;
use crate::guard::LockoutGuard;
use crate::state::{POS, VEL};
use hifitime::Epoch;
use nalgebra::{Matrix3, Matrix6, SMatrix, SVector, Vector3, Vector6};

/// Rows beyond the four unknowns (b, t₀) a run needs.
const MIN_DOF: usize = 6;
/// Share of the run's Σ ν²/V the step may leave unexplained.
const UNEXPLAINED_SHARE: f64 = 0.05;
/// What it leaves must also be noise: below the χ²(rows − 4) quantile at
/// this probability. A filter whose velocity is off grows its innovations
/// as τ, not τ², and fails here at a precise channel's σ.
const RESIDUAL_CONFIDENCE: f64 = 0.999;
/// Σ ν²/V the step must explain: χ²(3) at a false alarm of 10⁻⁶.
const MIN_EVIDENCE: f64 = 30.7;
/// The onset is sought at most this long before the run's first rejection,
/// s (after the channel's last use in any case).
const MAX_LOOKBACK_S: f64 = 2.0;
/// Onsets tried between the lookback and the first rejection, before the
/// best is refined by [`GOLDEN_ITERATIONS`] of a golden-section search.
const ONSET_STEPS: usize = 10;
/// Golden-section iterations: the bracket shrinks to 0.618³⁰ ≈ 5·10⁻⁷ of two
/// grid steps.
const GOLDEN_ITERATIONS: usize = 30;
/// The onset's spread taken into P, as a share of two grid steps: far
/// wider than the search resolves (5·10⁻⁷), as the step is a model.
const GOLDEN_SHRINK: f64 = 1e-3;
/// The fit's covariance (computed with √V, not √R) times this goes into P:
/// a real staging is a tail-off, not a step.
const STEP_COVARIANCE_FACTOR: f64 = 4.0;

/// A step that explains a run: the shift of the state and its covariance.
#[derive(Debug, Clone, Copy)]
pub(super) struct Step<const N: usize> {
    pub(super) dx: SVector<f64, N>,
    pub(super) dp: SMatrix<f64, N, N>,
}

/// The normal equations of the step at one onset.
struct Fit {
    b: Vector3<f64>,
    cov: Matrix3<f64>,
    unexplained: f64,
}

impl<const N: usize> Filter<N> {
    /// The step of the acceleration that explains channel `i`'s rejections
    /// since its last use and within `stall_s` (the last one at `epoch`), if
    /// one does.
    pub(super) fn step_explaining(
        &self,
        cfg: &LockoutGuard,
        i: usize,
        epoch: Epoch,
    ) -> Option<Step<N>> {
        let slot = &self.slots[i];
        // A rejection older than the stall window belongs to another story
        // (a station that set and rose again): one step cannot span both.
        let recent =
            || (slot.run.kept()).filter(move |r| (epoch - r.epoch).to_seconds() <= cfg.stall_s);
        let rows: usize = recent().map(|r| r.dim).sum();
        if recent().count() < 2 || rows < 4 + MIN_DOF {
            return None;
        }
        let first = recent().next()?.epoch;
        let mut lo = first - hifitime::Duration::from_seconds(MAX_LOOKBACK_S);
        if let Some(look) = slot.look.as_ref().map(|l| l.epoch()) {
            lo = lo.max(look);
        }
        let span_s = (first - lo).to_seconds();
        if span_s <= 0.0 {
            return None;
        }
        let acc = self.layout.acc();
        let t0 = best_onset(recent(), lo, span_s, acc);
        let fit = fit(recent(), t0, acc)?;
        let total: f64 = recent().map(Rejected::normalized2).sum();
        // NaN (a quantile out of range) refuses the step too.
        let noise = chi2_quantile(RESIDUAL_CONFIDENCE, (rows - 4) as f64);
        let within_noise = fit.unexplained <= noise;
        if fit.unexplained > UNEXPLAINED_SHARE * total
            || !within_noise
            || total - fit.unexplained < MIN_EVIDENCE
            || drift_explains_better(recent(), first, fit.unexplained)
            || self.step_refuted(cfg, i, epoch, &fit.b, t0)
        {
            return None;
        }
        let tau = (epoch - t0).to_seconds();
        let g = response::<N>(tau, acc);
        let onset_spread_s = span_s / ONSET_STEPS as f64 * GOLDEN_SHRINK;
        Some(Step {
            dx: g * fit.b,
            dp: step_covariance(&g, &fit, tau, onset_spread_s),
        })
    }

    /// Whether the other channels' last used measurements (within
    /// `stall_s`) would fit the step `b` from `t0` worse by more than
    /// `refute_sigma`², together, each seeing the step as it was at its
    /// own epoch (none before `t0`).
    fn step_refuted(
        &self,
        cfg: &LockoutGuard,
        i: usize,
        epoch: Epoch,
        b: &Vector3<f64>,
        t0: Epoch,
    ) -> bool {
        let acc = self.layout.acc();
        let moved2: f64 = (self.slots.iter().enumerate())
            .filter(|(j, _)| *j != i)
            .filter_map(|(_, s)| s.look.as_ref())
            .filter(|l| (epoch - l.epoch()).to_seconds() <= cfg.stall_s)
            .filter(|l| l.epoch() > t0)
            .map(|l| l.moved2(&(response::<N>((l.epoch() - t0).to_seconds(), acc) * b)))
            .sum();
        cfg.refute_sigma > 0.0 && moved2 > cfg.refute_sigma.powi(2)
    }

    /// Takes the step: shifts every estimate by `dx`, adds `dp` to every
    /// covariance, and moves the innovations at hand with the estimate.
    pub(super) fn take_step(&mut self, step: &Step<N>) {
        let shift = self.scratch.h * step.dx;
        self.scratch.innovation -= shift;
        match &mut self.bank {
            Some(bank) => {
                for j in 0..bank.k() {
                    bank.x[j] += step.dx;
                    bank.p[j] += step.dp;
                    bank.lin[j].innovation -= shift;
                }
                (self.x, self.p) = bank.combined();
            }
            None => {
                self.x += step.dx;
                self.p += step.dp;
            }
        }
        if let Some(h) = &mut self.history {
            h.shift_last(&step.dx);
            h.inflate_last(&step.dp, &self.p);
        }
    }
}

/// The onset in `span_s` after `lo` that leaves the least unexplained: the
/// best of a grid, refined by golden section (a precise velocity wants the
/// onset to a few ms: b δt₀ is its error).
fn best_onset<'a, const N: usize>(
    kept: impl Iterator<Item = &'a Rejected<N>> + Clone,
    lo: Epoch,
    span_s: f64,
    acc: Option<usize>,
) -> Epoch {
    let at = |s: f64| lo + hifitime::Duration::from_seconds(s);
    let unexplained =
        |s: f64| fit(kept.clone(), at(s), acc).map_or(f64::INFINITY, |f| f.unexplained);
    let spacing_s = span_s / ONSET_STEPS as f64;
    let coarse_s = (0..ONSET_STEPS)
        .map(|k| spacing_s * (k as f64 + 0.5))
        .min_by(|a, b| unexplained(*a).total_cmp(&unexplained(*b)))
        .unwrap_or(0.5 * span_s);
    at(golden_minimum(
        unexplained,
        (coarse_s - spacing_s).max(0.0),
        (coarse_s + spacing_s).min(span_s),
    ))
}

/// What taking the step `fit` at τ adds to P: the fit's covariance (×
/// [`STEP_COVARIANCE_FACTOR`]) through `g`, and the onset's uniform spread
/// of width `onset_spread_s` through ∂δx/∂t₀ = −(b τ, b, 0).
fn step_covariance<const N: usize>(
    g: &SMatrix<f64, N, 3>,
    fit: &Fit,
    tau: f64,
    onset_spread_s: f64,
) -> SMatrix<f64, N, N> {
    let mut j = SVector::<f64, N>::zeros();
    for k in 0..3 {
        j[POS + k] = -fit.b[k] * tau;
        j[VEL + k] = -fit.b[k];
    }
    g * (fit.cov * STEP_COVARIANCE_FACTOR) * g.transpose()
        + j * j.transpose() * (onset_spread_s * onset_spread_s / 12.0)
}

/// The least-squares step of the run's rejections `kept` with onset `t0`
/// (`acc`: where the layout's acceleration states start).
fn fit<'a, const N: usize>(
    kept: impl Iterator<Item = &'a Rejected<N>>,
    t0: Epoch,
    acc: Option<usize>,
) -> Option<Fit> {
    let (mut normal, mut rhs, mut total) = (Matrix3::zeros(), Vector3::zeros(), 0.0);
    for rej in kept {
        let tau = (rej.epoch - t0).to_seconds();
        let g = response::<N>(tau, acc);
        for r in 0..rej.dim.min(MAX_OBS_DIM) {
            let w = rej.sigma[r].powi(-2);
            let a: Vector3<f64> = (rej.h.row(r) * g).transpose();
            normal += a * a.transpose() * w;
            rhs += a * (w * rej.nu[r]);
            total += w * rej.nu[r] * rej.nu[r];
        }
    }
    let cov = normal.try_inverse()?;
    let b = cov * rhs;
    let unexplained = total - rhs.dot(&b);
    (unexplained.is_finite() && b.iter().all(|v| v.is_finite())).then_some(Fit {
        b,
        cov,
        unexplained: unexplained.max(0.0),
    })
}

/// Whether an error of position and velocity that was there all along
/// (innovations growing as τ: a drifted filter) explains the run better
/// than the step that leaves `step_unexplained`, by Akaike's criterion
/// (two unknowns more: b and t₀ against p and v).
fn drift_explains_better<'a, const N: usize>(
    kept: impl Iterator<Item = &'a Rejected<N>>,
    t_ref: Epoch,
    step_unexplained: f64,
) -> bool {
    let (mut normal, mut rhs, mut total) = (Matrix6::zeros(), Vector6::zeros(), 0.0);
    for rej in kept {
        let tau = (rej.epoch - t_ref).to_seconds();
        for r in 0..rej.dim.min(MAX_OBS_DIM) {
            let w = rej.sigma[r].powi(-2);
            let h = rej.h.row(r);
            let a = Vector6::from_fn(|k, _| {
                let axis = k % 3;
                if k < 3 {
                    h[POS + axis]
                } else {
                    h[VEL + axis] + h[POS + axis] * tau
                }
            });
            normal += a * a.transpose() * w;
            rhs += a * (w * rej.nu[r]);
            total += w * rej.nu[r] * rej.nu[r];
        }
    }
    // Rows that cannot tell p from v leave the drift undetermined: no
    // alternative then.
    let Some(inverse) = normal.try_inverse() else {
        return false;
    };
    let drift_unexplained = (total - rhs.dot(&(inverse * rhs))).max(0.0);
    drift_unexplained + 2.0 * DRIFT_UNKNOWNS < step_unexplained + 2.0 * STEP_UNKNOWNS
}

/// Unknowns of the drift (p, v) and of the step (b, t₀).
const DRIFT_UNKNOWNS: f64 = 6.0;
const STEP_UNKNOWNS: f64 = 4.0;

/// ∂x/∂b at τ after a step b of the acceleration: ½ τ² on position, τ on
/// velocity, 1 on the acceleration states if there are any.
fn response<const N: usize>(tau: f64, acc: Option<usize>) -> SMatrix<f64, N, 3> {
    let mut g = SMatrix::<f64, N, 3>::zeros();
    for k in 0..3 {
        g[(POS + k, k)] = 0.5 * tau * tau;
        g[(VEL + k, k)] = tau;
        if let Some(a) = acc {
            g[(a + k, k)] = 1.0;
        }
    }
    g
}

/// The minimum of the unimodal `f` on [a, b] by golden-section search.
fn golden_minimum(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let ratio = (5.0_f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - ratio * (b - a), a + ratio * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..GOLDEN_ITERATIONS {
        if fc < fd {
            (b, d, fd) = (d, c, fc);
            c = b - ratio * (b - a);
            fc = f(c);
        } else {
            (a, c, fc) = (c, d, fd);
            d = a + ratio * (b - a);
            fd = f(d);
        }
    }
    0.5 * (a + b)
}

const _: () = assert!(RUN_KEPT >= 2, "a step needs two rejections at least");

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn golden_section_finds_a_parabolas_vertex() {
        let vertex = 0.3172;
        let found = golden_minimum(|t| (t - vertex).powi(2) + 2.0, 0.0, 1.0);
        assert!((found - vertex).abs() < 1e-6, "{found}");
        // At the bracket's edge, the edge.
        assert!(golden_minimum(|t| t, 0.2, 0.9) - 0.2 < 1e-6);
    }

    #[test]
    fn an_exact_step_is_fitted_exactly() {
        // Two position-and-velocity looks 1 and 2 s after a step at t₀.
        let t0 = Epoch::from_tai_seconds(100.0);
        let b = Vector3::new(-17.0, 11.0, 0.5);
        let look = |tau: f64| {
            let mut r = Rejected::<9>::default();
            r.epoch = t0 + hifitime::Duration::from_seconds(tau);
            r.dim = 6;
            for k in 0..3 {
                r.h[(k, POS + k)] = 1.0;
                r.h[(3 + k, VEL + k)] = 1.0;
                r.nu[k] = 0.5 * b[k] * tau * tau;
                r.nu[3 + k] = b[k] * tau;
                r.sigma[k] = 2.0;
                r.sigma[3 + k] = 0.05;
            }
            r
        };
        let run = [look(1.0), look(2.0)];
        let f = fit(run.iter(), t0, Some(6)).unwrap();
        // Σ ν²/V is 6·10⁵ here: what is left is its rounding.
        assert!((f.b - b).norm() < 1e-9, "{:?}", f.b);
        assert!(f.unexplained < 1e-6, "{}", f.unexplained);
        // 0.1 s off: 1.7 m/s of velocity unexplained, far beyond 0.05 m/s.
        let late = fit(
            run.iter(),
            t0 + hifitime::Duration::from_seconds(0.1),
            Some(6),
        )
        .unwrap();
        assert!(late.unexplained > 100.0, "{}", late.unexplained);
        // A drift does not explain a step's τ² better.
        assert!(!drift_explains_better(
            run.iter(),
            run[0].epoch,
            f.unexplained
        ));
    }
}
