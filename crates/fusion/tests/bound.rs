//! The posterior Cramér–Rao bound step against the information recursion
//! written out by hand.
#![allow(clippy::unwrap_used, clippy::expect_used)]

use crate::common::{at, liftoff};
use ascent_fusion::state::StateLayout;
use ascent_fusion::{
    Channel, ChannelError, Context, Filter, GateConfig, Kinematics, Linearization, Observation,
    ProcessModel,
};
use nalgebra::{DMatrix, SMatrix, SVector, Vector3};

/// Range from a fixed point to an absolute position: nonlinear, so H
/// depends on where it is taken.
struct Range {
    from_m: Vector3<f64>,
    sigma_m: f64,
}

impl Range {
    fn h_at(&self, r_m: &Vector3<f64>) -> SMatrix<f64, 1, 6> {
        let u = (r_m - self.from_m).normalize();
        SMatrix::<f64, 1, 6>::from_row_slice(&[u[0], u[1], u[2], 0.0, 0.0, 0.0])
    }
}

impl Channel<6> for Range {
    fn name(&self) -> &str {
        "range"
    }
    fn linearize(
        &self,
        obs: &Observation,
        _: &Context<'_>,
        x: &SVector<f64, 6>,
        out: &mut Linearization<6>,
    ) -> Result<(), ChannelError> {
        let r = Vector3::new(x[0], x[1], x[2]);
        out.dim = 1;
        out.innovation[0] = obs.value[0] - (r - self.from_m).norm();
        out.h.set_row(0, &self.h_at(&r).row(0));
        out.r[(0, 0)] = self.sigma_m * self.sigma_m;
        Ok(())
    }
}

/// White-acceleration Φ and Q over `dt` (paper eq. 5, per axis
/// [[1, dt], [0, 1]] and q·[[dt³/3, dt²/2], [dt²/2, dt]]).
fn phi_q(q: f64, dt: f64) -> (DMatrix<f64>, DMatrix<f64>) {
    let mut phi = DMatrix::<f64>::identity(6, 6);
    let mut qm = DMatrix::<f64>::zeros(6, 6);
    for k in 0..3 {
        phi[(k, k + 3)] = dt;
        qm[(k, k)] = q * dt.powi(3) / 3.0;
        qm[(k, k + 3)] = q * dt * dt / 2.0;
        qm[(k + 3, k)] = q * dt * dt / 2.0;
        qm[(k + 3, k + 3)] = q * dt;
    }
    (phi, qm)
}

/// Two stations ranging a target on a straight line: the bound after 40
/// measurements equals J⁻¹ from J' = (Φ J⁻¹ Φᵀ + Q)⁻¹ + Hᵀ R⁻¹ H with H at
/// the truth, whatever the measured values (no gate) and wherever the
/// filter's own estimate started.
#[test]
fn bound_follows_the_information_recursion_at_the_truth() {
    let layout = StateLayout::PV;
    let ctx = Context::new(&layout);
    let q = 0.05;
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: q });
    let p0 = SMatrix::<f64, 6, 6>::from_diagonal(&SVector::from_column_slice(&[
        400.0, 400.0, 400.0, 4.0, 4.0, 4.0,
    ]));
    // The estimate starts 3 km off the truth: H there would differ.
    let x0 = SVector::<f64, 6>::from_column_slice(&[3000.0, -2000.0, 500.0, 0.0, 0.0, 0.0]);
    let mut filter = Filter::<6>::new(layout, model, liftoff(), x0, p0).unwrap();
    let stations = [
        Range {
            from_m: Vector3::new(-5000.0, 0.0, 0.0),
            sigma_m: 3.0,
        },
        Range {
            from_m: Vector3::new(2000.0, 8000.0, -1000.0),
            sigma_m: 5.0,
        },
    ];
    let ids: Vec<_> = stations
        .iter()
        .map(|s| {
            let channel = Range {
                from_m: s.from_m,
                sigma_m: s.sigma_m,
            };
            filter
                .add_channel(Box::new(channel), GateConfig::default())
                .unwrap()
        })
        .collect();
    let (r0, v) = (
        Vector3::new(100.0, 200.0, 50.0),
        Vector3::new(30.0, -10.0, 5.0),
    );
    let truth = |t: f64| {
        let r = r0 + v * t;
        SVector::<f64, 6>::from_column_slice(&[r[0], r[1], r[2], v[0], v[1], v[2]])
    };
    let mut j = DMatrix::from_column_slice(6, 6, p0.as_slice())
        .try_inverse()
        .unwrap();
    let dt = 0.5;
    for k in 1..=40 {
        let t = k as f64 * dt;
        let s = &stations[k % 2];
        // A value no gate would pass: the bound does not look at it.
        let obs = Observation::full(at(liftoff(), t), &[1e9]);
        let x_true = truth(t);
        filter
            .bound_update(ids[k % 2], &obs, &ctx, None, &x_true)
            .unwrap();
        assert_eq!(filter.state(), &x_true);
        let (phi, qm) = phi_q(q, dt);
        let prior = &phi * j.clone().try_inverse().unwrap() * phi.transpose() + qm;
        let h = s.h_at(&Vector3::new(x_true[0], x_true[1], x_true[2]));
        let h = DMatrix::from_row_slice(1, 6, h.as_slice());
        j = prior.try_inverse().unwrap() + h.transpose() * &h / (s.sigma_m * s.sigma_m);
    }
    let bound = j.try_inverse().unwrap();
    let p = filter.covariance();
    for r in 0..6 {
        for c in 0..6 {
            let scale = (bound[(r, r)] * bound[(c, c)]).sqrt();
            assert!(
                (p[(r, c)] - bound[(r, c)]).abs() < 1e-9 * scale,
                "P[{r},{c}] = {} against J⁻¹ = {}",
                p[(r, c)],
                bound[(r, c)]
            );
        }
    }
}

/// An unknown channel, and an observation before the filter's epoch, are
/// refused without touching the bound.
#[test]
fn bound_refuses_what_it_cannot_use() {
    let layout = StateLayout::PV;
    let ctx = Context::new(&layout);
    let model = ProcessModel::new(Kinematics::WhiteAcceleration { q_m2ps3: 0.1 });
    let p0 = SMatrix::<f64, 6, 6>::identity();
    let mut filter =
        Filter::<6>::new(layout, model, at(liftoff(), 10.0), SVector::zeros(), p0).unwrap();
    let x = SVector::<f64, 6>::zeros();
    let early = Observation::full(liftoff(), &[1.0]);
    let unknown = ascent_fusion::ChannelId(3);
    assert!(filter
        .bound_update(unknown, &early, &ctx, None, &x)
        .is_err());
    let id = filter
        .add_channel(
            Box::new(Range {
                from_m: Vector3::new(1.0, 0.0, 0.0),
                sigma_m: 1.0,
            }),
            GateConfig::default(),
        )
        .unwrap();
    let reason = filter.bound_update(id, &early, &ctx, None, &x).unwrap_err();
    assert_eq!(reason.code(), "time_reversed");
    assert_eq!(filter.covariance(), &p0);
}
