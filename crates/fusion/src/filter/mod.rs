//! The Kalman filter in "current estimate" form (paper eq. 8–13) over the
//! deviation state, with a registry of channels, each with its own gate
//! and statistics.

use crate::channel::{Channel, Context, Linearization, Observation, MAX_OBS_DIM};
use crate::dynamics::Dynamics;
use crate::error::FusionError;
use crate::gate::{ChannelId, CompiledGate, Disposition, GateConfig, RejectReason};
use crate::guard::{GuardState, LockoutGuard, RecoveryRule};
use crate::history::History;
use crate::imm::MultipleModel;
use crate::noise::{NoiseAdaptation, NoiseEstimate};
use crate::process::ProcessModel;
use crate::state::StateLayout;
use crate::stats::ChannelStats;
use crate::update::{all_finite, is_spd, prepare};

mod access;
mod bank;
mod bank_update;
mod bound;
mod epoch;
mod refute;
mod step;
use bank::Bank;
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};
use refute::{AgreeingRun, Look};

struct Slot<const N: usize> {
    channel: Box<dyn Channel<N>>,
    gate: CompiledGate,
    stats: ChannelStats,
    noise: NoiseEstimate,
    /// The last used measurement, for the guard's unrefuted rule.
    look: Option<Look<N>>,
    /// The current run of rejections that agree among themselves.
    run: AgreeingRun<N>,
}

/// The estimator of the deviation state, N = `layout.dim()`.
///
/// Everything on the measurement path is fixed-size: after the channels are
/// registered, [`Filter::predict_to`] and [`Filter::process`] do not
/// allocate (history recording within its capacity included).
pub struct Filter<const N: usize> {
    layout: StateLayout,
    model: ProcessModel,
    epoch: Epoch,
    x: SVector<f64, N>,
    p: SMatrix<f64, N, N>,
    slots: Vec<Slot<N>>,
    guard: Option<LockoutGuard>,
    guard_state: GuardState,
    history: Option<History<N>>,
    scratch: Linearization<N>,
    /// The interacting-multiple-model bank, when one is set; `x`, `p` are
    /// then its mixture.
    bank: Option<Box<Bank<N>>>,
    /// Measurement noise from the innovations ([`crate::noise`]), if on.
    noise: Option<NoiseAdaptation>,
    /// What the last epoch's joint test excluded ([`Filter::screen_epoch`]).
    excluded: epoch::Excluded,
}

impl<const N: usize> Filter<N> {
    /// A filter at `epoch` with deviation `x0` and covariance `p0`, the
    /// default [`LockoutGuard`], and no channels.
    pub fn new(
        layout: StateLayout,
        model: ProcessModel,
        epoch: Epoch,
        x0: SVector<f64, N>,
        p0: SMatrix<f64, N, N>,
    ) -> Result<Self, FusionError> {
        if layout.dim() != N {
            return Err(FusionError::StateSize {
                const_n: N,
                layout_dim: layout.dim(),
            });
        }
        model.check(&layout)?;
        let p0 = (p0 + p0.transpose()) * 0.5;
        if !is_spd(&p0) || !x0.iter().all(|v| v.is_finite()) {
            return Err(FusionError::NotSpd("initial covariance"));
        }
        Ok(Self {
            layout,
            model,
            epoch,
            x: x0,
            p: p0,
            slots: Vec::new(),
            guard: Some(LockoutGuard::default()),
            guard_state: GuardState::new(epoch),
            history: None,
            scratch: Linearization::default(),
            bank: None,
            noise: None,
            excluded: epoch::Excluded::default(),
        })
    }

    /// Estimates each channel's measurement noise from its innovations
    /// and scales R where it was given too small ([`crate::noise`]);
    /// `None` (the default) keeps R as the channels give it.
    pub fn set_noise_adaptation(&mut self, adaptation: Option<NoiseAdaptation>) {
        self.noise = adaptation;
    }

    /// The factor on R of observation component `component` of channel
    /// `id` (1 when R is as the channel gives it).
    pub fn noise_scale(&self, id: ChannelId, component: usize) -> Option<f64> {
        self.slots.get(id.0).map(|s| s.noise.scale(component))
    }

    /// Runs the filter from now on as an interacting multiple model over
    /// `models` ([`crate::imm`]); every member starts at the current
    /// estimate. A bank of one member is the plain filter.
    pub fn set_models(&mut self, models: MultipleModel) -> Result<(), FusionError> {
        models.check()?;
        self.bank =
            (models.variants.len() > 1).then(|| Box::new(Bank::new(models, &self.x, &self.p)));
        Ok(())
    }

