//! The guard's third rule ([`crate::guard`]): one channel whose rejected
//! measurements agree among themselves, while no other channel could have
//! told that the filter is wrong, is taken as evidence against the filter.
//!
//! A precise receiver rejected by a drifted filter and a biased one look
//! the same from the channel itself: both give innovations that agree from
//! one measurement to the next. What tells them apart is the other
//! channels: the correction the rejected data ask for (the state shift
//! δx = P Hᵀ (H P Hᵀ)⁻¹ ν that would explain them exactly) would have moved
//! another channel's last used measurement by H' δx. Beyond `refute_sigma`
//! of that measurement's σ, the other channel would have seen it, so the
//! rejected channel is at fault; within it (radar of 60 m against fixes of
//! 2 m), nobody can refute the rejected channel and the filter gives way.

use super::Filter;
use crate::channel::MAX_OBS_DIM;
use crate::guard::LockoutGuard;
use crate::small_chol::SmallCholesky;
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};

/// A channel's last used measurement: the partials and σ with which it
/// would see a shift of the state.
#[derive(Debug, Clone, Copy)]
pub(super) struct Look<const N: usize> {
    epoch: Epoch,
    dim: usize,
    h: SMatrix<f64, MAX_OBS_DIM, N>,
    sigma: SVector<f64, MAX_OBS_DIM>,
}

/// A channel's current run of gate rejections that agree among themselves.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct AgreeingRun {
    /// Rejections in the run.
    pub(super) len: u32,
    last: Option<Rejected>,
}

#[derive(Debug, Clone, Copy)]
struct Rejected {
    component: [u8; MAX_OBS_DIM],
    nu: SVector<f64, MAX_OBS_DIM>,
    sigma: SVector<f64, MAX_OBS_DIM>,
}

/// The unrefuted rule inflates P until the tripping measurement lies within
/// this many σ on every component (inside a 3σ gate, with a margin).
const ADMIT_SIGMA: f64 = 2.0;

/// Two successive innovations agree when each component's difference is
/// within this many σ of a difference of two independent draws (√2 σ), or
/// within [`AGREEMENT_REL`] of the larger of the two: a filter drifting
/// away gives innovations that grow smoothly, gross errors ones that jump.
const AGREEMENT_SIGMA: f64 = 3.0;
/// Relative change of successive innovations that still agree.
const AGREEMENT_REL: f64 = 0.5;

impl AgreeingRun {
    /// Adds a gate rejection (innovation ν, σ = √V per row).
    pub(super) fn rejected(
        &mut self,
        dim: usize,
        component: [u8; MAX_OBS_DIM],
        nu: SVector<f64, MAX_OBS_DIM>,
        sigma: SVector<f64, MAX_OBS_DIM>,
    ) {
        let agrees = self.last.is_some_and(|l| {
            l.component == component
                && (0..dim).all(|r| {
                    let spread = std::f64::consts::SQRT_2 * l.sigma[r].max(sigma[r]);
                    let change = (nu[r] - l.nu[r]).abs();
                    change <= AGREEMENT_SIGMA * spread
                        || change <= AGREEMENT_REL * nu[r].abs().max(l.nu[r].abs())
                })
        });
        self.len = if agrees { self.len + 1 } else { 1 };
        self.last = Some(Rejected {
            component,
            nu,
            sigma,
        });
    }

    /// The channel was used, or the guard fired: the run ends.
    pub(super) fn end(&mut self) {
        *self = Self::default();
    }
}

impl<const N: usize> Look<N> {
    /// The look of the measurement in `scratch` of `filter`, with σ.
    pub(super) fn new(filter: &Filter<N>, epoch: Epoch, sigma: SVector<f64, MAX_OBS_DIM>) -> Self {
        Self {
            epoch,
            dim: filter.scratch.dim,
            h: filter.scratch.h,
            sigma,
        }
    }

    /// Whether this measurement would have seen the shift `dx` (a row
    /// moved beyond `k` σ).
    fn sees(&self, dx: &SVector<f64, N>, k: f64) -> bool {
        let moved = self.h * dx;
        (0..self.dim).any(|r| moved[r].abs() > k * self.sigma[r])
    }
}

impl<const N: usize> Filter<N> {
    /// Whether channel `i`'s run of agreeing rejections is long enough,
    /// other channels have been used within the stall window, and none of
    /// them refutes the shift the measurement in `scratch` asks for.
    pub(super) fn unrefuted<const M: usize>(
        &self,
        cfg: &LockoutGuard,
        i: usize,
        epoch: Epoch,
    ) -> bool {
        if cfg.refute_sigma <= 0.0 || self.slots[i].run.len < cfg.consecutive {
            return false;
        }
        let Some(dx) = self.requested_shift::<M>() else {
            return false;
        };
        let mut recent = self
            .slots
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .filter_map(|(_, s)| s.look)
            .filter(|l| (epoch - l.epoch).to_seconds() <= cfg.stall_s)
            .peekable();
        // With no other channel in use the stall rule is the one to judge.
        recent.peek().is_some() && recent.all(|l| !l.sees(&dx, cfg.refute_sigma))
    }

    /// The factor on P that brings every component of the measurement in
    /// `scratch` within [`ADMIT_SIGMA`] σ: λ·(HPHᵀ)_qq + R_qq ≥ ν_q²/k².
    /// Inflating by the guard's fixed factor instead would also blow up
    /// the states no channel observes well (a receiver's bias), which then
    /// take minutes to settle again.
    pub(super) fn admitting_inflation(&self) -> f64 {
        let lin = &self.scratch;
        (0..lin.dim.min(MAX_OBS_DIM))
            .map(|q| {
                let h = lin.h.row(q);
                let hph = (h * self.p * h.transpose())[(0, 0)];
                let need = (lin.innovation[q] / ADMIT_SIGMA).powi(2) - lin.r[(q, q)];
                if hph > 0.0 {
                    need / hph
                } else {
                    1.0
                }
            })
            .fold(1.0, f64::max)
    }

    /// δx = P Hᵀ (H P Hᵀ)⁻¹ ν: the least shift (in the metric of P) that
    /// makes the prediction match the measurement in `scratch` exactly.
    fn requested_shift<const M: usize>(&self) -> Option<SVector<f64, N>> {
        let lin = &self.scratch;
        let dim = lin.dim.min(M);
        let mut h = SMatrix::<f64, M, N>::zeros();
        let mut nu = SVector::<f64, M>::zeros();
        for r in 0..dim {
            h.set_row(r, &lin.h.row(r));
            nu[r] = lin.innovation[r];
        }
        let pht = self.p * h.transpose();
        let mut hph = h * pht;
        for r in dim..M {
            hph[(r, r)] = 1.0;
        }
        let chol = SmallCholesky::new(&((hph + hph.transpose()) * 0.5))?;
        Some(chol.right_solve(&pht) * nu)
    }
}
