//! The guard's third rule ([`crate::guard`]): one channel whose rejected
//! measurements agree among themselves, while no other channel could have
//! told that the filter is wrong, is taken as evidence against the filter.
//!
//! A precise receiver rejected by a drifted filter and a biased one look
//! the same from the channel itself: both give innovations that agree from
//! one measurement to the next. What tells them apart is the other
//! channels: the correction the rejected data ask for (the state shift
//! δx = P Hᵀ (H P Hᵀ)⁻¹ ν that would explain them exactly) would have moved
//! each other channel's last used measurement by H' δx, from the residual ε
//! its update left. When that makes them fit worse, in σ of each
//! measurement and taken together (Σ ((ε − H' δx)² − ε²) / σ²), by more
//! than `refute_sigma`², the other channels would have seen it, so the
//! rejected channel is at fault; within it (radar of 60 m against fixes of
//! 2 m), or when the shift brings them closer to what they measured, nobody
//! refutes the rejected channel and the filter gives way.
//! Together, not one by one: a GLONASS satellite whose broadcast orbit is
//! 4 m off (real ephemerides, 2020-06-25 10:00 UTC) asks for a shift that
//! moves each of twenty other satellites by less than 3σ, but all of them
//! by far more than the noise; one by one, none refuted it and the rule
//! widened P fourteen times in a flight.

use super::Filter;
use crate::channel::{Linearization, MAX_OBS_DIM};
use crate::guard::LockoutGuard;
use crate::small_chol::SmallCholesky;
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};

/// A channel's last used measurement: the partials, σ and residual with
/// which it would see a shift of the state.
#[derive(Debug, Clone, Copy)]
pub(super) struct Look<const N: usize> {
    epoch: Epoch,
    dim: usize,
    h: SMatrix<f64, MAX_OBS_DIM, N>,
    sigma: SVector<f64, MAX_OBS_DIM>,
    /// What the update left of its innovation: ν − H (x⁺ − x⁻).
    residual: SVector<f64, MAX_OBS_DIM>,
    /// R's diagonal.
    r: SVector<f64, MAX_OBS_DIM>,
}

/// A channel's current run of gate rejections that agree among themselves.
#[derive(Debug, Clone, Copy)]
pub(super) struct AgreeingRun<const N: usize> {
    /// Rejections in the run.
    pub(super) len: u32,
    /// The channel's last [`RUN_KEPT`] rejections since it was last used,
    /// agreeing or not (a ring, oldest at `next`; `kept` of them valid):
    /// what the step test fits. A step's innovations grow as τ², faster
    /// than the agreement allows at first.
    ring: [Rejected<N>; RUN_KEPT],
    kept: usize,
    next: usize,
}

/// Rejections of a run kept for the acceleration-step test
/// ([`super::step`]): the step is judged on at most these.
pub(super) const RUN_KEPT: usize = 4;

impl<const N: usize> Default for AgreeingRun<N> {
    fn default() -> Self {
        Self {
            len: 0,
            ring: [Rejected::default(); RUN_KEPT],
            kept: 0,
            next: 0,
        }
    }
}

/// One gate rejection of a run.
#[derive(Debug, Clone, Copy)]
pub(super) struct Rejected<const N: usize> {
    pub(super) epoch: Epoch,
    pub(super) dim: usize,
    component: [u8; MAX_OBS_DIM],
    pub(super) nu: SVector<f64, MAX_OBS_DIM>,
    /// √V per row.
    pub(super) sigma: SVector<f64, MAX_OBS_DIM>,
    /// Partials and noise variance per row: the correction it asks for.
    pub(super) h: SMatrix<f64, MAX_OBS_DIM, N>,
    r: SVector<f64, MAX_OBS_DIM>,
}

impl<const N: usize> Rejected<N> {
    /// Σ (ν/√V)² over its rows: how far it disagrees with the filter.
    pub(super) fn normalized2(&self) -> f64 {
        normalized2(&self.nu, &self.sigma, self.dim)
    }
}

impl<const N: usize> Default for Rejected<N> {
    fn default() -> Self {
        Self {
            epoch: Epoch::from_tai_seconds(0.0),
            dim: 0,
            component: [0; MAX_OBS_DIM],
            nu: SVector::zeros(),
            sigma: SVector::zeros(),
            h: SMatrix::zeros(),
            r: SVector::zeros(),
        }
    }
}

