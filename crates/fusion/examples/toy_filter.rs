//! A small filter on a toy channel: a 9-state absolute state (position,
//! velocity, acceleration; no nominal trajectory) tracked from noisy
//! position fixes at 1 Hz, with a few gross errors; prints each
//! disposition that is not a plain use, the channel statistics, and the
//! smoothed start of the run.
//!
//! Run: `cargo run -p ascent-fusion --example toy_filter`.

use ascent_fusion::hifitime::{Duration, Epoch};
use ascent_fusion::nalgebra::{SMatrix, SVector, Vector3};
use ascent_fusion::state::{StateLayout, POS};
use ascent_fusion::{
    Channel, ChannelError, Context, Filter, GateConfig, Kinematics, Linearization, Observation,
    ProcessModel, Smoother,
};

const N: usize = 9;

/// A position fix: z = r + η.
struct PositionFix {
    sigma_m: f64,
}

impl Channel<N> for PositionFix {
    fn name(&self) -> &str {
        "toy:position-fix"
    }

    fn linearize(
        &self,
        obs: &Observation,
        _ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        out.dim = 3;
        for k in 0..3 {
            out.component[k] = k as u8;
            out.innovation[k] = obs.value[k] - x[POS + k];
            out.h[(k, POS + k)] = 1.0;
            out.r[(k, k)] = self.sigma_m * self.sigma_m;
        }
        Ok(())
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let liftoff = Epoch::from_gregorian_utc_at_midnight(2025, 6, 1);
    let layout = StateLayout::PVA;
    let ctx = Context::new(&layout);

    let model = ProcessModel::new(Kinematics::GaussMarkovAcceleration {
        tau_s: 30.0,
        sigma_mps2: 0.2,
    });
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        1e4, 1e4, 1e4, 100.0, 100.0, 100.0, 0.04, 0.04, 0.04,
    ]));
    let mut filter = Filter::<N>::new(layout, model, liftoff, SVector::zeros(), p0)?;
    filter.record_history(128);
    let fix = filter.add_channel(
        Box::new(PositionFix { sigma_m: 10.0 }),
        GateConfig::default(),
    )?;

    // The real motion: a constant 0.05 m/s² push along X from rest.
    let mut noise = 0x2545_f491_4f6c_dd1d_u64;
    let mut gauss = move || {
        // A tiny xorshift + Box–Muller, so the example needs no RNG crate.
        let mut uniform = || {
            noise ^= noise << 13;
            noise ^= noise >> 7;
            noise ^= noise << 17;
            (noise >> 11) as f64 / (1u64 << 53) as f64
        };
        let (u1, u2) = (uniform().max(1e-300), uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    for k in 1..=100 {
        let t_s = k as f64;
        let truth = Vector3::new(0.5 * 0.05 * t_s * t_s, 0.0, 0.0);
        let mut z: Vec<f64> = (0..3).map(|i| truth[i] + 10.0 * gauss()).collect();
        if k % 25 == 0 {
            z[1] += 500.0; // a gross error
        }
        let epoch = liftoff + Duration::from_seconds(t_s);
        let d = filter.process(fix, &Observation::full(epoch, &z), &ctx);
        if let Err(reason) = &d.outcome {
            println!(
                "t = {t_s:5.1} s  rejected: {reason:?}; ν = {:.1?} m, σ = {:.1?} m",
                &d.innovation.as_slice()[..d.dim],
                &d.sigma.as_slice()[..d.dim]
            );
        }
    }
    let x = filter.state();
    let s = filter.sigma();
    println!(
        "final x = {:.1} ± {:.1} m, vx = {:.2} ± {:.2} m/s, ax = {:.3} ± {:.3} m/s²",
        x[0], s[0], x[3], s[3], x[6], s[6]
    );
    if let Some(stats) = filter.stats(fix) {
        println!(
            "{}: used {}, rejected {}, mean NIS/dof {:.2}",
            filter.channel_name(fix).unwrap_or("?"),
            stats.used,
            stats.rejected,
            stats.mean_nis_per_dof()
        );
    }
    if let Some(history) = filter.take_history() {
        let smoothed = Smoother::new(history).smooth()?;
        let first = &smoothed[1];
        println!(
            "smoothed at t = 1 s: x = {:.1} ± {:.1} m (filtered σ there was larger)",
            first.x[0],
            first.p[(0, 0)].sqrt()
        );
    }
    Ok(())
}
