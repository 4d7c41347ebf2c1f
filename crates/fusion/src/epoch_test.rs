//! The joint test of one epoch's measurements against their common prior:
//! a receiver's integrity test (RAIM) done on the filter's innovations.
//!
//! A measurement tested alone against a prior far wider than its own noise
//! cannot be told from a good one: when √(H P Hᵀ) is ten times σ_R, a gross
//! error of 30 σ_R lies inside a 3σ gate, and once used it moves the
//! estimate so far that the good measurements after it are rejected. At
//! acquisition and after a loss of lock that is how a tracker goes wrong.
//! Stacked, the epoch's measurements over-determine the state, and one that
//! disagrees with the others stands out.
//!
//! The test (Baarda's data snooping, with a prior): ν the stacked
//! innovations, S = H P Hᵀ + R, the global statistic T = νᵀ S⁻¹ ν against
//! χ²_m. While T fails, each measurement k's share is
//! T_k = b_kᵀ ((S⁻¹)_kk)⁻¹ b_k with b = S⁻¹ ν, χ²_{d_k} under H₀; and
//! T − T_k is exactly the global statistic without k (a Schur complement).
//! The measurement whose share is most significant is excluded, and the
//! test repeated. Exclusions stand only if the rest then pass: when no
//! one or two measurements explain the misfit, the prior is what is wrong,
//! and that is the lock-out guard's business, not this test's.
//!
//! The test runs on the prior widened by [`PRIOR_WIDENING`], so that what
//! convicts a measurement is the other measurements of its epoch, not the
//! prior. A prior wrong by a few σ (an engine cutoff earlier than the
//! nominal's) makes a precise measurement disagree with it, and with the
//! imprecise ones beside it, which cannot see the difference; excluding it
//! would hide from the guard exactly the evidence it needs. Widened so,
//! the test is the receiver's own: the epoch's measurements fitted by
//! least squares, the prior only regularizing what they leave open.

use crate::channel::{Linearization, MAX_OBS_DIM};
use crate::chi2::chi2_quantile;
use nalgebra::{DMatrix, DVector, SMatrix, SVector};

/// The false-alarm rate of each test (global and per measurement): at
/// most one prior-dominated epoch in a thousand has a good measurement
/// excluded.
pub const EPOCH_TEST_FALSE_ALARM: f64 = 1e-3;

/// At most this many measurements are excluded from one epoch: the
/// default scenario's receiver makes independent gross pseudoranges at
/// 0.2 % a measurement (docs/scenario.md), so two in one epoch of 40 is
/// 3 in 1,000, three 8 in 100,000; more than two wrong at once is a
/// wrong prior, not bad measurements.
pub const MAX_EPOCH_EXCLUSIONS: usize = 2;

/// The epoch is tested when a measurement's predicted variance H P Hᵀ is
/// this many times its noise R (in some row): √(H P Hᵀ) ≥ 10 σ_R, where a
/// 3σ gate passes a gross error of 30 σ_R, the smallest the default
/// scenario's sensors make (docs/scenario.md). A tracker on its data sits
/// near 0.1–1.
pub const PRIOR_DOMINANCE: f64 = 100.0;

/// The factor on the prior's covariance in the test (σ × 100): a
/// measurement is convicted by the others of its epoch, the prior kept
/// only to fix what they leave undetermined. × 100 (σ × 10) was not
/// enough: on the real CRS-9 flight, a second after a MECO 21 s before the
/// nominal's, the fix's velocity was 34 m/s off a prior of σ 0.43 m/s,
/// 8σ of that prior widened so, and two radars that see no velocity could
/// not speak for it. Numerically S then spans about 10⁷ (a prior of 6 km
/// against ranges of 1.3 m), far inside what a Cholesky factor in f64
/// resolves.
pub const PRIOR_WIDENING: f64 = 1e4;

/// max over rows of (H P Hᵀ)_rr / R_rr: how far the prior dominates the
/// measurement's own noise (∞ for a row with R_rr = 0 and a prior).
pub fn prior_dominance<const N: usize>(p: &SMatrix<f64, N, N>, lin: &Linearization<N>) -> f64 {
    rows_dominance(p, &lin.h, &lin.r.diagonal(), lin.dim)
}

/// [`prior_dominance`] of the first `dim` rows of `h`, R's diagonal `r`.
pub(crate) fn rows_dominance<const N: usize>(
    p: &SMatrix<f64, N, N>,
    h: &SMatrix<f64, MAX_OBS_DIM, N>,
    r: &SVector<f64, MAX_OBS_DIM>,
    dim: usize,
) -> f64 {
    (0..dim)
        .map(|q| {
            let row = h.row(q);
            (row * p * row.transpose())[(0, 0)] / r[q]
        })
        .fold(0.0, f64::max)
}

/// One measurement the test excluded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Exclusion {
    /// Its index in the epoch's list.
    pub index: usize,
    /// Its share T_k of the global statistic.
    pub statistic: f64,
    /// χ²_{d_k} at 1 − [`EPOCH_TEST_FALSE_ALARM`], which T_k exceeded.
    pub threshold: f64,
}

