//! Process models: how the deviation state evolves between measurements
//! and how much it may wander (paper eq. 5, 6, 9).
//!
//! * (a) [`Kinematics::WhiteAcceleration`]: the 6-state (r, v) deviation
//!   driven by white acceleration (paper eq. 5 with G = 0).
//! * (b) [`Kinematics::RandomWalkAcceleration`] and
//!   [`Kinematics::GaussMarkovAcceleration`]: acceleration as a state, the
//!   paper's "uniformly accelerated" deviation with a slowly wandering
//!   acceleration.
//! * (c) either of the above plus the gravity gradient and the Earth-rotation
//!   terms, supplied per step as [`crate::dynamics::Dynamics`] (paper eq. 6);
//!   Φ and Q then come from Van Loan's matrix exponential.
//!
//! The blocks after the kinematic states (a receiver clock, an inter-system
//! offset, a bias) carry their own models in the layout
//! ([`crate::state::BlockModel`]): the two-state clock is [`ClockModel`],
//! a bias per axis [`GaussMarkov`].

use crate::error::FusionError;
use crate::kinematics::axis_blocks;
use crate::state::{BlockModel, StateLayout};
use nalgebra::{Matrix3, SMatrix};
use serde::{Deserialize, Serialize};

/// Speed of light, m/s.
const C_MPS: f64 = 299_792_458.0;

/// The kinematic part of the process model, isotropic over the three SSK axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Kinematics {
    /// (a) White acceleration of spectral density `q_m2ps3` (m²/s³) per
    /// axis; for the 6-state layout without acceleration (paper eq. 5).
    WhiteAcceleration {
        /// Spectral density of the acceleration noise, m²/s³.
        q_m2ps3: f64,
    },
    /// (b) Acceleration state driven by white jerk of spectral density
    /// `q_m2ps5` (m²/s⁵): a random walk of the acceleration.
    RandomWalkAcceleration {
        /// Spectral density of the jerk noise, m²/s⁵.
        q_m2ps5: f64,
    },
    /// (b) Acceleration state as a first-order Gauss–Markov process,
    /// ȧ = −a/τ + w, with steady-state standard deviation `sigma_mps2`.
    GaussMarkovAcceleration {
        /// Correlation time τ, s.
        tau_s: f64,
        /// Steady-state σ of the acceleration deviation, m/s².
        sigma_mps2: f64,
    },
}

impl Kinematics {
    /// Number of kinematic orders per axis: 2 (r, v) or 3 (r, v, a).
    pub fn chain_len(&self) -> usize {
        match self {
            Self::WhiteAcceleration { .. } => 2,
            _ => 3,
        }
    }

    /// Decay rate β = 1/τ of the driven state (0 for a random walk), 1/s.
    pub fn beta(&self) -> f64 {
        match *self {
            Self::GaussMarkovAcceleration { tau_s, .. } => 1.0 / tau_s,
            _ => 0.0,
        }
    }

    /// Spectral density of the white noise driving the last state.
    pub fn q(&self) -> f64 {
        match *self {
            Self::WhiteAcceleration { q_m2ps3 } => q_m2ps3,
            Self::RandomWalkAcceleration { q_m2ps5 } => q_m2ps5,
            Self::GaussMarkovAcceleration { tau_s, sigma_mps2 } => {
                2.0 * sigma_mps2 * sigma_mps2 / tau_s
            }
        }
    }

    /// The per-axis closed-form Φ and Q over `dt` (leading `chain_len` block).
    pub fn axis_transition(&self, dt_s: f64) -> (Matrix3<f64>, Matrix3<f64>) {
        axis_blocks(self.chain_len(), self.beta(), self.q(), dt_s)
    }
}

/// The two-state receiver clock: bias b (m) and drift d (m/s),
/// ḃ = d + w_b, ḋ = w_d.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ClockModel {
    /// Spectral density of the bias (white frequency) noise, m²/s.
    pub q_bias_m2ps: f64,
    /// Spectral density of the drift (random-walk frequency) noise, m²/s³.
    pub q_drift_m2ps3: f64,
}

impl ClockModel {
    /// From the Allan-variance power-law coefficients h₀ and h₋₂ of the
    /// oscillator: q_b = c² h₀/2, q_d = 2π² c² h₋₂.
    pub fn from_allan(h0: f64, h_minus2: f64) -> Self {
        let c2 = C_MPS * C_MPS;
        Self {
            q_bias_m2ps: c2 * h0 / 2.0,
            q_drift_m2ps3: 2.0 * std::f64::consts::PI.powi(2) * c2 * h_minus2,
        }
    }

