//! The measurement update of a multiple-model bank: every member is
//! prepared with its own innovation (the mixture's linearization moved to
//! the member's estimate to first order, see `Filter::linearize`), the
//! gate tests the mixture, and a used measurement updates every member and
//! re-weighs them by their likelihoods.

use super::Filter;
use crate::channel::MAX_OBS_DIM;
use crate::gate::{ChannelId, Disposition, RejectReason};
use crate::imm::MAX_MODELS;
use crate::small_chol::SmallCholesky;
use crate::update::{prepare, Prepared};
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector};

/// The members' prepared updates and their mixture's innovation.
struct Mixed<const N: usize, const M: usize> {
    members: [Option<Prepared<N, M>>; MAX_MODELS],
    /// ν̄ = Σ μⱼ νⱼ (rows ≥ dim are 0).
    nu: SVector<f64, MAX_OBS_DIM>,
    /// √V̄_qq, V̄ = Σ μⱼ (Vⱼ + (νⱼ − ν̄)(νⱼ − ν̄)ᵀ).
    sigma: SVector<f64, MAX_OBS_DIM>,
    /// ν̄_q / √V̄_qq.
    normalized: SVector<f64, MAX_OBS_DIM>,
    /// ν̄ᵀ V̄⁻¹ ν̄.
    nis: f64,
    /// ln of the gross-error density at ν̄ (up to the constant every
    /// member shares).
    gross_log_likelihood: f64,
}

impl<const N: usize> Filter<N> {
    /// As `gate_and_update`, for a bank (`self.bank` is set).
    pub(super) fn bank_gate_and_update<const M: usize>(
        &mut self,
        i: usize,
        epoch: Epoch,
    ) -> Disposition {
        let dim = self.scratch.dim;
        let mut disposition =
            Disposition::failed(ChannelId(i), epoch, RejectReason::UnknownChannel);
        disposition.dim = dim;
        disposition.component = self.scratch.component;
        let gate = self.slots[i].gate;
        let mut mixed = match self.bank_prepare::<M>(dim) {
            Ok(m) => m,
            Err(reason) => return self.fail_with(i, disposition, reason),
        };
        let excluded = self.excluded.take(i, epoch);
        let screened_out = excluded.is_some();
        let mut verdict =
            excluded.map_or_else(|| gate.test(dim, &mixed.normalized, mixed.nis), Err);
        // An exclusion is the epoch's verdict, not a sign of lock-out.
        if !screened_out
            && verdict.is_err()
            && self.guard_fires::<M>(i, epoch, &mixed.nu, &mixed.sigma)
        {
            disposition.recovered = true;
            mixed = match self.bank_prepare::<M>(dim) {
                Ok(m) => m,
                Err(reason) => return self.fail_with(i, disposition, reason),
            };
            verdict = gate.test(dim, &mixed.normalized, mixed.nis);
        }
        disposition.innovation = mixed.nu;
        disposition.sigma = mixed.sigma;
        disposition.nis = mixed.nis;
        let log_likelihood = self.log_likelihoods(&mixed);
        disposition.log_likelihood = self.mixture_log_likelihood(&log_likelihood);
        if let Err(reason) = verdict {
            // A rejected measurement moves no estimate, but it still says
            // which model predicted it better: without that, a bank whose
            // mixture rejects every fix would never learn that the
            // manoeuvring model expects them.
            if let Some(bank) = &mut self.bank {
                bank.reweigh(&log_likelihood);
                (self.x, self.p) = bank.combined();
            }
            self.slots[i].stats.record_rejected();
            disposition.outcome = Err(reason);
            return disposition;
        }
        let x_before = self.x;
        if let Err(reason) = self.bank_apply(&mixed.members, &log_likelihood) {
            return self.fail_with(i, disposition, reason);
        }
        self.slots[i].stats.record_used(mixed.nis, dim);
        self.used_by_guard(i, epoch, mixed.sigma, &mixed.nu, &x_before);
        if let Some(h) = &mut self.history {
            h.set_filtered(&self.x, &self.p);
        }
        disposition.outcome = Ok(());
        disposition
    }