/// What the joint test found over one epoch.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EpochVerdict {
    /// Rows stacked (the sum of the measurements' dimensions).
    pub rows: usize,
    /// The global statistic T over every measurement.
    pub statistic: f64,
    /// Its threshold χ²_rows at 1 − [`EPOCH_TEST_FALSE_ALARM`].
    pub threshold: f64,
    /// T over the measurements left once the exclusions are made.
    pub statistic_after: f64,
    /// The measurements excluded, most significant first (empty when the
    /// epoch passes, or when no [`MAX_EPOCH_EXCLUSIONS`] of them explain
    /// its misfit).
    pub excluded: Vec<Exclusion>,
}

/// The stacked innovations, partials and noise of an epoch.
struct Stack {
    /// Row range of each measurement.
    spans: Vec<(usize, usize)>,
    /// H P Hᵀ + R over all rows.
    s: DMatrix<f64>,
    nu: DVector<f64>,
}

impl Stack {
    fn new<const N: usize>(p: &SMatrix<f64, N, N>, lins: &[Linearization<N>]) -> Self {
        let mut spans = Vec::with_capacity(lins.len());
        let mut m = 0;
        for lin in lins {
            spans.push((m, m + lin.dim));
            m += lin.dim;
        }
        let mut h = DMatrix::<f64>::zeros(m, N);
        let mut r = DMatrix::<f64>::zeros(m, m);
        let mut nu = DVector::<f64>::zeros(m);
        for (lin, &(a, b)) in lins.iter().zip(&spans) {
            let d = b - a;
            h.view_mut((a, 0), (d, N)).copy_from(&lin.h.rows(0, d));
            r.view_mut((a, a), (d, d))
                .copy_from(&lin.r.view((0, 0), (d, d)));
            nu.rows_mut(a, d).copy_from(&lin.innovation.rows(0, d));
        }
        let s = &h * p * h.transpose() + r;
        Self { spans, s, nu }
    }

    /// The Cholesky factor of S over the measurements in `keep`, their
    /// stacked ν, and T = νᵀS⁻¹ν; `None` when S is not positive definite.
    fn statistic(&self, keep: &[bool]) -> Option<Kept> {
        let rows: Vec<usize> = self
            .spans
            .iter()
            .zip(keep)
            .filter(|(_, &k)| k)
            .flat_map(|(&(a, b), _)| a..b)
            .collect();
        let s = self.s.select_rows(&rows).select_columns(&rows);
        let nu = self.nu.select_rows(&rows);
        let chol = s.cholesky()?;
        let b = chol.solve(&nu);
        Some(Kept {
            total: nu.dot(&b),
            chol,
            b,
        })
    }

    /// The share T_k of each measurement in `keep` (`None` for one left
    /// out, or whose block of S⁻¹ is not positive definite).
    fn shares(&self, keep: &[bool], kept: &Kept) -> Vec<Option<f64>> {
        let s_inv = kept.chol.inverse();
        let mut at = 0;
        self.spans
            .iter()
            .zip(keep)
            .map(|(&(a, e), &k)| {
                if !k {
                    return None;
                }
                let d = e - a;
                let block = s_inv.view((at, at), (d, d)).clone_owned();
                let bk = kept.b.rows(at, d).clone_owned();
                at += d;
                block.cholesky().map(|c| bk.dot(&c.solve(&bk)))
            })
            .collect()
    }
}

/// The test over the measurements kept.
struct Kept {
    /// T = νᵀS⁻¹ν.
    total: f64,
    chol: nalgebra::Cholesky<f64, nalgebra::Dyn>,
    /// S⁻¹ν.
    b: DVector<f64>,
}