    /// A temperature-compensated crystal (h₀ = 2e−19, h₋₂ = 2e−20).
    pub fn tcxo() -> Self {
        Self::from_allan(2e-19, 2e-20)
    }

    /// Φ and Q of (bias, drift) over `dt`.
    pub fn transition(&self, dt: f64) -> ([[f64; 2]; 2], [[f64; 2]; 2]) {
        let (qb, qd) = (self.q_bias_m2ps, self.q_drift_m2ps3);
        let q01 = qd * dt * dt / 2.0;
        (
            [[1.0, dt], [0.0, 1.0]],
            [[qb * dt + qd * dt.powi(3) / 3.0, q01], [q01, qd * dt]],
        )
    }
}

/// The complete process model of the deviation state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProcessModel {
    /// Position, velocity and (optionally) acceleration.
    pub kinematics: Kinematics,
    /// Shape Σ of the kinematic driving noise across the SSK axes: the
    /// noise density is `kinematics.q()` · Σ (identity: the same on every
    /// axis). A vehicle's acceleration errors lie mostly along its thrust,
    /// so the caller may orient Σ along it (symmetric, positive
    /// semi-definite; rows x, y, z).
    #[serde(default = "identity3")]
    pub acceleration_shape_ssk: [[f64; 3]; 3],
    /// Spectral density of a white acceleration acting straight on the
    /// velocity, SSK, m²/s³ (zeros: none). Short pulses of acceleration,
    /// such as a stage burning a moment longer or shorter than the nominal,
    /// are velocity kicks rather than a persisting acceleration; over the
    /// short prediction steps the gravity gradient's effect on it is
    /// neglected.
    #[serde(default)]
    pub velocity_noise_ssk_m2ps3: [[f64; 3]; 3],
    /// The part of a Gauss–Markov acceleration's steady σ on every axis,
    /// m/s², that is not the vehicle's own (gravity-model errors), already
    /// included in σ²·`acceleration_shape_ssk`. A bank's members scale
    /// only the rest ([`crate::imm::ModelVariant`]): a manoeuvre is the
    /// thrust's, and a coast whose model keeps only this floor has nothing
    /// to manoeuvre with (0: the members scale everything).
    #[serde(default)]
    pub acceleration_floor_mps2: f64,
}

fn identity3() -> [[f64; 3]; 3] {
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
}

/// A first-order Gauss–Markov process ẋ = −x/τ + w of steady-state σ.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GaussMarkov {
    /// Correlation time τ, s.
    pub tau_s: f64,
    /// Steady-state standard deviation.
    pub sigma: f64,
}

impl GaussMarkov {
    /// Φ = e^(−T/τ) and Q = σ² (1 − e^(−2T/τ)) over `dt_s` (exact).
    pub fn transition(&self, dt_s: f64) -> (f64, f64) {
        let phi = (-dt_s / self.tau_s).exp();
        (phi, self.sigma * self.sigma * (1.0 - phi * phi))
    }

    /// Three processes, one per axis: axis k with τ `tau_s[k]` and σ
    /// `sigma · sigma_ratio[k]`.
    pub fn axes(sigma: f64, sigma_ratio: [f64; 3], tau_s: [f64; 3]) -> [Self; 3] {
        std::array::from_fn(|k| Self {
            tau_s: tau_s[k],
            sigma: sigma * sigma_ratio[k],
        })
    }
}

impl ProcessModel {
    /// A model with only kinematics: no shaping, no velocity noise, no
    /// floor.
    pub fn new(kinematics: Kinematics) -> Self {
        Self {
            kinematics,
            acceleration_shape_ssk: identity3(),
            velocity_noise_ssk_m2ps3: [[0.0; 3]; 3],
            acceleration_floor_mps2: 0.0,
        }
    }

    /// Whether the acceleration shape is symmetric, finite and positive
    /// semi-definite (its leading minors and diagonal are ≥ 0).
    fn shape_is_valid(&self) -> bool {
        is_covariance(&self.acceleration_shape_ssk) && is_covariance(&self.velocity_noise_ssk_m2ps3)
    }