    /// Prepares every member's update and the mixture's innovation.
    fn bank_prepare<const M: usize>(&self, dim: usize) -> Result<Mixed<N, M>, RejectReason> {
        let Some(bank) = &self.bank else {
            return Err(RejectReason::UnknownChannel);
        };
        let mut members: [Option<Prepared<N, M>>; MAX_MODELS] = [None, None, None];
        let mut nu = SVector::<f64, M>::zeros();
        for (j, member) in members.iter_mut().enumerate().take(bank.k()) {
            let prep = prepare::<N, M>(&bank.p[j], &bank.lin[j])?;
            nu += prep.nu * bank.mu[j];
            *member = Some(prep);
        }
        let mut v = SMatrix::<f64, M, M>::zeros();
        for (prep, mu) in members.iter().flatten().zip(bank.mu.iter()) {
            let d = prep.nu - nu;
            v += (prep.v + d * d.transpose()) * *mu;
        }
        let v = (v + v.transpose()) * 0.5;
        let chol = SmallCholesky::new(&v).ok_or(RejectReason::InnovationNotSpd)?;
        let nis = chol.mahalanobis(&nu);
        let s2 = bank.config.gross_scale.powi(2);
        let mut mixed = Mixed {
            members,
            nu: SVector::zeros(),
            sigma: SVector::zeros(),
            normalized: SVector::zeros(),
            nis,
            // N(ν̄; 0, s²V̄): ln det(s²V̄) = dim·ln s² + ln det V̄.
            gross_log_likelihood: -0.5 * (nis / s2 + dim as f64 * s2.ln() + chol.log_det()),
        };
        for q in 0..dim.min(M) {
            mixed.nu[q] = nu[q];
            mixed.sigma[q] = v[(q, q)].sqrt();
            mixed.normalized[q] = nu[q] / mixed.sigma[q];
        }
        Ok(mixed)
    }

    /// Each member's ε-contaminated log-likelihood of the measurement (−∞
    /// for an unused slot).
    fn log_likelihoods<const M: usize>(&self, mixed: &Mixed<N, M>) -> [f64; MAX_MODELS] {
        std::array::from_fn(|j| match (&self.bank, &mixed.members[j]) {
            (Some(bank), Some(p)) => bank
                .config
                .contaminated(p.log_likelihood(), mixed.gross_log_likelihood),
            _ => f64::NEG_INFINITY,
        })
    }

    /// ln Σⱼ μⱼ exp(ℓⱼ): the bank's predictive likelihood of the
    /// measurement from its members' (ℓⱼ) and their weights before it.
    fn mixture_log_likelihood(&self, log_likelihood: &[f64; MAX_MODELS]) -> f64 {
        let Some(bank) = &self.bank else {
            return f64::NAN;
        };
        let terms = || {
            (0..bank.k())
                .filter(|&j| bank.mu[j] > 0.0)
                .map(|j| bank.mu[j].ln() + log_likelihood[j])
        };
        let top = terms().fold(f64::NEG_INFINITY, f64::max);
        if !top.is_finite() {
            return top;
        }
        top + terms().map(|l| (l - top).exp()).sum::<f64>().ln()
    }

    /// Updates every member (all or none), re-weighs them by their
    /// likelihoods and sets the estimate to their mixture.
    fn bank_apply<const M: usize>(
        &mut self,
        members: &[Option<Prepared<N, M>>; MAX_MODELS],
        log_likelihood: &[f64; MAX_MODELS],
    ) -> Result<(), RejectReason> {
        let Some(bank) = &mut self.bank else {
            return Err(RejectReason::UnknownChannel);
        };
        // Every member's covariance updated in one working copy, the bank
        // written only once all passed.
        let (k, mut p) = (bank.k(), bank.p);
        let mut dx = [SVector::<f64, N>::zeros(); MAX_MODELS];
        for (j, prep) in members.iter().enumerate().take(k) {
            let prep = prep.as_ref().ok_or(RejectReason::UnknownChannel)?;
            dx[j] = prep.update_in_place(&mut p[j])?;
        }
        for (x, dx) in bank.x.iter_mut().zip(&dx).take(k) {
            *x += dx;
        }
        bank.p = p;
        bank.reweigh(log_likelihood);
        (self.x, self.p) = bank.combined();
        Ok(())
    }
}