/// The unrefuted rule inflates P until the tripping measurement lies within
/// this many σ on every component (inside a 3σ gate, with a margin).
const ADMIT_SIGMA: f64 = 2.0;

/// The correction rejected measurements ask for together explains each
/// to this fraction of its noise variance (a tenth of its σ): nearly
/// exactly, as the one-channel shift does, yet still defined when the
/// rows outnumber what they can determine (many channels in runs).
const EXPLAIN_VARIANCE: f64 = 0.01;

/// Two successive innovations agree when each component's difference is
/// within this many σ of a difference of two independent draws (√2 σ), or
/// within [`AGREEMENT_REL`] of the larger of the two: a filter drifting
/// away gives innovations that grow smoothly, gross errors ones that jump.
const AGREEMENT_SIGMA: f64 = 3.0;
/// Relative change of successive innovations that still agree.
const AGREEMENT_REL: f64 = 0.5;

impl<const N: usize> AgreeingRun<N> {
    /// Adds a gate rejection at `epoch` of the measurement `lin`
    /// (innovation ν, σ = √V per row).
    pub(super) fn rejected(
        &mut self,
        lin: &Linearization<N>,
        epoch: Epoch,
        nu: SVector<f64, MAX_OBS_DIM>,
        sigma: SVector<f64, MAX_OBS_DIM>,
    ) {
        let (dim, component) = (lin.dim.min(MAX_OBS_DIM), lin.component);
        let agrees = self.last().is_some_and(|l| {
            l.component == component
                && (0..dim).all(|r| {
                    let spread = std::f64::consts::SQRT_2 * l.sigma[r].max(sigma[r]);
                    let change = (nu[r] - l.nu[r]).abs();
                    change <= AGREEMENT_SIGMA * spread
                        || change <= AGREEMENT_REL * nu[r].abs().max(l.nu[r].abs())
                })
        });
        self.len = if agrees { self.len + 1 } else { 1 };
        self.ring[self.next] = Rejected {
            epoch,
            dim,
            component,
            nu,
            sigma,
            h: lin.h,
            r: lin.r.diagonal(),
        };
        self.next = (self.next + 1) % RUN_KEPT;
        self.kept = (self.kept + 1).min(RUN_KEPT);
    }

    /// The channel's last rejection since it was last used.
    pub(super) fn last(&self) -> Option<&Rejected<N>> {
        (self.kept > 0).then(|| &self.ring[(self.next + RUN_KEPT - 1) % RUN_KEPT])
    }

    /// The run's kept rejections, oldest first.
    pub(super) fn kept(&self) -> impl Iterator<Item = &Rejected<N>> + Clone + '_ {
        let first = self.next + RUN_KEPT - self.kept;
        (first..first + self.kept).map(move |k| &self.ring[k % RUN_KEPT])
    }

    /// The channel was used, or the guard fired: the run ends (the ring
    /// is not cleared: `kept` says what is valid).
    pub(super) fn end(&mut self) {
        self.len = 0;
        self.kept = 0;
    }
}

impl<const N: usize> Look<N> {
    /// When the measurement was used.
    pub(super) fn epoch(&self) -> Epoch {
        self.epoch
    }

    /// The look of the measurement in `scratch` of `filter`, with σ and
    /// the update's residual.
    pub(super) fn new(
        filter: &Filter<N>,
        epoch: Epoch,
        sigma: SVector<f64, MAX_OBS_DIM>,
        residual: SVector<f64, MAX_OBS_DIM>,
    ) -> Self {
        Self {
            epoch,
            dim: filter.scratch.dim,
            h: filter.scratch.h,
            sigma,
            residual,
            r: filter.scratch.r.diagonal(),
        }
    }

    /// max over rows of (H P Hᵀ)_rr / R_rr with this measurement's H and
    /// R and the covariance `p` ([`crate::epoch_test::prior_dominance`]
    /// without evaluating the channel again).
    pub(super) fn prior_dominance(&self, p: &SMatrix<f64, N, N>) -> f64 {
        crate::epoch_test::rows_dominance(p, &self.h, &self.r, self.dim)
    }