    /// Checks that the model fits `layout` and its parameters are valid.
    pub fn check(&self, layout: &StateLayout) -> Result<(), FusionError> {
        layout.check()?;
        let has_acc_model = self.kinematics.chain_len() == 3;
        if has_acc_model != layout.acceleration {
            return Err(FusionError::ModelLayout(if layout.acceleration {
                "acceleration states need an acceleration model (random walk or Gauss–Markov)"
            } else {
                "an acceleration model needs acceleration states in the layout"
            }));
        }
        let checks = [
            ("kinematic noise density", self.kinematics.q()),
            ("decay rate 1/τ", self.kinematics.beta()),
            ("acceleration floor", self.acceleration_floor_mps2),
        ];
        for (what, value) in checks {
            if !(value.is_finite() && value >= 0.0) {
                return Err(FusionError::Config { what, value });
            }
        }
        if !self.shape_is_valid() {
            return Err(FusionError::Config {
                what: "acceleration shape or velocity noise (symmetric, positive semi-definite)",
                value: self.acceleration_shape_ssk[0][0],
            });
        }
        Ok(())
    }

    /// Closed-form Φ and Q over `dt_s` for models (a) and (b) (paper eq. 9).
    pub fn discretize<const N: usize>(
        &self,
        layout: &StateLayout,
        dt_s: f64,
        phi: &mut SMatrix<f64, N, N>,
        q: &mut SMatrix<f64, N, N>,
    ) {
        phi.fill_with_identity();
        q.fill(0.0);
        let (phi_axis, q_axis) = self.kinematics.axis_transition(dt_s);
        let len = self.kinematics.chain_len();
        let shape = &self.acceleration_shape_ssk;
        for (axis, row) in shape.iter().enumerate() {
            for j in 0..len {
                for l in 0..len {
                    set(phi, 3 * j + axis, 3 * l + axis, phi_axis[(j, l)]);
                    // The axes share one dynamics, so Q is Q_axis ⊗ Σ.
                    for (other, s) in row.iter().enumerate() {
                        set(q, 3 * j + axis, 3 * l + other, q_axis[(j, l)] * s);
                    }
                }
            }
        }
        self.add_velocity_noise(dt_s, q);
        discretize_blocks(layout, dt_s, phi, q);
    }

    /// Adds the white velocity noise S over `dt_s`: Q_vv += S·T,
    /// Q_pv += S·T²/2, Q_pp += S·T³/3.
    pub(crate) fn add_velocity_noise<const N: usize>(&self, dt_s: f64, q: &mut SMatrix<f64, N, N>) {
        let s = &self.velocity_noise_ssk_m2ps3;
        if s.iter().flatten().all(|v| *v == 0.0) {
            return;
        }
        let (t1, t2, t3) = (dt_s, dt_s * dt_s / 2.0, dt_s.powi(3) / 3.0);
        for (i, row) in s.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                for (r, c, k) in [(0, 0, t3), (0, 3, t2), (3, 0, t2), (3, 3, t1)] {
                    if let Some(e) = q.get_mut((r + i, c + j)) {
                        *e += v * k;
                    }
                }
            }
        }
    }
}

/// Writes the blocks' parts of Φ and Q, each from its own model.
pub(crate) fn discretize_blocks<const N: usize>(
    layout: &StateLayout,
    dt_s: f64,
    phi: &mut SMatrix<f64, N, N>,
    q: &mut SMatrix<f64, N, N>,
) {
    for (at, block) in layout.blocks() {
        match &block.model {
            BlockModel::Clock(clock) => {
                let (cp, cq) = clock.transition(dt_s);
                for (j, (prow, qrow)) in cp.iter().zip(cq.iter()).enumerate() {
                    for l in 0..2 {
                        set(phi, at + j, at + l, prow[l]);
                        set(q, at + j, at + l, qrow[l]);
                    }
                }
            }
            BlockModel::RandomWalk { q_per_s } => {
                set(phi, at, at, 1.0);
                set(q, at, at, q_per_s * dt_s);
            }
            BlockModel::GaussMarkov3 { axes } => {
                for (k, process) in (at..at + 3).zip(axes) {
                    let (p, qv) = process.transition(dt_s);
                    set(phi, k, k, p);
                    set(q, k, k, qv);
                }
            }
        }
    }
}

/// Whether `m` is symmetric, finite and positive semi-definite.
fn is_covariance(m: &[[f64; 3]; 3]) -> bool {
    let m = Matrix3::from_fn(|i, j| m[i][j]);
    let symmetric = (m - m.transpose()).abs().max() <= 1e-12 * m.abs().max();
    let eig = m.symmetric_eigenvalues();
    m.iter().all(|v| v.is_finite()) && symmetric && eig.min() >= -1e-12 * eig.max().abs()
}

/// Sets m[(i, j)] when inside the matrix (never panics).
pub(crate) fn set<const N: usize>(m: &mut SMatrix<f64, N, N>, i: usize, j: usize, v: f64) {
    if let Some(e) = m.get_mut((i, j)) {
        *e = v;
    }
}
