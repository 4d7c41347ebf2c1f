//! Turning the filter's state into report rows: the NSSK deviation with
//! its σ, the ECEF trajectory, NEES against the truth, and the cutoff
//! state with the first orbit.

use crate::records::{
    ClockEstimate, CutoffState, CutoffSummary, DeviationRow, OrbitSummary, TrajectoryRow,
};
use crate::TrackError;
use ascent_core::earth::WGS84;
use ascent_core::nominal::{Nominal, OutsideNominal};
use ascent_fusion::Filter;
use ascent_gnss::{blocks, System};
use ascent_orbit::{orbit_sigma, FirstOrbit};
use hifitime::{Duration, Epoch};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

fn epoch_of(nominal: &Nominal, t_s: f64) -> Epoch {
    nominal.liftoff() + Duration::from_seconds(t_s)
}

/// The position-velocity block of the deviation and its covariance (SSK).
fn pos_vel<const N: usize>(filter: &Filter<N>) -> (Vector6<f64>, Matrix6<f64>) {
    let x = filter.state().fixed_rows::<6>(0).into_owned();
    let p = filter.covariance().fixed_view::<6, 6>(0, 0).into_owned();
    (x, p)
}

/// 6×6 block-diagonal rotation [[M, 0], [0, M]].
fn block_diag(m: &Matrix3<f64>) -> Matrix6<f64> {
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(m);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(m);
    j
}

/// True deviation (truth − nominal) in SSK at `t_s`.
pub fn true_deviation_ssk(
    nominal: &Nominal,
    truth: &Nominal,
    t_s: f64,
) -> Result<Vector6<f64>, OutsideNominal> {
    let (n, t) = (nominal.state_at_s(t_s)?, truth.state_at_s(t_s)?);
    let ssk = nominal.ssk();
    let dr = ssk.vector_from_ecef(&(t.r_ecef_m - n.r_ecef_m));
    let dv = ssk.vector_from_ecef(&(t.v_ecef_mps - n.v_ecef_mps));
    Ok(Vector6::new(dr.x, dr.y, dr.z, dv.x, dv.y, dv.z))
}

/// The deviation report at `t_s` (the filter must be at that epoch).
pub fn deviation_row<const N: usize>(
    filter: &Filter<N>,
    nominal: &Nominal,
    truth: Option<&Nominal>,
    t_s: f64,
) -> Result<DeviationRow, OutsideNominal> {
    let (x, p) = pos_vel(filter);
    deviation_row_of(&x, &p, nominal, truth, t_s)
}

/// The deviation report at `t_s` of an SSK position-velocity deviation
/// `x` with covariance `p` (a filtered or a smoothed estimate).
pub fn deviation_row_of(
    x: &Vector6<f64>,
    p: &Matrix6<f64>,
    nominal: &Nominal,
    truth: Option<&Nominal>,
    t_s: f64,
) -> Result<DeviationRow, OutsideNominal> {
    let epoch = epoch_of(nominal, t_s);
    let nssk = nominal.nssk();
    let j = nssk.jacobian_from_ssk(epoch);
    let d = j * x;
    let s = (j * p * j.transpose())
        .diagonal()
        .map(|v| v.max(0.0).sqrt());
    // A truth that does not cover the report time leaves its columns empty.
    let truth_ssk = truth.and_then(|t| true_deviation_ssk(nominal, t, t_s).ok());
    let truth_nssk = truth_ssk.map(|t| j * t);
    let nees = truth_ssk.and_then(|t| {
        let e = x - t;
        Some(e.dot(&p.cholesky()?.solve(&e)))
    });
    Ok(DeviationRow {
        t_s,
        dx_m: d[0],
        dy_m: d[1],
        dz_m: d[2],
        sx_m: s[0],
        sy_m: s[1],
        sz_m: s[2],
        dvx_mps: d[3],
        dvy_mps: d[4],
        dvz_mps: d[5],
        svx_mps: s[3],
        svy_mps: s[4],
        svz_mps: s[5],
        true_dx_m: truth_nssk.map(|t| t[0]),
        true_dy_m: truth_nssk.map(|t| t[1]),
        true_dz_m: truth_nssk.map(|t| t[2]),
        true_dvx_mps: truth_nssk.map(|t| t[3]),
        true_dvy_mps: truth_nssk.map(|t| t[4]),
        true_dvz_mps: truth_nssk.map(|t| t[5]),
        nees,
        bound_sigma: None,
    })
}

/// ECEF position (m), velocity (m/s) and their 6×6 covariance.
type EcefEstimate = (Vector3<f64>, Vector3<f64>, Matrix6<f64>);

/// The ECEF estimate (nominal + deviation) and its covariance.
pub(crate) fn ecef_estimate<const N: usize>(
    filter: &Filter<N>,
    nominal: &Nominal,
    t_s: f64,
) -> Result<EcefEstimate, OutsideNominal> {
    let (x, p) = pos_vel(filter);
    ecef_of(nominal, t_s, &x, &p)
}

/// The ECEF estimate of the SSK deviation `x` with covariance `p`.
fn ecef_of(
    nominal: &Nominal,
    t_s: f64,
    x: &Vector6<f64>,
    p: &Matrix6<f64>,
) -> Result<EcefEstimate, OutsideNominal> {
    let n = nominal.state_at_s(t_s)?;
    let m = nominal.ssk().ecef_from_local();
    let j = block_diag(&m);
    let r = n.r_ecef_m + m * x.fixed_rows::<3>(0);
    let v = n.v_ecef_mps + m * x.fixed_rows::<3>(3);
    Ok((r, v, j * p * j.transpose()))
}