    /// The mode probabilities of the multiple-model bank, in the order of
    /// its members (`None` for a single model).
    pub fn model_probabilities(&self) -> Option<&[f64]> {
        self.bank.as_ref().map(|b| &b.mu.as_slice()[..b.k()])
    }

    /// The probability of the bank's quiet chain
    /// ([`crate::imm::QuietChain`]; `None` without one).
    pub fn quiet_chain_probability(&self) -> Option<f64> {
        let bank = self.bank.as_ref()?;
        bank.config.quiet.map(|_| bank.chain_weight[1])
    }

    /// Replaces the lock-out guard (`None` disables it).
    pub fn set_guard(&mut self, guard: Option<LockoutGuard>) {
        self.guard = guard;
    }

    /// Registers a channel with its gate; the returned id names it in
    /// [`Filter::process`].
    pub fn add_channel(
        &mut self,
        channel: Box<dyn Channel<N>>,
        gate: GateConfig,
    ) -> Result<ChannelId, FusionError> {
        let gate = CompiledGate::new(&gate)?;
        self.slots.push(Slot {
            channel,
            gate,
            stats: ChannelStats::default(),
            noise: NoiseEstimate::default(),
            look: None,
            run: AgreeingRun::default(),
        });
        self.guard_state.add_channel();
        Ok(ChannelId(self.slots.len() - 1))
    }

    /// Starts recording the run for the smoother, with the current estimate
    /// as the first step; room for `capacity` steps is reserved.
    pub fn record_history(&mut self, capacity: usize) {
        let mut h = History::with_capacity(capacity.max(1));
        h.push_predicted(self.epoch, &SMatrix::identity(), &self.x, &self.p);
        self.history = Some(h);
    }

    /// Stops recording and hands over the run recorded so far.
    pub fn take_history(&mut self) -> Option<History<N>> {
        self.history.take()
    }

    /// Predicts to `epoch` with the closed-form Φ, Q of models (a)/(b).
    pub fn predict_to(&mut self, epoch: Epoch) -> Result<(), FusionError> {
        self.advance(epoch, None)
    }

    /// Predicts to `epoch` with model (c): gravity gradient and Earth
    /// rotation from `dynamics`, Φ and Q by Van Loan's method.
    pub fn predict_to_with(
        &mut self,
        epoch: Epoch,
        dynamics: &Dynamics,
    ) -> Result<(), FusionError> {
        self.advance(epoch, Some(dynamics))
    }

    /// Processes one measurement of channel `id`: predicts to its epoch
    /// (models (a)/(b)), linearizes, gates and updates.
    pub fn process(&mut self, id: ChannelId, obs: &Observation, ctx: &Context<'_>) -> Disposition {
        self.process_inner(id, obs, ctx, None)
    }

    /// As [`Filter::process`], predicting with model (c).
    pub fn process_with(
        &mut self,
        id: ChannelId,
        obs: &Observation,
        ctx: &Context<'_>,
        dynamics: &Dynamics,
    ) -> Disposition {
        self.process_inner(id, obs, ctx, Some(dynamics))
    }

    fn advance(&mut self, epoch: Epoch, dynamics: Option<&Dynamics>) -> Result<(), FusionError> {
        let dt = (epoch - self.epoch).to_seconds();
        if dt < 0.0 {
            return Err(FusionError::TimeReversed {
                filter: self.epoch,
                asked: epoch,
            });
        }
        if dt == 0.0 {
            return Ok(());
        }
        let (phi, x, p) = match &mut self.bank {
            Some(bank) => {
                let phi = bank.predict(&self.model, &self.layout, dt, dynamics)?;
                let (x, p) = bank.combined();
                (phi, x, p)
            }
            None => {
                let mut phi = SMatrix::<f64, N, N>::zeros();
                let mut q = SMatrix::<f64, N, N>::zeros();
                discretize(&self.model, &self.layout, dt, dynamics, &mut phi, &mut q);
                let (x, p) = propagate(&phi, &q, &self.x, &self.p)?;
                (phi, x, p)
            }
        };
        self.x = x;
        self.p = p;
        self.epoch = epoch;
        if let Some(h) = &mut self.history {
            h.push_predicted(epoch, &phi, &x, &p);
        }
        Ok(())
    }

