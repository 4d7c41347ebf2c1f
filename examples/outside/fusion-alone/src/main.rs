//! The fusion filter alone, for something that is not a launch: an
//! aircraft flying a level turn, tracked by one radar that measures range,
//! azimuth and elevation in its own east-north-up frame. The state is the
//! absolute position and velocity (no nominal trajectory); the channel is
//! written here. 100 Monte Carlo runs check the filter's NEES against its
//! χ² band.
//!
//! `cargo run -p fusion-alone`

use ascent_fusion::consistency::{mean_chi2_band, nees};
use ascent_fusion::hifitime::{Duration, Epoch};
use ascent_fusion::nalgebra::{SMatrix, SVector, Vector3};
use ascent_fusion::{
    Channel, ChannelError, Context, Filter, GateConfig, Kinematics, Linearization, Observation,
    ProcessModel, StateLayout,
};

const N: usize = 6;
const RANGE_SIGMA_M: f64 = 30.0;
const ANGLE_SIGMA_RAD: f64 = 1.0e-3;

/// Range, azimuth (from north towards east) and elevation of an ENU
/// position seen from the origin.
fn rae(r: &Vector3<f64>) -> [f64; 3] {
    let horizontal = r.x.hypot(r.y);
    [r.norm(), r.x.atan2(r.y), r.z.atan2(horizontal)]
}

/// The radar at the ENU origin.
struct Radar;

impl Channel<N> for Radar {
    fn name(&self) -> &str {
        "radar:enu"
    }

    fn linearize(
        &self,
        obs: &Observation,
        _: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let r = Vector3::new(x[0], x[1], x[2]);
        let (rho, h2) = (r.norm(), r.x * r.x + r.y * r.y);
        if rho < 1.0 || h2 < 1.0 {
            return Err(ChannelError::Degenerate("target over the radar"));
        }
        let h = h2.sqrt();
        let predicted = rae(&r);
        // ∂(range, az, el)/∂(e, n, u).
        let rows = [
            [r.x / rho, r.y / rho, r.z / rho],
            [r.y / h2, -r.x / h2, 0.0],
            [
                -r.x * r.z / (rho * rho * h),
                -r.y * r.z / (rho * rho * h),
                h / (rho * rho),
            ],
        ];
        let sigma = [RANGE_SIGMA_M, ANGLE_SIGMA_RAD, ANGLE_SIGMA_RAD];
        out.dim = 3;
        for k in 0..3 {
            out.component[k] = k as u8;
            let mut nu = obs.value[k] - predicted[k];
            if k == 1 {
                nu = (nu + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                    - std::f64::consts::PI;
            }
            out.innovation[k] = nu;
            for (j, partial) in rows[k].iter().enumerate() {
                out.h[(k, j)] = *partial;
            }
            out.r[(k, k)] = sigma[k] * sigma[k];
        }
        Ok(())
    }
}

/// A 1-σ Gaussian from a xorshift generator (no RNG crate needed).
struct Gauss(u64);

impl Gauss {
    fn next(&mut self) -> f64 {
        let mut uniform = || {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        };
        let (u1, u2) = (uniform().max(1e-300), uniform());
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// The aircraft: 20 km east, 30 km north, 8 km up, 220 m/s, turning at
/// 1.5 °/s (a centripetal 5.8 m/s²: what the white-acceleration noise
/// must cover).
fn truth(t_s: f64) -> SVector<f64, N> {
    let (speed, omega) = (220.0, 1.5_f64.to_radians());
    let (s, c) = (omega * t_s).sin_cos();
    let radius = speed / omega;
    SVector::from_column_slice(&[
        20e3 + radius * s,
        30e3 + radius * (1.0 - c),
        8e3,
        speed * c,
        speed * s,
        0.0,
    ])
}

/// One run of 120 s at 1 Hz; the NEES at the end.
fn run(seed: u64) -> Result<f64, Box<dyn std::error::Error>> {
    let t0 = Epoch::from_gregorian_utc_at_midnight(2026, 1, 1);
    let layout = StateLayout::PV;
    let ctx = Context::new(&layout);
    // A turn at a 5.8 m/s² centripetal acceleration: white acceleration
    // of q = a²·T for a 1-s step.
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 40.0 });
    let mut gauss = Gauss(0x9e37_79b9_7f4a_7c15 ^ seed.wrapping_mul(0x2545_f491));
    let p0 = SMatrix::<f64, N, N>::from_diagonal(&SVector::from_column_slice(&[
        500.0f64.powi(2),
        500.0f64.powi(2),
        500.0f64.powi(2),
        30.0f64.powi(2),
        30.0f64.powi(2),
        30.0f64.powi(2),
    ]));
    let mut x0 = truth(0.0);
    for k in 0..N {
        x0[k] += p0[(k, k)].sqrt() * gauss.next();
    }
    let mut filter = Filter::<N>::new(layout, model, t0, x0, p0)?;
    let radar = filter.add_channel(Box::new(Radar), GateConfig::default())?;
    for k in 1..=120 {
        let t_s = f64::from(k);
        let x = truth(t_s);
        let [rho, az, el] = rae(&Vector3::new(x[0], x[1], x[2]));
        let z = [
            rho + RANGE_SIGMA_M * gauss.next(),
            az + ANGLE_SIGMA_RAD * gauss.next(),
            el + ANGLE_SIGMA_RAD * gauss.next(),
        ];
        let obs = Observation::full(t0 + Duration::from_seconds(t_s), &z);
        filter.process(radar, &obs, &ctx);
    }
    nees(&truth(120.0), filter.state(), filter.covariance())
        .ok_or_else(|| "covariance not positive definite".into())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    const RUNS: usize = 100;
    let mut sum = 0.0;
    for seed in 0..RUNS as u64 {
        sum += run(seed)?;
    }
    let mean = sum / RUNS as f64;
    let (lo, hi) = mean_chi2_band(RUNS, N, 0.95);
    println!("aircraft in a 1.5 °/s turn, radar range/az/el, 6-state absolute filter:");
    println!(
        "mean NEES over {RUNS} runs {mean:.2} (95 % band {lo:.2}..{hi:.2}; below: conservative)"
    );
    // White acceleration over a deterministic turn is conservative by design.
    assert!(mean < hi, "overconfident: NEES {mean}");
    Ok(())
}
