//! Interacting multiple models (Blom & Bar-Shalom, IEEE TAC 33(8), 1988):
//! the filter runs a small bank of process models side by side and weighs
//! them by how well each predicted the measurements.
//!
//! A launch vehicle follows its nominal closely on most flights, but a real
//! flight of the same vehicle may throttle differently, steer several
//! degrees off or stage seconds early: no single process-noise level fits
//! both. Each member of the bank is the filter's process model (as the
//! caller sets it, schedule and all) with its kinematic driving noise
//! scaled and its correlation time shortened ([`ModelVariant`]). Between
//! measurements the modes switch as a continuous-time Markov chain with a
//! mean sojourn time per mode; at each prediction the members' estimates
//! are mixed by the switching probabilities, and at each used measurement
//! each member's probability is multiplied by its innovation likelihood.
//! The filter's estimate is the members' moment-matched mixture, and the
//! gate tests the mixture's innovation against the mixture's covariance
//! (the members' V plus the spread of their predictions).
//!
//! How often a flight switches is itself unknown: a [`QuietChain`] beside
//! the bank's own chain is the hypothesis that it rarely leaves the model
//! as set, and the measurements weigh the two chains as they weigh the
//! members.

use crate::dynamics::expm;
use crate::error::FusionError;
use crate::process::{Kinematics, ProcessModel};
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};

/// Most members a bank may hold.
pub const MAX_MODELS: usize = 3;

/// One member of a bank: the filter's process model with its kinematic
/// driving noise scaled by `noise_scale` (in σ) and, for a Gauss–Markov
/// acceleration, its correlation time cut to `tau_s` (its
/// `acceleration_floor_mps2` is not scaled).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ModelVariant {
    /// Factor on the σ of the kinematic driving noise (1: the model as set).
    pub noise_scale: f64,
    /// Correlation time of a Gauss–Markov acceleration in this mode, s,
    /// when shorter than the model's own (`None`: the model's).
    pub tau_s: Option<f64>,
    /// Mean time the flight stays in this mode before switching, s.
    pub sojourn_s: f64,
    /// Probability of this mode at the start (normalized over the bank).
    pub initial_probability: f64,
}

impl ModelVariant {
    /// The member that is the model as set.
    pub fn base(sojourn_s: f64, initial_probability: f64) -> Self {
        Self {
            noise_scale: 1.0,
            tau_s: None,
            sojourn_s,
            initial_probability,
        }
    }

    /// This member's process model, derived from the one the filter holds.
    pub fn apply(&self, base: &ProcessModel) -> ProcessModel {
        let s = self.noise_scale;
        let mut model = *base;
        model.kinematics = match base.kinematics {
            Kinematics::WhiteAcceleration { q_m2ps3 } => Kinematics::WhiteAcceleration {
                q_m2ps3: q_m2ps3 * s * s,
            },
            Kinematics::RandomWalkAcceleration { q_m2ps5 } => Kinematics::RandomWalkAcceleration {
                q_m2ps5: q_m2ps5 * s * s,
            },
            Kinematics::GaussMarkovAcceleration { tau_s, sigma_mps2 } => {
                let tau_s = self.tau_s.map_or(tau_s, |t| t.min(tau_s));
                if s == 1.0 {
                    Kinematics::GaussMarkovAcceleration { tau_s, sigma_mps2 }
                } else {
                    scale_above_floor(&mut model, s, sigma_mps2);
                    Kinematics::GaussMarkovAcceleration {
                        tau_s,
                        sigma_mps2: 1.0,
                    }
                }
            }
        };
        model
    }
}

/// The covariance σ²Σ of a Gauss–Markov acceleration is a thrust part plus
/// floor²·I; a member scaled by `s` has s²·(thrust part) + floor²·I,
/// carried by the shape at unit σ.
fn scale_above_floor(model: &mut ProcessModel, s: f64, sigma_mps2: f64) {
    let floor_m2ps4 = model.acceleration_floor_mps2.powi(2);
    let k = sigma_mps2 * sigma_mps2;
    for (i, row) in model.acceleration_shape_ssk.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let floor = if i == j { floor_m2ps4 } else { 0.0 };
            *v = s * s * (k * *v - floor) + floor;
        }
    }
}