    fn process_inner(
        &mut self,
        id: ChannelId,
        obs: &Observation,
        ctx: &Context<'_>,
        dynamics: Option<&Dynamics>,
    ) -> Disposition {
        let i = id.0;
        if i >= self.slots.len() {
            return Disposition::failed(id, obs.epoch, RejectReason::UnknownChannel);
        }
        if let Err(reason) = self.advance_for(obs.epoch, dynamics) {
            return self.fail(i, obs.epoch, reason);
        }
        if let Err(reason) = self.linearize(i, obs, ctx) {
            return self.fail(i, obs.epoch, reason);
        }
        if self.bank.is_some() {
            return match self.scratch.dim {
                1 => self.bank_gate_and_update::<1>(i, obs.epoch),
                2 => self.bank_gate_and_update::<2>(i, obs.epoch),
                3 => self.bank_gate_and_update::<3>(i, obs.epoch),
                4..=6 => self.bank_gate_and_update::<6>(i, obs.epoch),
                d => self.fail(i, obs.epoch, RejectReason::BadDimension(d)),
            };
        }
        match self.scratch.dim {
            1 => self.gate_and_update::<1>(i, obs.epoch),
            2 => self.gate_and_update::<2>(i, obs.epoch),
            3 => self.gate_and_update::<3>(i, obs.epoch),
            4..=6 => self.gate_and_update::<6>(i, obs.epoch),
            d => self.fail(i, obs.epoch, RejectReason::BadDimension(d)),
        }
    }

    /// Linearizes the observation at the estimate into `scratch`, and with
    /// a bank at each member's estimate too (all must agree on the rows).
    fn linearize(
        &mut self,
        i: usize,
        obs: &Observation,
        ctx: &Context<'_>,
    ) -> Result<(), RejectReason> {
        let slot = &mut self.slots[i];
        let channel = &slot.channel;
        self.scratch = Linearization::default();
        channel
            .linearize(obs, ctx, &self.x, &mut self.scratch)
            .map_err(RejectReason::Channel)?;
        if !linearization_is_finite(&self.scratch) {
            return Err(RejectReason::NotFinite);
        }
        if let Some(cfg) = self.noise {
            // The innovation differences and R as the channel gives them.
            let p = prediction_variances(&self.p, &self.scratch);
            slot.noise.record(&cfg, obs.epoch, &self.scratch, &p);
            slot.noise.apply(&mut self.scratch);
        }
        let Some(bank) = &mut self.bank else {
            return Ok(());
        };
        // Each member's linearization from the mixture's, to first order:
        // ν_j = ν − H (x_j − x̂), H and R shared. The members sit within a
        // few σ of the mixture, where the second-order term is ~|Δx|²/ρ
        // (1e-7 m for GNSS, 1e-2 m for radar at 500 km: far below noise);
        // the channel is linearized once instead of once per member.
        for j in 0..bank.k() {
            let dx = bank.x[j] - self.x;
            let lin = &mut bank.lin[j];
            *lin = self.scratch;
            lin.innovation -= self.scratch.h * dx;
            for r in self.scratch.dim..MAX_OBS_DIM {
                lin.innovation[r] = 0.0;
            }
        }
        Ok(())
    }

    fn fail(&mut self, i: usize, epoch: Epoch, reason: RejectReason) -> Disposition {
        if let Some(s) = self.slots.get_mut(i) {
            s.stats.failed += 1;
        }
        Disposition::failed(ChannelId(i), epoch, reason)
    }

    /// Gates the linearization in `scratch` on an M-row kernel and, if it
    /// passes, updates; the lock-out guard may inflate P and gate again.
    fn gate_and_update<const M: usize>(&mut self, i: usize, epoch: Epoch) -> Disposition {
        // The linearization stays in `scratch` (not copied: ≈ 1 KB at N = 15).
        let dim = self.scratch.dim;
        let mut disposition =
            Disposition::failed(ChannelId(i), epoch, RejectReason::UnknownChannel);
        disposition.dim = dim;
        disposition.component = self.scratch.component;
        disposition.innovation = self.scratch.innovation;
        for r in dim..disposition.innovation.len() {
            disposition.innovation[r] = 0.0;
        }
        let mut prep = match prepare::<N, M>(&self.p, &self.scratch) {
            Ok(p) => p,
            Err(reason) => return self.fail_with(i, disposition, reason),
        };
        let gate = self.slots[i].gate;
        let excluded = self.excluded.take(i, epoch);
        let screened_out = excluded.is_some();
        let mut verdict = excluded.map_or_else(|| gate.test(dim, &prep.normalized, prep.nis), Err);
        let mut nu = self.scratch.innovation;
        let mut x_before = self.x;
        // An exclusion is the epoch's verdict, not a sign of lock-out.
        if !screened_out && verdict.is_err() && self.guard_fires::<M>(i, epoch, &nu, &prep.sigma) {
            disposition.recovered = true;
            // A step moved the estimate and the innovation with it.
            (nu, x_before) = (self.scratch.innovation, self.x);
            disposition.innovation = nu;
            prep = match prepare::<N, M>(&self.p, &self.scratch) {
                Ok(p) => p,
                Err(reason) => return self.fail_with(i, disposition, reason),
            };
            verdict = gate.test(dim, &prep.normalized, prep.nis);
        }
        disposition.sigma = prep.sigma;
        disposition.nis = prep.nis;
        disposition.log_likelihood = prep.log_likelihood();
        let stats = &mut self.slots[i].stats;
        match verdict {
            Err(reason) => {
                stats.record_rejected();
                disposition.outcome = Err(reason);
            }
            Ok(()) => match prep.apply(&mut self.x, &mut self.p) {
                Ok(()) => {
                    stats.record_used(prep.nis, dim);
                    self.used_by_guard(i, epoch, prep.sigma, &nu, &x_before);
                    if let Some(h) = &mut self.history {
                        h.set_filtered(&self.x, &self.p);
                    }
                    disposition.outcome = Ok(());
                }
                Err(reason) => return self.fail_with(i, disposition, reason),
            },
        }
        disposition
    }