fn trace_sigma(p: &Matrix6<f64>, first: usize) -> f64 {
    (p[(first, first)] + p[(first + 1, first + 1)] + p[(first + 2, first + 2)])
        .max(0.0)
        .sqrt()
}

/// The trajectory row after a measurement epoch `t_s`.
pub fn trajectory_row<const N: usize>(
    filter: &Filter<N>,
    nominal: &Nominal,
    t_s: f64,
) -> TrajectoryRow {
    RowSnapshot::of(filter, nominal, t_s).row()
}

/// What a trajectory row is made of, taken from the filter after an
/// update: the row itself (a nominal lookup and the rotation of the
/// covariance) is made from it later, and only for the update that
/// ends its epoch, the one a trajectory keeps (tight mode has some 30
/// measurements an epoch).
#[derive(Debug, Clone)]
pub(crate) struct RowSnapshot<'a> {
    t_s: f64,
    nominal: &'a Nominal,
    x: Vector6<f64>,
    p: Matrix6<f64>,
    p_manoeuvre: f64,
    p_quiet: f64,
    clock: Option<ClockEstimate>,
}

impl<'a> RowSnapshot<'a> {
    /// The filter's estimate now, at `t_s` on `nominal`.
    pub(crate) fn of<const N: usize>(filter: &Filter<N>, nominal: &'a Nominal, t_s: f64) -> Self {
        let (x, p) = pos_vel(filter);
        Self {
            t_s,
            nominal,
            x,
            p,
            p_manoeuvre: filter
                .model_probabilities()
                .map_or(0.0, |mu| mu[1..].iter().sum()),
            p_quiet: filter.quiet_chain_probability().unwrap_or(0.0),
            clock: clock_estimate(filter),
        }
    }

    /// Its time, s from lift-off.
    pub(crate) fn t_s(&self) -> f64 {
        self.t_s
    }

    /// The row.
    pub(crate) fn row(&self) -> TrajectoryRow {
        let (r, v, p) = ecef_of(self.nominal, self.t_s, &self.x, &self.p).unwrap_or((
            Vector3::repeat(f64::NAN),
            Vector3::repeat(f64::NAN),
            Matrix6::zeros(),
        ));
        TrajectoryRow {
            t_s: self.t_s,
            x_m: r.x,
            y_m: r.y,
            z_m: r.z,
            vx_mps: v.x,
            vy_mps: v.y,
            vz_mps: v.z,
            sigma_pos_m: trace_sigma(&p, 0),
            sigma_vel_mps: trace_sigma(&p, 3),
            p_manoeuvre: self.p_manoeuvre,
            p_quiet: self.p_quiet,
            covariance_ecef: std::array::from_fn(|i| std::array::from_fn(|j| p[(i, j)])),
            clock: self.clock,
        }
    }
}

/// The clock states of the filter, if its layout has them.
fn clock_estimate<const N: usize>(filter: &Filter<N>) -> Option<ClockEstimate> {
    let (x, p) = (filter.state(), filter.covariance());
    let layout = filter.layout();
    let at = |i: Option<usize>| {
        i.filter(|&i| i < N)
            .map(|i| (x[i], p[(i, i)].max(0.0).sqrt()))
    };
    let clock = layout.block(blocks::CLOCK);
    let offset = |system| at(blocks::offset_name(system).and_then(|n| layout.block(n)));
    Some(ClockEstimate {
        bias_m: at(clock)?,
        drift_mps: at(clock.map(|i| i + 1))?,
        glonass_offset_m: offset(System::Glonass),
        galileo_offset_m: offset(System::Galileo),
    })
}

/// The state at the orbit epoch `t_s`: accuracy against the truth, and the
/// first orbit with its σ and its reference.
pub fn cutoff_and_orbit<const N: usize>(
    filter: &Filter<N>,
    nominal: &Nominal,
    truth: Option<&Nominal>,
    reference_orbit: Option<FirstOrbit>,
    t_s: f64,
) -> Result<(CutoffSummary, Option<OrbitSummary>), TrackError> {
    let (r, v, p) = ecef_estimate(filter, nominal, t_s)?;
    let true_state = truth.and_then(|t| t.state_at_s(t_s).ok());
    let cutoff = CutoffSummary {
        t_s,
        position_error_m: true_state.map(|s| (r - s.r_ecef_m).norm()),
        velocity_error_mps: true_state.map(|s| (v - s.v_ecef_mps).norm()),
        position_sigma_m: trace_sigma(&p, 0),
        velocity_sigma_mps: trace_sigma(&p, 3),
        position_bound_m: None,
        velocity_bound_mps: None,
        state: Some(CutoffState {
            epoch_tai_s: (nominal.liftoff() + Duration::from_seconds(t_s)).to_tai_seconds(),
            r_ecef_m: r.into(),
            v_ecef_mps: v.into(),
            covariance: std::array::from_fn(|i| std::array::from_fn(|j| p[(i, j)])),
        }),
    };
    let orbit = match (
        FirstOrbit::from_ecef(&r, &v, &WGS84),
        orbit_sigma(&r, &v, &p, &WGS84),
    ) {
        (Ok(estimated), Ok(sigma)) => {
            let reference = match true_state {
                Some(s) => FirstOrbit::from_ecef(&s.r_ecef_m, &s.v_ecef_mps, &WGS84).ok(),
                None => reference_orbit,
            };
            Some(OrbitSummary {
                estimated,
                reference,
                error: reference.map(|rf| estimated.minus(&rf)),
                sigma,
            })
        }
        _ => None,
    };
    Ok((cutoff, orbit))
}