/// The bank's configuration: 1 to [`MAX_MODELS`] members.
///
/// A member's likelihood of a measurement is that of the ε-contaminated
/// normal of robust statistics (Huber 1964): good with probability 1 − ε,
/// ν ~ N(0, Vⱼ); gross with probability ε, ν ~ N(0, s² V̄) around the
/// mixture's V̄, the same for every member. A gross error then says
/// nothing about the modes, while an innovation of a few σ of the quiet
/// member still speaks fully for the manoeuvring one, even when the gate
/// rejects it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MultipleModel {
    /// The members; the first is usually [`ModelVariant::base`].
    pub variants: Vec<ModelVariant>,
    /// ε, the prior probability that a measurement is gross.
    #[serde(default = "default_gross_probability")]
    pub gross_probability: f64,
    /// s, the spread of gross errors in σ of a good measurement.
    #[serde(default = "default_gross_scale")]
    pub gross_scale: f64,
    /// A second switching chain the flight may follow instead (`None`: the
    /// members' sojourns are known).
    #[serde(default)]
    pub quiet: Option<QuietChain>,
}

/// The hypothesis that the flight stays with the model as set far longer
/// than the bank's chain says: the same members and sojourns, but the
/// first member's mean sojourn `nominal_sojourn_s`.
///
/// Which chain a flight follows is a property of the flight (a vehicle
/// within its model's dispersions, or another one), so it is a static
/// hypothesis: each chain runs its own mode probabilities over the shared
/// members, and the two are weighed by how well each predicted the
/// measurements, Σⱼ μⱼ Λⱼ (the Bayesian estimate over a finite set of
/// transition matrices; Jilkov & Li, IEEE TSP 52(6), 2004). Where the
/// members' likelihoods agree, neither weight moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuietChain {
    /// Mean sojourn of the model as set in this chain, s.
    pub nominal_sojourn_s: f64,
    /// Prior probability of this chain.
    pub prior: f64,
    /// Neither chain's weight falls below this.
    pub floor: f64,
}

/// Default ε: the 1 % gross-error rate of the default scenario's radars.
pub const DEFAULT_GROSS_PROBABILITY: f64 = 0.01;
/// Default s: gross errors of tens of σ (the default scenario draws them
/// from 30 to 100 σ; real ones start lower).
pub const DEFAULT_GROSS_SCALE: f64 = 30.0;

fn default_gross_probability() -> f64 {
    DEFAULT_GROSS_PROBABILITY
}

fn default_gross_scale() -> f64 {
    DEFAULT_GROSS_SCALE
}

impl MultipleModel {
    /// A bank of `variants` with the default gross-error model.
    pub fn new(variants: Vec<ModelVariant>) -> Self {
        Self {
            variants,
            gross_probability: DEFAULT_GROSS_PROBABILITY,
            gross_scale: DEFAULT_GROSS_SCALE,
            quiet: None,
        }
    }

    /// ln of a member's ε-contaminated likelihood, from its Gaussian
    /// log-likelihood `member` and the gross-error one `gross`.
    pub fn contaminated(&self, member: f64, gross: f64) -> f64 {
        let good = (1.0 - self.gross_probability).ln() + member;
        let bad = self.gross_probability.ln() + gross;
        let top = good.max(bad);
        top + ((good - top).exp() + (bad - top).exp()).ln()
    }