    fn fail_with(&mut self, i: usize, mut d: Disposition, reason: RejectReason) -> Disposition {
        self.slots[i].stats.failed += 1;
        d.outcome = Err(reason);
        d
    }

    /// Tells the guard that channel `i` was used (its look, with √V per
    /// row `sigma` and what is left of its innovation `nu` once the
    /// estimate moved from `x_before`, is what it can refute with from now
    /// on).
    fn used_by_guard(
        &mut self,
        i: usize,
        epoch: Epoch,
        sigma: SVector<f64, MAX_OBS_DIM>,
        nu: &SVector<f64, MAX_OBS_DIM>,
        x_before: &SVector<f64, N>,
    ) {
        let mut residual = nu - self.scratch.h * (self.x - x_before);
        for r in self.scratch.dim.min(MAX_OBS_DIM)..MAX_OBS_DIM {
            residual[r] = 0.0;
        }
        self.guard_state.used(i, epoch);
        self.slots[i].look = Some(Look::new(self, epoch, sigma, residual));
        self.slots[i].run.end();
    }

    /// Counts a gate rejection (innovation `nu`, √V per row `sigma`) with
    /// the guard; if a step explains the channel's rejections, takes it,
    /// and if a rule fires, inflates P.
    fn guard_fires<const M: usize>(
        &mut self,
        i: usize,
        epoch: Epoch,
        nu: &SVector<f64, MAX_OBS_DIM>,
        sigma: &SVector<f64, MAX_OBS_DIM>,
    ) -> bool {
        let Some(cfg) = self.guard else {
            return false;
        };
        self.slots[i]
            .run
            .rejected(&self.scratch, epoch, *nu, *sigma);
        if let Some(step) = cfg
            .acceleration_step
            .then(|| self.step_explaining(&cfg, i, epoch))
            .flatten()
        {
            self.take_step(&step);
            self.guard_state.fired(RecoveryRule::Step, i, epoch);
            self.slots.iter_mut().for_each(|s| s.run.end());
            self.slots[i].stats.recoveries += 1;
            return true;
        }
        let unrefuted = self.unrefuted::<M>(&cfg, i, epoch);
        let quorum = self.guard_state.in_runs(&cfg, i).count() >= cfg.quorum;
        let refuted =
            quorum && self.agreement_refuted(&cfg, epoch, self.guard_state.in_runs(&cfg, i));
        let Some(rule) = self
            .guard_state
            .rejected(&cfg, i, epoch, unrefuted, refuted)
        else {
            return false;
        };
        self.slots.iter_mut().for_each(|s| s.run.end());
        // The unrefuted rule knows what it must admit: no more than that.
        let factor = match rule {
            RecoveryRule::Unrefuted => self.admitting_inflation().min(cfg.inflation),
            _ => cfg.inflation,
        };
        let inflated = match &mut self.bank {
            Some(bank) => {
                bank.p.iter_mut().for_each(|p| *p *= factor);
                bank.combined().1
            }
            None => self.p * factor,
        };
        if let Some(h) = &mut self.history {
            h.inflate_last(&(inflated - self.p), &inflated);
        }
        self.p = inflated;
        self.slots[i].stats.recoveries += 1;
        true
    }
}