    /// How much worse the shift `dx` would make this measurement fit: Σ
    /// over its rows of ((ε − H dx)² − ε²) / σ², ε its residual. A shift
    /// towards what it measured is no evidence against the shift: a drifted
    /// filter whose wide radar gates still took the stations' ranges,
    /// hundreds of metres off, was kept from the receiver that saw the
    /// truth (CRS-14 against CRS-9 as its nominal, MECO 21 s later: 12
    /// fixes in a row rejected, 8 with this). Negative when the shift
    /// brings it closer.
    pub(super) fn moved2(&self, dx: &SVector<f64, N>) -> f64 {
        let shifted = self.residual - self.h * dx;
        normalized2(&shifted, &self.sigma, self.dim)
            - normalized2(&self.residual, &self.sigma, self.dim)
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
        let recent = self
            .slots
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .filter_map(|(_, s)| s.look)
            .filter(|l| (epoch - l.epoch).to_seconds() <= cfg.stall_s);
        let (mut used, mut moved2) = (0, 0.0);
        for look in recent {
            used += 1;
            moved2 += look.moved2(&dx);
        }
        // With no other channel in use the stall rule is the one to judge.
        // The others refute together: twenty satellites that would each
        // have moved by 1σ have seen a shift no one of them sees alone.
        used > 0 && moved2 <= cfg.refute_sigma.powi(2)
    }

    /// Whether the channels in runs of rejections (`in_runs`, the quorum of
    /// the agreement rule) are refuted by the others: the correction their
    /// last rejected measurements ask for together — the update they would
    /// make if they were used, taken one row after the other — would have
    /// made the last used measurements of the channels not in runs (within
    /// `stall_s`) fit worse, in Σ ((ε − H δx)² − ε²) / σ², than the runs
    /// disagree with the filter (Σ (ν / σ)² of their last rejections), and
    /// by more than `refute_sigma`². Of the two explanations, the channels in runs at
    /// fault or the filter, the one that leaves the smaller disagreement
    /// wins. Two GLONASS satellites whose broadcast orbits are 3–4 m off
    /// (disagreement 20–70) are not evidence against a filter that eighteen
    /// other satellites keep within a metre (their move 75–120); two
    /// stations against one whose ranges are 1 km long are (150–230
    /// against 45–75); a filter drifted along one direction is caught (the
    /// channels still used are the ones across it, and the correction
    /// moves them little).
    pub(super) fn agreement_refuted(
        &self,
        cfg: &LockoutGuard,
        epoch: Epoch,
        in_runs: impl Iterator<Item = usize> + Clone,
    ) -> bool {
        if cfg.refute_sigma <= 0.0 {
            return false;
        }
        let mut p = self.p;
        let mut dx = SVector::<f64, N>::zeros();
        for last in in_runs.clone().filter_map(|j| self.slots[j].run.last()) {
            for r in 0..last.dim {
                let h = last.h.row(r);
                let ph = p * h.transpose();
                let v = (h * ph)[(0, 0)] + EXPLAIN_VARIANCE * last.r[r];
                if !(v > 0.0 && v.is_finite()) {
                    continue;
                }
                let k = ph / v;
                dx += k * (last.nu[r] - (h * dx)[(0, 0)]);
                p -= k * ph.transpose();
            }
        }
        let (mut used, mut moved2) = (0, 0.0);
        for look in self
            .slots
            .iter()
            .enumerate()
            .filter(|(j, _)| !in_runs.clone().any(|r| r == *j))
            .filter_map(|(_, s)| s.look)
            .filter(|l| (epoch - l.epoch).to_seconds() <= cfg.stall_s)
        {
            used += 1;
            moved2 += look.moved2(&dx);
        }
        // Which is the smaller disagreement: the runs' with the filter (if
        // their channels are at fault), or the others' with the correction
        // (if the filter is)?
        let disagreement: f64 = in_runs
            .filter_map(|j| self.slots[j].run.last())
            .map(|l| l.normalized2())
            .sum();
        used > 0 && moved2 > disagreement.max(cfg.refute_sigma.powi(2))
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

/// Σ over the first `dim` rows of (v / σ)².
fn normalized2(
    v: &SVector<f64, MAX_OBS_DIM>,
    sigma: &SVector<f64, MAX_OBS_DIM>,
    dim: usize,
) -> f64 {
    (0..dim).map(|r| (v[r] / sigma[r]).powi(2)).sum()
}