    /// Checks the members' count and values.
    pub fn check(&self) -> Result<(), FusionError> {
        let k = self.variants.len();
        if !(1..=MAX_MODELS).contains(&k) {
            return Err(FusionError::Config {
                what: "number of models in the bank (1 to 3)",
                value: k as f64,
            });
        }
        for v in &self.variants {
            let checks = [
                ("model noise scale", v.noise_scale, v.noise_scale > 0.0),
                ("model sojourn time", v.sojourn_s, v.sojourn_s > 0.0),
                (
                    "model τ",
                    v.tau_s.unwrap_or(1.0),
                    v.tau_s.unwrap_or(1.0) > 0.0,
                ),
                (
                    "model initial probability",
                    v.initial_probability,
                    v.initial_probability >= 0.0,
                ),
            ];
            refuse_any(&checks)?;
        }
        let eps = self.gross_probability;
        let eps_ok = eps > 0.0 && eps < 1.0;
        if !(eps_ok && self.gross_scale > 1.0 && self.gross_scale.is_finite()) {
            return Err(FusionError::Config {
                what: "gross-error probability (0, 1) or scale (> 1)",
                value: if eps > 0.0 && eps < 1.0 {
                    self.gross_scale
                } else {
                    eps
                },
            });
        }
        if let Some(q) = self.quiet {
            let checks = [
                (
                    "quiet chain's sojourn",
                    q.nominal_sojourn_s,
                    q.nominal_sojourn_s > 0.0,
                ),
                (
                    "quiet chain's prior (0, 1)",
                    q.prior,
                    q.prior > 0.0 && q.prior < 1.0,
                ),
                (
                    "quiet chain's floor [0, 0.5)",
                    q.floor,
                    (0.0..0.5).contains(&q.floor),
                ),
            ];
            refuse_any(&checks)?;
        }
        let total: f64 = self.variants.iter().map(|v| v.initial_probability).sum();
        if total.is_nan() || total <= 0.0 {
            return Err(FusionError::Config {
                what: "sum of the models' initial probabilities",
                value: total,
            });
        }
        Ok(())
    }

    /// The initial mode probabilities, normalized (unused slots 0).
    pub fn initial_probabilities(&self) -> SVector<f64, MAX_MODELS> {
        let mut mu = SVector::<f64, MAX_MODELS>::zeros();
        for (m, v) in mu.iter_mut().zip(&self.variants) {
            *m = v.initial_probability;
        }
        mu / mu.sum()
    }

    /// Π(dt): row i, column j = P(mode j at t + dt | mode i at t), for the
    /// chain that leaves mode i at rate 1/sojourn_i, to each other mode
    /// alike (the exact exponential of its generator; unused slots stay).
    pub fn transition(&self, dt_s: f64) -> SMatrix<f64, MAX_MODELS, MAX_MODELS> {
        self.transition_of(dt_s, None)
    }

    /// Π(dt) of the chain `chain` (0: the members' own, 1: the quiet one).
    pub fn chain_transition(
        &self,
        chain: usize,
        dt_s: f64,
    ) -> SMatrix<f64, MAX_MODELS, MAX_MODELS> {
        let first = (chain == 1)
            .then_some(self.quiet)
            .flatten()
            .map(|q| q.nominal_sojourn_s);
        self.transition_of(dt_s, first)
    }

    fn transition_of(
        &self,
        dt_s: f64,
        first_sojourn_s: Option<f64>,
    ) -> SMatrix<f64, MAX_MODELS, MAX_MODELS> {
        let k = self.variants.len();
        let mut generator = SMatrix::<f64, MAX_MODELS, MAX_MODELS>::zeros();
        if k > 1 {
            for (i, v) in self.variants.iter().enumerate() {
                let sojourn_s = match (i, first_sojourn_s) {
                    (0, Some(t)) => t,
                    _ => v.sojourn_s,
                };
                let rate = 1.0 / sojourn_s;
                for j in 0..k {
                    generator[(i, j)] = if i == j { -rate } else { rate / (k - 1) as f64 };
                }
            }
        }
        expm(&(generator * dt_s))
    }
}

