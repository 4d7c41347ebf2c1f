//! Filter benchmarks on the 12-state tight-coupling layout (PVA + clock +
//! GLONASS offset): prediction (closed form and model (c)), one
//! 3-component update and one scalar update.
//!
//! Run: `CARGO_TARGET_DIR=/work/target-fusion cargo bench -p ascent-fusion`.
#![allow(clippy::unwrap_used, clippy::expect_used)]

#[path = "../tests/common/mod.rs"]
mod common;

use ascent_core::frames::LaunchSite;
use ascent_core::geodetic::Geodetic;
use ascent_core::hermite::Node;
use ascent_core::nominal::Nominal;
use ascent_fusion::state::POS;
use ascent_fusion::{
    Channel, ChannelError, ChannelId, Context, Dynamics, Filter, GateConfig, Kinematics,
    Linearization, Observation, ProcessModel,
};
use common::pva_clock;
use divan::{black_box, Bencher};
use hifitime::{Duration, Epoch};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

const N: usize = 12;

fn main() {
    divan::main();
}

/// z = x[first..first+dim] + noise, σ each.
struct Direct {
    first: usize,
    dim: usize,
    sigma: f64,
}

impl Channel<N> for Direct {
    fn name(&self) -> &str {
        "direct"
    }

    fn linearize(
        &self,
        obs: &Observation,
        _ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        out.dim = self.dim;
        for k in 0..self.dim {
            out.component[k] = k as u8;
            out.innovation[k] = obs.value[k] - x[self.first + k];
            out.h[(k, self.first + k)] = 1.0;
            out.r[(k, k)] = self.sigma * self.sigma;
        }
        Ok(())
    }
}

fn nominal() -> Nominal {
    let site = LaunchSite {
        geodetic: Geodetic::from_degrees(45.92, 63.34, 90.0),
        azimuth_rad: 1.0,
        liftoff: Epoch::from_gregorian_utc_at_midnight(2025, 6, 1),
    };
    let nodes = (0..3)
        .map(|i| Node {
            t_s: 1000.0 * i as f64,
            r_m: Vector3::zeros(),
            v_mps: Vector3::zeros(),
            a_mps2: None,
        })
        .collect();
    Nominal::from_ssk_nodes(site, nodes).unwrap()
}

fn filter() -> (Filter<N>, ChannelId, ChannelId) {
    let model = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
        tau_s: 30.0,
        sigma_mps2: 0.5,
    });
    let t0 = Epoch::from_gregorian_utc_at_midnight(2025, 6, 1);
    let p0 = SMatrix::<f64, N, N>::identity() * 100.0;
    let mut f = Filter::new(pva_clock(1e-4), model, t0, SVector::zeros(), p0).unwrap();
    let open = GateConfig {
        gate: ascent_fusion::Gate::Open,
    };
    let three = Direct {
        first: POS,
        dim: 3,
        sigma: 5.0,
    };
    let one = Direct {
        first: 9,
        dim: 1,
        sigma: 3.0,
    };
    let a = f.add_channel(Box::new(three), open).unwrap();
    let b = f.add_channel(Box::new(one), open).unwrap();
    (f, a, b)
}

#[divan::bench]
fn predict_closed_form(bencher: Bencher) {
    let (mut f, _, _) = filter();
    let step = Duration::from_milliseconds(100.0);
    let mut t = f.epoch();
    bencher.bench_local(|| {
        t += step;
        f.predict_to(black_box(t)).unwrap();
    });
}

#[divan::bench]
fn predict_model_c_van_loan(bencher: Bencher) {
    let (mut f, _, _) = filter();
    let d = Dynamics {
        gravity_gradient_ssk: Matrix3::from_diagonal(&Vector3::new(-1.5e-6, 3e-6, -1.5e-6)),
        omega_ssk_radps: Vector3::new(3e-5, 5e-5, 4e-5),
    };
    let step = Duration::from_milliseconds(100.0);
    let mut t = f.epoch();
    bencher.bench_local(|| {
        t += step;
        f.predict_to_with(black_box(t), &d).unwrap();
    });
}

/// One update at the filter's epoch (no prediction), 3 components.
#[divan::bench]
fn update_3_components(bencher: Bencher) {
    let nominal = nominal();
    let layout = pva_clock(1e-4);
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let (mut f, a, _) = filter();
    let obs = Observation::full(f.epoch(), &[1.0, -2.0, 0.5]);
    bencher.bench_local(|| black_box(f.process(a, black_box(&obs), &ctx)));
}

/// One update at the filter's epoch (no prediction), scalar.
#[divan::bench]
fn update_scalar(bencher: Bencher) {
    let nominal = nominal();
    let layout = pva_clock(1e-4);
    let ctx = Context {
        nominal: Some(&nominal),
        layout: &layout,
    };
    let (mut f, _, b) = filter();
    let obs = Observation::full(f.epoch(), &[0.3]);
    bencher.bench_local(|| black_box(f.process(b, black_box(&obs), &ctx)));
}

/// A dense covariance with correlations, variances spanning 1e6.
fn dense<const K: usize>() -> SMatrix<f64, K, K> {
    let l = SMatrix::<f64, K, K>::from_fn(|i, j| match i.cmp(&j) {
        std::cmp::Ordering::Less => 0.0,
        std::cmp::Ordering::Equal => 10f64.powi(i as i32 % 4),
        std::cmp::Ordering::Greater => 0.3 * ((i * 7 + j * 3) % 5) as f64 - 0.6,
    });
    l * l.transpose()
}

/// The SPD check run after every update of every member (12 × 12: radar
/// and loose; 16 × 16: tight with its GNSS biases), against nalgebra's
/// Cholesky, which it replaced (session 19).
#[divan::bench(consts = [12, 15, 16])]
fn spd_check<const K: usize>(bencher: Bencher) {
    let p = dense::<K>();
    assert!(ascent_fusion::is_spd(&p));
    bencher.bench_local(|| ascent_fusion::is_spd(black_box(&p)));
}

/// nalgebra's Cholesky on the same matrices (the peer in the same run).
#[divan::bench(consts = [12, 15, 16])]
fn spd_check_nalgebra<const K: usize>(bencher: Bencher) {
    let p = dense::<K>();
    bencher.bench_local(|| nalgebra::Cholesky::new(black_box(p)).is_some());
}
