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
    /// Mode probabilities (unused slots 0): Σ_c w_c μ_c over the chains.
    pub(crate) mu: SVector<f64, MAX_MODELS>,
    /// Each member's linearization of the measurement at hand.
    pub(crate) lin: [Linearization<N>; MAX_MODELS],
    /// Each switching chain's own mode probabilities
    /// (`crate::imm::QuietChain`), kept only when there are two; `mu` is
    /// their mixture, cached because every measurement reads it.
    chain_mu: [SVector<f64, MAX_MODELS>; CHAINS],
    /// The chains' probabilities.
    pub(crate) chain_weight: [f64; CHAINS],
}

/// The bank's switching chains: its own and, optionally, the quiet one.
const CHAINS: usize = 2;

/// A switching matrix over the members.
type Transition = SMatrix<f64, MAX_MODELS, MAX_MODELS>;

impl<const N: usize> Bank<N> {
    pub(crate) fn new(config: MultipleModel, x: &SVector<f64, N>, p: &SMatrix<f64, N, N>) -> Self {
        let mu = config.initial_probabilities();
        let chain_weight = match config.quiet {
            Some(q) => [1.0 - q.prior, q.prior],
            None => [1.0, 0.0],
        };
        Self {
            config,
            x: [*x; MAX_MODELS],
            p: [*p; MAX_MODELS],
            mu,
            lin: [Linearization::default(); MAX_MODELS],
            chain_mu: [mu; CHAINS],
            chain_weight,
        }
    }

    /// Number of switching chains.
    fn chains(&self) -> usize {
        1 + usize::from(self.config.quiet.is_some())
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
        self.chain_mu = [self.mu; CHAINS];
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
        let (pi, chain_mu) = self.joint_transition(dt_s);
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
        self.chain_mu = chain_mu;
        Ok(phi0)
    }

    /// The bank's Π(dt) over its chains, such that μ_i Π_ij is the joint
    /// probability Σ_c w_c μ_c,i Π_c,ij of mode i now and j after `dt_s`,
    /// and each chain's own probabilities after it (moved on by its Π).
    fn joint_transition(&self, dt_s: f64) -> (Transition, [SVector<f64, MAX_MODELS>; CHAINS]) {
        let mut chain_mu = self.chain_mu;
        if self.chains() == 1 {
            return (self.config.transition(dt_s), chain_mu);
        }
        let k = self.k();
        let mut joint = Transition::zeros();
        for (c, mu_c) in chain_mu.iter_mut().enumerate() {
            let pi = self.config.chain_transition(c, dt_s);
            let w = self.chain_weight[c];
            for i in 0..k {
                for j in 0..k {
                    joint[(i, j)] += w * mu_c[i] * pi[(i, j)];
                }
            }
            *mu_c = pi.transpose() * *mu_c;
        }
        let mut pi = Transition::identity();
        for i in (0..k).filter(|&i| self.mu[i] > 0.0) {
            for j in 0..k {
                pi[(i, j)] = joint[(i, j)] / self.mu[i];
            }
        }
        (pi, chain_mu)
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
        if self.chains() == 1 {
            reweigh_modes(&mut self.mu, log_likelihood, best, k);
            return;
        }
        let floor = self.config.quiet.map_or(0.0, |q| q.floor);
        let mut total = 0.0;
        for c in 0..self.chains() {
            let evidence = reweigh_modes(&mut self.chain_mu[c], log_likelihood, best, k);
            self.chain_weight[c] *= evidence;
            total += self.chain_weight[c];
        }
        for w in &mut self.chain_weight {
            *w = (*w / total).clamp(floor, 1.0 - floor);
        }
        self.mu = self.chain_mu[0] * self.chain_weight[0] + self.chain_mu[1] * self.chain_weight[1];
    }
}