/// The joint test of `lins`, each linearized at the same prior of
/// covariance `p` (module docs; the test widens it by [`PRIOR_WIDENING`]).
pub fn joint_test<const N: usize>(
    p: &SMatrix<f64, N, N>,
    lins: &[Linearization<N>],
) -> EpochVerdict {
    let stack = Stack::new(&(p * PRIOR_WIDENING), lins);
    let rows = stack.nu.len();
    let quantile = |dof: usize| chi2_quantile(1.0 - EPOCH_TEST_FALSE_ALARM, dof as f64);
    let mut keep = vec![true; lins.len()];
    let mut verdict = EpochVerdict {
        rows,
        threshold: quantile(rows),
        ..EpochVerdict::default()
    };
    let mut left = rows;
    loop {
        let Some(kept) = stack.statistic(&keep) else {
            verdict.excluded.clear();
            return verdict;
        };
        if verdict.excluded.is_empty() {
            verdict.statistic = kept.total;
        }
        verdict.statistic_after = kept.total;
        if kept.total <= quantile(left) {
            return verdict;
        }
        let worst = stack
            .shares(&keep, &kept)
            .iter()
            .enumerate()
            .filter_map(|(k, s)| s.map(|s| (k, s, quantile(lins[k].dim))))
            .max_by(|a, b| (a.1 / a.2).total_cmp(&(b.1 / b.2)));
        match worst {
            Some((index, statistic, threshold))
                if statistic > threshold && verdict.excluded.len() < MAX_EPOCH_EXCLUSIONS =>
            {
                keep[index] = false;
                left -= lins[index].dim;
                verdict.excluded.push(Exclusion {
                    index,
                    statistic,
                    threshold,
                });
            }
            // No one measurement stands out, or too many would have to go:
            // the prior, not a measurement, is wrong.
            _ => {
                verdict.excluded.clear();
                verdict.statistic_after = verdict.statistic;
                return verdict;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scalar measurement of h·x with noise σ² = r and innovation ν.
    fn scalar(h: [f64; 2], nu: f64, r: f64) -> Linearization<2> {
        let mut lin = Linearization::<2> {
            dim: 1,
            ..Linearization::default()
        };
        lin.h[(0, 0)] = h[0];
        lin.h[(0, 1)] = h[1];
        lin.innovation[0] = nu;
        lin.r[(0, 0)] = r;
        lin
    }

    #[test]
    fn the_share_of_a_measurement_is_the_statistic_it_removes() {
        // T − T_k is the global statistic without k, by the Schur
        // complement: checked against a test run without k.
        let p = SMatrix::<f64, 2, 2>::new(400.0, 30.0, 30.0, 900.0);
        let lins = [
            scalar([1.0, 0.0], 3.0, 1.0),
            scalar([0.0, 1.0], -2.0, 2.0),
            scalar([1.0, 1.0], 40.0, 1.5),
            scalar([1.0, -0.5], 1.0, 1.0),
        ];
        let stack = Stack::new(&p, &lins);
        let all = stack.statistic(&[true; 4]).unwrap();
        let shares = stack.shares(&[true; 4], &all);
        for k in 0..4 {
            let mut keep = [true; 4];
            keep[k] = false;
            let without = stack.statistic(&keep).unwrap().total;
            let (all, share) = (all.total, shares[k].unwrap());
            assert!((all - share - without).abs() < 1e-9 * all, "{k}");
        }
    }

    #[test]
    fn a_gross_measurement_under_a_wide_prior_is_excluded_and_only_it() {
        // σ 30 m of prior on two states, four measurements of σ 1 m: the
        // third is 60 m off (2σ of its predicted spread, inside any gate).
        let p = SMatrix::<f64, 2, 2>::identity() * 900.0;
        let lins = [
            scalar([1.0, 0.0], 0.5, 1.0),
            scalar([0.0, 1.0], -0.8, 1.0),
            scalar([1.0, 1.0], 60.0, 1.0),
            scalar([1.0, -1.0], 0.3, 1.0),
            scalar([0.6, 0.8], -0.2, 1.0),
        ];
        assert!(prior_dominance(&p, &lins[2]) > PRIOR_DOMINANCE);
        let v = joint_test(&p, &lins);
        assert_eq!(v.excluded.len(), 1, "{v:?}");
        assert_eq!(v.excluded[0].index, 2);
        assert!(
            v.statistic > v.threshold && v.statistic_after < 5.0,
            "{v:?}"
        );
    }

    #[test]
    fn a_precise_measurement_only_the_prior_contradicts_is_kept() {
        // σ 2 m of prior; a measurement of σ 1 m 12 m off (6σ of the prior:
        // the gate rejects it) beside two of σ 60 m, which cannot tell.
        let p = SMatrix::<f64, 2, 2>::identity() * 4.0;
        let lins = [
            scalar([1.0, 0.0], 12.0, 1.0),
            scalar([1.0, 0.0], 30.0, 3600.0),
            scalar([0.0, 1.0], -20.0, 3600.0),
        ];
        let v = joint_test(&p, &lins);
        assert!(v.excluded.is_empty(), "{v:?}");
    }

    #[test]
    fn a_consistent_epoch_and_a_wrong_prior_exclude_nothing() {
        let p = SMatrix::<f64, 2, 2>::identity() * 900.0;
        let good = [
            scalar([1.0, 0.0], 0.5, 1.0),
            scalar([0.0, 1.0], -0.8, 1.0),
            scalar([1.0, 1.0], -0.1, 1.0),
            scalar([1.0, -1.0], 1.2, 1.0),
        ];
        assert!(joint_test(&p, &good).excluded.is_empty());
        // Every measurement agrees on a state 200 m from a prior of σ 1 cm
        // (1 m widened): the prior is wrong; no exclusion may "explain" it.
        let tight = SMatrix::<f64, 2, 2>::identity() * 1e-4;
        let shifted = [
            scalar([1.0, 0.0], 200.0, 1.0),
            scalar([0.0, 1.0], 200.0, 1.0),
            scalar([1.0, 1.0], 400.0, 1.0),
            scalar([1.0, -1.0], 0.0, 1.0),
            scalar([0.6, 0.8], 280.0, 1.0),
        ];
        let v = joint_test(&tight, &shifted);
        assert!(v.statistic > v.threshold && v.excluded.is_empty(), "{v:?}");
    }
}