/// Φ and Q of `model` over `dt_s`: closed form, or model (c) with `dynamics`.
fn discretize<const N: usize>(
    model: &ProcessModel,
    layout: &StateLayout,
    dt_s: f64,
    dynamics: Option<&Dynamics>,
    phi: &mut SMatrix<f64, N, N>,
    q: &mut SMatrix<f64, N, N>,
) {
    match dynamics {
        None => model.discretize(layout, dt_s, phi, q),
        Some(d) => model.discretize_with(layout, dt_s, d, phi, q),
    }
}

/// x⁻ = Φx, P⁻ = ΦPΦᵀ + Q, symmetrized, checked finite and positive
/// definite (restored when rounding alone broke it).
fn propagate<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
    x: &SVector<f64, N>,
    p: &SMatrix<f64, N, N>,
) -> Result<(SVector<f64, N>, SMatrix<f64, N, N>), FusionError> {
    let x = phi * x;
    let p = sandwich(phi, p) + q;
    let p = (p + p.transpose()) * 0.5;
    if !all_finite(p.as_slice()) || !all_finite(x.as_slice()) {
        return Err(FusionError::NotSpd("prediction is not finite"));
    }
    let p = restore_definiteness(p).ok_or(FusionError::NotSpd("prediction"))?;
    Ok((x, p))
}

/// (Φ P Φᵀ)ᵀ for a symmetric P, over the nonzeros of Φ only: most of Φ is
/// zero (the receiver blocks are diagonal or 2 × 2; in the closed forms
/// each axis is its own chain), so this costs 2 N·nnz(Φ) multiply-adds
/// instead of 2 N³. Not symmetrized (the caller does).
fn sandwich<const N: usize>(
    phi: &SMatrix<f64, N, N>,
    p: &SMatrix<f64, N, N>,
) -> SMatrix<f64, N, N> {
    let y = times_transpose(p, phi); // P Φᵀ
    times_transpose(&y.transpose(), phi) // (P Φᵀ)ᵀ Φᵀ = (Φ P Φᵀ)ᵀ
}

/// A Φᵀ: column i is Σ_l Φ_il A[:, l] over the nonzero Φ_il (contiguous
/// column axpys). A NaN in Φ is not skipped, so it still propagates.
fn times_transpose<const N: usize>(
    a: &SMatrix<f64, N, N>,
    phi: &SMatrix<f64, N, N>,
) -> SMatrix<f64, N, N> {
    let mut out = SMatrix::<f64, N, N>::zeros();
    let src = a.as_slice();
    for (i, col) in out.as_mut_slice().chunks_exact_mut(N).enumerate() {
        for (l, a_l) in src.chunks_exact(N).enumerate() {
            let f = phi[(i, l)];
            if f != 0.0 {
                for (o, x) in col.iter_mut().zip(a_l) {
                    *o += f * x;
                }
            }
        }
    }
    out
}

/// H P Hᵀ of each row of `lin` (rows ≥ dim: 0).
fn prediction_variances<const N: usize>(
    p: &SMatrix<f64, N, N>,
    lin: &Linearization<N>,
) -> [f64; crate::channel::MAX_OBS_DIM] {
    std::array::from_fn(|q| {
        if q < lin.dim {
            let h = lin.h.row(q);
            (h * p * h.transpose())[(0, 0)]
        } else {
            0.0
        }
    })
}

fn linearization_is_finite<const N: usize>(lin: &Linearization<N>) -> bool {
    let d = lin.dim.min(lin.innovation.len());
    let rows = (0..d).map(|i| lin.innovation[i] + lin.h.row(i).sum() + lin.r.row(i).sum());
    rows.sum::<f64>().is_finite()
}

/// Relative inflations of the diagonal tried, smallest first, when rounding
/// in Φ P Φᵀ + Q has left P slightly indefinite (a P whose variances span
/// 1e14, or one an extremely precise update has made near-singular).
const DIAGONAL_INFLATIONS: [f64; 6] = [1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-9];

/// `p` itself when positive definite, else `p` with the smallest relative
/// inflation of its diagonal that makes it so; `None` when even the largest
/// does not (a real loss of definiteness, not rounding).
fn restore_definiteness<const N: usize>(p: SMatrix<f64, N, N>) -> Option<SMatrix<f64, N, N>> {
    if crate::update::is_spd(&p) {
        return Some(p);
    }
    DIAGONAL_INFLATIONS.iter().find_map(|eps| {
        let mut q = p;
        for i in 0..N {
            q[(i, i)] += eps * p[(i, i)].abs();
        }
        crate::update::is_spd(&q).then_some(q)
    })
}