/// Multiplies each mode's probability by exp(ℓⱼ − `best`) and normalizes,
/// with a floor; returns the chain's predictive likelihood of the
/// measurement, Σⱼ μⱼ exp(ℓⱼ − best), before the floor.
fn reweigh_modes(
    mu: &mut SVector<f64, MAX_MODELS>,
    log_likelihood: &[f64; MAX_MODELS],
    best: f64,
    k: usize,
) -> f64 {
    let mut evidence = 0.0;
    for (mu, l) in mu.iter_mut().zip(log_likelihood).take(k) {
        let weighed = *mu * (l - best).exp();
        evidence += weighed;
        *mu = weighed.max(MU_FLOOR);
    }
    let total = mu.sum();
    *mu /= total;
    evidence
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::imm::{ModelVariant, QuietChain};

    fn bank(quiet_sojourn_s: f64) -> Bank<1> {
        let mut config = MultipleModel::new(vec![
            ModelVariant::base(60.0, 0.9),
            ModelVariant {
                noise_scale: 10.0,
                tau_s: None,
                sojourn_s: 30.0,
                initial_probability: 0.1,
            },
        ]);
        config.quiet = Some(QuietChain {
            nominal_sojourn_s: quiet_sojourn_s,
            prior: 0.5,
            floor: 0.0,
        });
        Bank::new(config, &SVector::zeros(), &SMatrix::identity())
    }

    /// Bayes' rule over the chains: each chain's weight times its
    /// predictive likelihood Σⱼ μⱼ Λⱼ, by hand for two steps of 10 s.
    #[test]
    fn the_chains_are_weighed_by_their_predictive_likelihoods() {
        let mut b = bank(3000.0);
        let dt = 10.0;
        let pi: [_; 2] = std::array::from_fn(|c| b.config.chain_transition(c, dt));
        let mu0 = b.config.initial_probabilities();
        let predicted: [_; 2] = std::array::from_fn(|c| pi[c].transpose() * mu0);
        let (joint, chain_mu) = b.joint_transition(dt);
        // The bank's joint step is the chains' mixture.
        let mixed = joint.transpose() * b.mu;
        let expected = (predicted[0] + predicted[1]) * 0.5;
        assert!((mixed - expected).abs().max() < 1e-15, "{mixed} {expected}");
        (b.mu, b.chain_mu) = (mixed, chain_mu);
        // The manoeuvring member explains the measurement e² times better.
        let l = [0.0, 2.0, f64::NEG_INFINITY];
        b.reweigh(&l);
        let evidence: [f64; 2] =
            std::array::from_fn(|c| predicted[c][0] + predicted[c][1] * 2f64.exp());
        let w1 = evidence[1] / (evidence[0] + evidence[1]);
        assert!(
            (b.chain_weight[1] - w1).abs() < 1e-15,
            "{} {w1}",
            b.chain_weight[1]
        );
        // The bank chain predicted the manoeuvre more often: it gains.
        assert!(w1 < 0.5);
        let mu: SVector<f64, MAX_MODELS> = (0..2)
            .map(|c| {
                let m = predicted[c].component_mul(&SVector::from([1.0, 2f64.exp(), 0.0]));
                m / m.sum() * b.chain_weight[c]
            })
            .sum();
        assert!((b.mu - mu).abs().max() < 1e-15);
    }

    /// Where every member explains the data alike, neither chain gains;
    /// a quiet chain that is the bank's own never moves.
    #[test]
    fn equal_likelihoods_move_no_chain() {
        let mut b = bank(3000.0);
        let (pi, chain_mu) = b.joint_transition(10.0);
        (b.mu, b.chain_mu) = (pi.transpose() * b.mu, chain_mu);
        b.reweigh(&[-1.0, -1.0, f64::NEG_INFINITY]);
        assert!((b.chain_weight[1] - 0.5).abs() < 1e-15);
        let mut same = bank(60.0);
        for _ in 0..20 {
            let (pi, chain_mu) = same.joint_transition(1.0);
            (same.mu, same.chain_mu) = (pi.transpose() * same.mu, chain_mu);
            same.reweigh(&[0.0, 3.0, f64::NEG_INFINITY]);
        }
        assert!((same.chain_weight[1] - 0.5).abs() < 1e-12);
    }
}
