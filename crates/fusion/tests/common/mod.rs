//! Toy channels and a toy nominal shared by the integration tests.
#![allow(dead_code, clippy::unwrap_used, clippy::expect_used)]

use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_core::hermite::Node;
use ascent_core::nominal::Nominal;
use ascent_fusion::state::{StateLayout, POS, VEL};
use ascent_fusion::{
    Channel, ChannelError, Context, Linearization, ModelVariant, MultipleModel, Observation,
};
use hifitime::Epoch;
use nalgebra::{SMatrix, SVector, Vector3};
use rand::Rng;
use rand_distr::StandardNormal;

/// A linear channel z = H x + η, η ~ N(0, diag σ²), on the deviation state.
pub struct LinearChannel<const N: usize> {
    pub name: String,
    pub dim: usize,
    pub h: SMatrix<f64, 6, N>,
    pub sigma: [f64; 6],
}

impl<const N: usize> LinearChannel<N> {
    /// Measures the three position components, σ each.
    pub fn position(sigma: f64) -> Self {
        let mut h = SMatrix::zeros();
        for k in 0..3 {
            h[(k, POS + k)] = 1.0;
        }
        Self {
            name: "position".into(),
            dim: 3,
            h,
            sigma: [sigma; 6],
        }
    }

    /// Measures position (σ `sigma_pos` each) and velocity (`sigma_vel`):
    /// a receiver's fix.
    pub fn fix(sigma_pos: f64, sigma_vel: f64) -> Self {
        let mut h = SMatrix::zeros();
        for k in 0..3 {
            h[(k, POS + k)] = 1.0;
            h[(3 + k, VEL + k)] = 1.0;
        }
        Self {
            name: "fix".into(),
            dim: 6,
            h,
            sigma: [
                sigma_pos, sigma_pos, sigma_pos, sigma_vel, sigma_vel, sigma_vel,
            ],
        }
    }

    /// Measures state `index` alone.
    pub fn scalar(index: usize, sigma: f64) -> Self {
        let mut h = SMatrix::zeros();
        h[(0, index)] = 1.0;
        Self {
            name: format!("state{index}"),
            dim: 1,
            h,
            sigma: [sigma; 6],
        }
    }

    /// R for this channel.
    pub fn r(&self) -> SMatrix<f64, 6, 6> {
        let mut r = SMatrix::zeros();
        for k in 0..self.dim {
            r[(k, k)] = self.sigma[k] * self.sigma[k];
        }
        r
    }

    /// A noisy observation of the true deviation `x` at `epoch`.
    pub fn observe(&self, epoch: Epoch, x: &SVector<f64, N>, rng: &mut impl Rng) -> Observation {
        let z = self.h * x;
        let mut values = [0.0; 6];
        for k in 0..self.dim {
            let n: f64 = rng.sample(StandardNormal);
            values[k] = z[k] + self.sigma[k] * n;
        }
        Observation::full(epoch, &values[..self.dim])
    }
}

impl<const N: usize> Channel<N> for LinearChannel<N> {
    fn name(&self) -> &str {
        &self.name
    }

    fn linearize(
        &self,
        obs: &Observation,
        _ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let predicted = self.h * x;
        out.dim = 0;
        for k in 0..self.dim {
            if !obs.has(k) {
                continue;
            }
            let row = out.dim;
            out.component[row] = k as u8;
            out.innovation[row] = obs.value[k] - predicted[k];
            out.h.set_row(row, &self.h.row(k));
            out.r[(row, row)] = self.sigma[k] * self.sigma[k];
            out.dim += 1;
        }
        if out.dim == 0 {
            return Err(ChannelError::Empty);
        }
        Ok(())
    }
}

/// Measures the absolute position in SSK: z = r_nominal(t) + δr + η.
pub struct AbsolutePosition {
    pub sigma: f64,
}

impl<const N: usize> Channel<N> for AbsolutePosition {
    fn name(&self) -> &str {
        "absolute-position"
    }

    fn linearize(
        &self,
        obs: &Observation,
        ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let nominal = ctx.nominal()?;
        let t = nominal.t_s(obs.epoch);
        let (r, _, _) = nominal
            .state_ssk(t)
            .map_err(|e| ChannelError::OutsideNominal(e.to_string()))?;
        out.dim = 3;
        for k in 0..3 {
            out.component[k] = k as u8;
            out.innovation[k] = obs.value[k] - (r[k] + x[POS + k]);
            out.h[(k, POS + k)] = 1.0;
            out.r[(k, k)] = self.sigma * self.sigma;
        }
        Ok(())
    }
}

