//! The members of an interacting multiple model inside the filter
//! ([`crate::imm`]): their estimates, probabilities and scratch
//! linearizations, all fixed-size and allocated once.

use super::{discretize, propagate};
use crate::channel::Linearization;
use crate::dynamics::Dynamics;
use crate::error::FusionError;
use crate::imm::{moment_match, MultipleModel, MAX_MODELS};
use crate::process::ProcessModel;
use crate::state::StateLayout;
use nalgebra::{SMatrix, SVector};

/// A mode probability never falls below this (numerical floor: a mode
/// that has been unlikely for a long time must still be able to return).
const MU_FLOOR: f64 = 1e-6;

pub(crate) struct Bank<const N: usize> {
    pub(crate) config: MultipleModel,
    pub(crate) x: [SVector<f64, N>; MAX_MODELS],
    pub(crate) p: [SMatrix<f64, N, N>; MAX_MODELS],
    /// Mode probabilities (unused slots 0).
    pub(crate) mu: SVector<f64, MAX_MODELS>,
    /// Each member's linearization of the measurement at hand.
    pub(crate) lin: [Linearization<N>; MAX_MODELS],
}

impl<const N: usize> Bank<N> {
    pub(crate) fn new(config: MultipleModel, x: &SVector<f64, N>, p: &SMatrix<f64, N, N>) -> Self {
        let mu = config.initial_probabilities();
        Self {
            config,
            x: [*x; MAX_MODELS],
            p: [*p; MAX_MODELS],
            mu,
            lin: [Linearization::default(); MAX_MODELS],
        }
    }

    /// Number of members.
    pub(crate) fn k(&self) -> usize {
        self.config.variants.len()
    }

    /// Every member restarts at (x, p) with the initial probabilities.
    pub(crate) fn reset(&mut self, x: &SVector<f64, N>, p: &SMatrix<f64, N, N>) {
        self.x = [*x; MAX_MODELS];
        self.p = [*p; MAX_MODELS];
        self.mu = self.config.initial_probabilities();
    }

    /// Mixes the members by the switching probabilities over `dt_s`, then
    /// predicts each with its own model; all or nothing. Returns Φ of the
    /// first member (for the smoother's history).
    pub(crate) fn predict(
        &mut self,
        base: &ProcessModel,
        layout: &StateLayout,
        dt_s: f64,
        dynamics: Option<&Dynamics>,
    ) -> Result<SMatrix<f64, N, N>, FusionError> {
        let k = self.k();
        let pi = self.config.transition(dt_s);
        let mut c = SVector::<f64, MAX_MODELS>::zeros();
        for j in 0..k {
            c[j] = (0..k).map(|i| pi[(i, j)] * self.mu[i]).sum();
        }
        let mut x = self.x;
        let mut p = self.p;
        let mut phi0 = SMatrix::<f64, N, N>::identity();
        let (mut phi, mut q) = (SMatrix::zeros(), SMatrix::zeros());
        for j in 0..k {
            // Mixed initial condition of member j.
            let weight: [f64; MAX_MODELS] = std::array::from_fn(|i| pi[(i, j)] * self.mu[i] / c[j]);
            let (x0, p0) = moment_match(&weight[..k], &self.x[..k], &self.p[..k]);
            let model = self.config.variants[j].apply(base);
            discretize(&model, layout, dt_s, dynamics, &mut phi, &mut q);
            let (xj, pj) = propagate(&phi, &q, &x0, &p0)?;
            x[j] = xj;
            p[j] = pj;
            if j == 0 {
                phi0 = phi;
            }
        }
        self.x = x;
        self.p = p;
        self.mu = c / c.sum();
        Ok(phi0)
    }

    /// The moment-matched mixture of the members: x = Σ μⱼ xⱼ,
    /// P = Σ μⱼ (Pⱼ + (xⱼ − x)(xⱼ − x)ᵀ).
    pub(crate) fn combined(&self) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
        let k = self.k();
        moment_match(&self.mu.as_slice()[..k], &self.x[..k], &self.p[..k])
    }

    /// Multiplies each member's probability by its likelihood
    /// exp(`log_likelihood[j]`) and normalizes, with a floor.
    pub(crate) fn reweigh(&mut self, log_likelihood: &[f64; MAX_MODELS]) {
        let k = self.k();
        let best = log_likelihood[..k]
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        if !best.is_finite() {
            return;
        }
        for (mu, l) in self.mu.iter_mut().zip(log_likelihood).take(k) {
            *mu = (*mu * (l - best).exp()).max(MU_FLOOR);
        }
        let total = self.mu.sum();
        self.mu /= total;
    }
}