/// The first of `checks` (what, value, in range) whose value is out of
/// range or not finite, as a configuration error.
fn refuse_any(checks: &[(&'static str, f64, bool)]) -> Result<(), FusionError> {
    match checks
        .iter()
        .find(|(_, value, ok)| !(*ok && value.is_finite()))
    {
        Some(&(what, value, _)) => Err(FusionError::Config { what, value }),
        None => Ok(()),
    }
}

/// The moment-matched Gaussian of a mixture of Gaussians N(xⱼ, Pⱼ) with
/// weights `w` that sum to one: x = Σ wⱼ xⱼ and
/// P = Σ wⱼ (Pⱼ + (xⱼ − x)(xⱼ − x)ᵀ). Each Pⱼ must be symmetric: only its
/// lower triangle is read.
pub fn moment_match<const N: usize>(
    w: &[f64],
    x: &[SVector<f64, N>],
    p: &[SMatrix<f64, N, N>],
) -> (SVector<f64, N>, SMatrix<f64, N, N>) {
    let mean: SVector<f64, N> = x.iter().zip(w).map(|(x, w)| x * *w).sum();
    let mut cov = SMatrix::<f64, N, N>::zeros();
    for ((x, p), w) in x.iter().zip(p).zip(w) {
        add_spread(&mut cov, p, &(x - mean), *w);
    }
    // Exactly symmetric already: (P + Pᵀ)/2 would give the same bits.
    cov.fill_upper_triangle_with_lower_triangle();
    (mean, cov)
}

/// The lower triangle of `acc` += (P + d dᵀ)·w, entry for entry the
/// numbers of the full expression: P is exactly symmetric (every write of
/// a filter's covariance symmetrizes or scales it), and d_a·d_b = d_b·d_a,
/// so the upper triangle would repeat the lower one bit for bit.
fn add_spread<const N: usize>(
    acc: &mut SMatrix<f64, N, N>,
    p: &SMatrix<f64, N, N>,
    d: &SVector<f64, N>,
    w: f64,
) {
    let d = d.as_slice();
    let columns = acc.as_mut_slice().chunks_exact_mut(N);
    for (b, (out, col)) in columns.zip(p.as_slice().chunks_exact(N)).enumerate() {
        let db = d[b];
        for ((o, pa), da) in out[b..].iter_mut().zip(&col[b..]).zip(&d[b..]) {
            *o += (pa + da * db) * w;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn two() -> MultipleModel {
        MultipleModel::new(vec![
            ModelVariant::base(60.0, 0.9),
            ModelVariant {
                noise_scale: 10.0,
                tau_s: Some(120.0),
                sojourn_s: 30.0,
                initial_probability: 0.1,
            },
        ])
    }

    /// The two-state chain has the closed form
    /// p₀₁(t) = a/(a+b)·(1 − e^{−(a+b)t}), a = 1/T₀, b = 1/T₁.
    #[test]
    fn transition_matches_the_two_state_closed_form() {
        let mm = two();
        let (a, b, t) = (1.0 / 60.0, 1.0 / 30.0, 7.5);
        let pi = mm.transition(t);
        let p01 = a / (a + b) * (1.0 - (-(a + b) * t).exp());
        let p10 = b / (a + b) * (1.0 - (-(a + b) * t).exp());
        assert!((pi[(0, 1)] - p01).abs() < 1e-14, "{}", pi[(0, 1)]);
        assert!((pi[(1, 0)] - p10).abs() < 1e-14);
        for i in 0..2 {
            assert!((pi.row(i).sum() - 1.0).abs() < 1e-14);
        }
        // Composing two half steps is one whole step (a Markov chain).
        let half = mm.transition(t / 2.0);
        assert!((half * half - pi).abs().max() < 1e-14);
        assert_eq!(pi[(2, 2)], 1.0);
    }

    /// The quiet chain is the same chain with the first member's sojourn
    /// changed: the two-state closed form with T₀ = 3000 s.
    #[test]
    fn the_quiet_chain_holds_the_model_as_set_longer() {
        let mut mm = two();
        mm.quiet = Some(QuietChain {
            nominal_sojourn_s: 3000.0,
            prior: 0.5,
            floor: 0.0,
        });
        let (a, b, t) = (1.0 / 3000.0, 1.0 / 30.0, 7.5);
        let pi = mm.chain_transition(1, t);
        let p01 = a / (a + b) * (1.0 - (-(a + b) * t).exp());
        let p10 = b / (a + b) * (1.0 - (-(a + b) * t).exp());
        assert!((pi[(0, 1)] - p01).abs() < 1e-14, "{}", pi[(0, 1)]);
        assert!((pi[(1, 0)] - p10).abs() < 1e-14);
        assert_eq!(mm.chain_transition(0, t), mm.transition(t));
    }

    #[test]
    fn a_variant_scales_the_noise_and_cuts_tau() {
        let base = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
            tau_s: 2400.0,
            sigma_mps2: 2.0,
        });
        let m = two().variants[1].apply(&base);
        let Kinematics::GaussMarkovAcceleration { tau_s, sigma_mps2 } = m.kinematics else {
            panic!("{:?}", m.kinematics);
        };
        assert_eq!(tau_s, 120.0);
        // 10× the σ of 2 m/s²: 400 (m/s²)² on the diagonal, nothing across.
        let cov = |i: usize, j: usize| sigma_mps2 * sigma_mps2 * m.acceleration_shape_ssk[i][j];
        assert!((cov(1, 1) - 400.0).abs() < 1e-9 && cov(0, 1) == 0.0);
        assert_eq!(two().variants[0].apply(&base), base);
        let p = two().initial_probabilities();
        assert!((p[0] - 0.9).abs() < 1e-15 && p[2] == 0.0);
    }

    #[test]
    fn a_variant_leaves_the_floor_unscaled() {
        let mut base = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
            tau_s: 2400.0,
            sigma_mps2: 2.0,
        });
        base.acceleration_floor_mps2 = 0.5;
        let m = two().variants[1].apply(&base);
        let Kinematics::GaussMarkovAcceleration { sigma_mps2, .. } = m.kinematics else {
            panic!("{:?}", m.kinematics);
        };
        // 4 = 3.75 of thrust + 0.25 of floor; the member: 100·3.75 + 0.25.
        let c = sigma_mps2 * sigma_mps2 * m.acceleration_shape_ssk[2][2];
        assert!((c - 375.25).abs() < 1e-9, "{c}");
        // A model that is all floor (a coast) is the same in every member.
        base.acceleration_floor_mps2 = 2.0;
        let coast = two().variants[1].apply(&base);
        let Kinematics::GaussMarkovAcceleration { sigma_mps2, .. } = coast.kinematics else {
            panic!("{:?}", coast.kinematics);
        };
        assert!((sigma_mps2.powi(2) * coast.acceleration_shape_ssk[0][0] - 4.0).abs() < 1e-12);
    }

    /// Far out, every member's likelihood is the gross-error one; near
    /// the centre, the member's own (ln(1 − ε) below it).
    #[test]
    fn contaminated_likelihood_has_both_limits() {
        let mm = two();
        let gross = -30.0;
        assert!((mm.contaminated(-1e6, gross) - (0.01f64.ln() + gross)).abs() < 1e-12);
        assert!((mm.contaminated(0.0, gross) - 0.99f64.ln()).abs() < 1e-12);
        // Where both weigh equally: ln(2·0.99·e⁰) at member = ln(0.01/0.99) + gross.
        let tie = (0.01f64 / 0.99).ln() + gross;
        assert!((mm.contaminated(tie, gross) - (tie + (2.0f64 * 0.99).ln())).abs() < 1e-12);
    }

    #[test]
    fn bad_banks_are_refused() {
        let mut mm = two();
        mm.variants[1].sojourn_s = 0.0;
        assert!(mm.check().is_err());
        let mut mm = two();
        mm.variants[0].noise_scale = f64::NAN;
        assert!(mm.check().is_err());
        assert!(MultipleModel::new(vec![]).check().is_err());
        let mut mm = two();
        mm.gross_probability = 1.0;
        assert!(mm.check().is_err());
        let mut mm = two();
        mm.variants
            .iter_mut()
            .for_each(|v| v.initial_probability = 0.0);
        assert!(mm.check().is_err());
        assert!(two().check().is_ok());
        for (sojourn, prior, floor) in [(0.0, 0.5, 0.0), (3000.0, 1.0, 0.0), (3000.0, 0.5, 0.5)] {
            let mut mm = two();
            mm.quiet = Some(QuietChain {
                nominal_sojourn_s: sojourn,
                prior,
                floor,
            });
            assert!(mm.check().is_err(), "{sojourn} {prior} {floor}");
        }
    }
}