/// The epoch of lift-off used by every test.
pub fn liftoff() -> Epoch {
    Epoch::from_gregorian_utc_at_midnight(2025, 6, 1)
}

/// A straight, uniformly accelerated toy nominal from 0 to 2000 s, shifted
/// by `offset_m` (with velocity `offset_mps`).
pub fn toy_nominal_shifted(offset_m: Vector3<f64>, offset_mps: Vector3<f64>) -> Nominal {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 1.0,
        liftoff: liftoff(),
    };
    let a = Vector3::new(20.0, 10.0, 0.5);
    let nodes = (0..=40)
        .map(|i| {
            let t = 50.0 * i as f64;
            Node {
                t_s: t,
                r_m: a * (0.5 * t * t) + offset_m + offset_mps * t,
                v_mps: a * t + offset_mps,
                a_mps2: Some(a),
            }
        })
        .collect();
    Nominal::from_ssk_nodes(site, nodes).unwrap()
}

/// The toy nominal without shift.
pub fn toy_nominal() -> Nominal {
    toy_nominal_shifted(Vector3::zeros(), Vector3::zeros())
}

/// A sample of N(0, P) using the Cholesky factor of P.
pub fn sample_gaussian<const N: usize>(
    p: &SMatrix<f64, N, N>,
    rng: &mut impl Rng,
) -> SVector<f64, N> {
    let l = nalgebra::Cholesky::new(*p).unwrap().l();
    let z = SVector::<f64, N>::from_fn(|_, _| rng.sample(StandardNormal));
    l * z
}

/// A sample of N(0, Q) for a positive semi-definite Q: by Cholesky when Q is
/// definite (continuous in Q, so tiny numerical changes keep the samples),
/// else by eigen-decomposition.
pub fn sample_psd<const N: usize>(q: &SMatrix<f64, N, N>, rng: &mut impl Rng) -> SVector<f64, N> {
    if let Some(c) = nalgebra::Cholesky::new(*q) {
        let z = SVector::<f64, N>::from_fn(|_, _| rng.sample(StandardNormal));
        return c.l() * z;
    }
    let eig = nalgebra::DMatrix::from_column_slice(N, N, q.as_slice()).symmetric_eigen();
    let z = nalgebra::DVector::<f64>::from_fn(N, |i, _| {
        let n: f64 = rng.sample(StandardNormal);
        n * eig.eigenvalues[i].max(0.0).sqrt()
    });
    SVector::<f64, N>::from_column_slice((eig.eigenvectors * z).as_slice())
}

/// `epoch0 + s` seconds.
pub fn at(epoch0: Epoch, s: f64) -> Epoch {
    epoch0 + hifitime::Duration::from_seconds(s)
}

/// A two-member bank: the model as set (sojourn 60 s, 90 % at the start)
/// and a manoeuvring member with `noise_scale` × its noise and τ = `tau_s`
/// (sojourn 30 s).
pub fn two_member_bank(noise_scale: f64, tau_s: f64) -> MultipleModel {
    let manoeuvre = ModelVariant {
        noise_scale,
        tau_s: Some(tau_s),
        sojourn_s: 30.0,
        initial_probability: 0.1,
    };
    MultipleModel::new(vec![ModelVariant::base(60.0, 0.9), manoeuvre])
}

/// Position, velocity, acceleration, a two-state clock (TCXO) and one
/// random-walk offset: 12 states, the shape of a tight GNSS filter.
pub fn pva_clock(offset_q_per_s: f64) -> StateLayout {
    use ascent_fusion::state::{Block, BlockModel};
    StateLayout::PVA
        .with(Block {
            name: "clock",
            model: BlockModel::Clock(ascent_fusion::ClockModel::tcxo()),
        })
        .with(Block {
            name: "offset",
            model: BlockModel::RandomWalk {
                q_per_s: offset_q_per_s,
            },
        })
}

/// [`pva_clock`] and a three-state Gauss–Markov bias (τ 1 h, σ 2 m): 15.
pub fn pva_clock_bias() -> StateLayout {
    use ascent_fusion::state::{Block, BlockModel};
    pva_clock(1e-4).with(Block {
        name: "bias",
        model: BlockModel::GaussMarkov3 {
            axes: ascent_fusion::GaussMarkov::axes(2.0, [1.0; 3], [3600.0; 3]),
        },
    })
}
