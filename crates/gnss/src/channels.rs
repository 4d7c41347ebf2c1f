//! GNSS channels for the fusion filter: one per satellite for the
//! pseudorange and one per satellite for the pseudorange-rate (tight
//! coupling, each gated on its own by the filter), and the receiver's own
//! position-velocity solution (loose coupling).
//!
//! The state is the deviation from the nominal in SSK: the vehicle is at
//! r = r_nom + M·x[0..3], v = v_nom + M·x[3..6] with M = SSK → ECEF, so
//! ∂h/∂x_pos = ∂h/∂r_ecef · M (and likewise for velocity). Clock bias,
//! drift, the time offset of each system against GPS and the position bias
//! are the layout's blocks named in [`crate::blocks`], found by name.

use crate::blocks::{offset_name, CLOCK, POSITION_BIAS};
use crate::ephemeris::SatelliteSource;
use crate::model::{predict, Corrections, Prediction, Receiver};
use crate::sat::SatId;
use ascent_fusion::state::{POS, VEL};
use ascent_fusion::{Channel, ChannelError, Context, Linearization, Observation};
use nalgebra::{Matrix3, SVector, Vector3};
use std::sync::Arc;

/// Vehicle ECEF position (m), velocity (m/s) and the SSK → ECEF rotation.
type VehicleEcef = (Vector3<f64>, Vector3<f64>, Matrix3<f64>);

/// The antenna's ECEF position and velocity at `obs.epoch` for state `x`,
/// as GNSS sees it: with the layout's GNSS position bias added (the
/// broadcast errors shift every GNSS-derived position alike).
fn vehicle<const N: usize>(
    ctx: &Context<'_>,
    obs: &Observation,
    x: &SVector<f64, N>,
) -> Result<VehicleEcef, ChannelError> {
    if N < 6 {
        return Err(ChannelError::MissingState("position-velocity"));
    }
    let nominal = ctx.nominal()?;
    let nom = nominal
        .state_at(obs.epoch)
        .map_err(|e| ChannelError::OutsideNominal(e.to_string()))?;
    let m = nominal.ssk().ecef_from_local();
    let mut dr = Vector3::new(x[POS], x[POS + 1], x[POS + 2]);
    if let Some(b) = ctx.layout.block(POSITION_BIAS).filter(|&b| b + 3 <= N) {
        dr += Vector3::new(x[b], x[b + 1], x[b + 2]);
    }
    let dv = Vector3::new(x[VEL], x[VEL + 1], x[VEL + 2]);
    Ok((nom.r_ecef_m + m * dr, nom.v_ecef_mps + m * dv, m))
}

/// Copies row `row`'s position partials onto the GNSS bias columns: the
/// bias enters exactly where the position does.
fn bias_columns<const N: usize>(ctx: &Context<'_>, out: &mut Linearization<N>, row: usize) {
    if let Some(b) = ctx.layout.block(POSITION_BIAS).filter(|&b| b + 3 <= N) {
        for k in 0..3 {
            out.h[(row, b + k)] = out.h[(row, POS + k)];
        }
    }
}

fn sigma_of(obs: &Observation, k: usize, default: f64) -> f64 {
    obs.sigma
        .map(|s| s[k])
        .filter(|s| s.is_finite() && *s > 0.0)
        .unwrap_or(default)
}

/// Common part of the two tight channels: the receiver and the prediction.
struct Tight {
    p: Prediction,
    m: Matrix3<f64>,
    bias: usize,
    offset: Option<usize>,
}

fn tight<const N: usize>(
    source: &dyn SatelliteSource,
    sat: SatId,
    corrections: &Corrections,
    obs: &Observation,
    ctx: &Context<'_>,
    x: &SVector<f64, N>,
) -> Result<Tight, ChannelError> {
    if !obs.has(0) || !obs.value[0].is_finite() {
        return Err(ChannelError::Empty);
    }
    let bias = (ctx.layout.block(CLOCK))
        .filter(|&b| b + 1 < N)
        .ok_or(ChannelError::MissingState("clock"))?;
    let drift = bias + 1;
    let offset = offset_name(sat.system)
        .and_then(|name| ctx.layout.block(name))
        .filter(|&i| i < N);
    let (pos_m, vel_mps, m) = vehicle(ctx, obs, x)?;
    // One satellite: the model reads only its own system's offset.
    let offset_m = offset.map_or(0.0, |i| x[i]);
    let rx = Receiver {
        pos_m,
        vel_mps,
        clock_bias_m: x[bias],
        clock_drift_mps: x[drift],
        glonass_offset_m: offset_m,
        galileo_offset_m: offset_m,
    };
    let p = predict(source, sat, obs.epoch, &rx, corrections)
        .map_err(|_| ChannelError::Degenerate("no valid ephemeris or light time"))?;
    Ok(Tight { p, m, bias, offset })
}

/// One scalar GNSS row: innovation, ECEF partials, clock-state partials, R.
struct ScalarRow {
    innovation: f64,
    d_pos: Vector3<f64>,
    d_vel: Vector3<f64>,
    clock: [(Option<usize>, f64); 2],
    variance: f64,
}

impl ScalarRow {
    /// Writes the row as a one-dimensional linearization: ECEF partials
    /// turned to SSK by `m`, the clock partials, the GNSS bias columns.
    fn write<const N: usize>(
        &self,
        m: &Matrix3<f64>,
        ctx: &Context<'_>,
        out: &mut Linearization<N>,
    ) {
        *out = Linearization::default();
        out.dim = 1;
        out.innovation[0] = self.innovation;
        let hp = self.d_pos.transpose() * m;
        let hv = self.d_vel.transpose() * m;
        for k in 0..3 {
            out.h[(0, POS + k)] = hp[k];
            out.h[(0, VEL + k)] = hv[k];
        }
        for (index, value) in self.clock {
            if let Some(i) = index.filter(|&i| i < N) {
                out.h[(0, i)] = value;
            }
        }
        bias_columns(ctx, out, 0);
        out.r[(0, 0)] = self.variance;
    }
}

/// Pseudorange of one satellite (observation component 0: C1C, m).
pub struct PseudorangeChannel {
    name: String,
    sat: SatId,
    source: Arc<dyn SatelliteSource>,
    corrections: Corrections,
    sigma_m: f64,
}

impl PseudorangeChannel {
    /// A channel named `pr:G05` for `sat`, with 1σ `sigma_m`.
    pub fn new(
        sat: SatId,
        source: Arc<dyn SatelliteSource>,
        corrections: Corrections,
        sigma_m: f64,
    ) -> Self {
        Self {
            name: format!("pr:{sat}"),
            sat,
            source,
            corrections,
            sigma_m,
        }
    }
}

impl<const N: usize> Channel<N> for PseudorangeChannel {
    fn name(&self) -> &str {
        &self.name
    }

    fn linearize(
        &self,
        obs: &Observation,
        ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let t = tight(
            self.source.as_ref(),
            self.sat,
            &self.corrections,
            obs,
            ctx,
            x,
        )?;
        let clock = [(Some(t.bias), t.p.dpr_dbias), (t.offset, t.p.dpr_doffset)];
        let row = ScalarRow {
            innovation: obs.value[0] - t.p.pr_m,
            d_pos: t.p.dpr_dpos,
            d_vel: t.p.dpr_dvel,
            clock,
            variance: sigma_of(obs, 0, self.sigma_m).powi(2),
        };
        row.write(&t.m, ctx, out);
        Ok(())
    }
}

/// Pseudorange-rate of one satellite (component 0: −λ·D1C, m/s).
pub struct PseudorangeRateChannel {
    name: String,
    sat: SatId,
    source: Arc<dyn SatelliteSource>,
    corrections: Corrections,
    sigma_mps: f64,
}

impl PseudorangeRateChannel {
    /// A channel named `prr:G05` for `sat`, with 1σ `sigma_mps`.
    pub fn new(
        sat: SatId,
        source: Arc<dyn SatelliteSource>,
        corrections: Corrections,
        sigma_mps: f64,
    ) -> Self {
        Self {
            name: format!("prr:{sat}"),
            sat,
            source,
            corrections,
            sigma_mps,
        }
    }
}

impl<const N: usize> Channel<N> for PseudorangeRateChannel {
    fn name(&self) -> &str {
        &self.name
    }

    fn linearize(
        &self,
        obs: &Observation,
        ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let t = tight(
            self.source.as_ref(),
            self.sat,
            &self.corrections,
            obs,
            ctx,
            x,
        )?;
        let clock = [
            (Some(t.bias), t.p.dprr_dbias),
            (Some(t.bias + 1), t.p.dprr_ddrift),
        ];
        let row = ScalarRow {
            innovation: obs.value[0] - t.p.prr_mps,
            d_pos: t.p.dprr_dpos,
            d_vel: t.p.dprr_dvel,
            clock,
            variance: sigma_of(obs, 0, self.sigma_mps).powi(2),
        };
        row.write(&t.m, ctx, out);
        Ok(())
    }
}

/// The receiver's position-velocity solution (loose coupling): components
/// 0..3 ECEF position (m), 3..6 ECEF velocity (m/s), any subset present.
pub struct PvtChannel {
    name: String,
    /// Measurement covariance of the six components (ECEF), m² and m²/s².
    covariance: nalgebra::Matrix6<f64>,
}

impl PvtChannel {
    /// A channel with independent 1σ per position and velocity component.
    pub fn new(name: &str, sigma_pos_m: f64, sigma_vel_mps: f64) -> Self {
        let (p, v) = (sigma_pos_m * sigma_pos_m, sigma_vel_mps * sigma_vel_mps);
        let d = nalgebra::Vector6::new(p, p, p, v, v, v);
        Self::with_covariance(name, nalgebra::Matrix6::from_diagonal(&d))
    }

    /// A channel with a full 6×6 covariance (e.g. from the receiver's own
    /// least squares); an observation's `covariance` replaces it, or else
    /// its `sigma` by a diagonal.
    pub fn with_covariance(name: &str, covariance: nalgebra::Matrix6<f64>) -> Self {
        Self {
            name: name.to_string(),
            covariance,
        }
    }
}

impl<const N: usize> Channel<N> for PvtChannel {
    fn name(&self) -> &str {
        &self.name
    }

    fn linearize(
        &self,
        obs: &Observation,
        ctx: &Context<'_>,
        x: &SVector<f64, N>,
        out: &mut Linearization<N>,
    ) -> Result<(), ChannelError> {
        let (r, v, m) = vehicle(ctx, obs, x)?;
        let pred = [r.x, r.y, r.z, v.x, v.y, v.z];
        *out = Linearization::default();
        let mut rows = [0usize; 6];
        for k in (0..6).filter(|&k| obs.has(k) && obs.value[k].is_finite()) {
            let i = out.dim;
            rows[i] = k;
            out.component[i] = k as u8;
            out.innovation[i] = obs.value[k] - pred[k];
            let (col0, axis) = if k < 3 { (POS, k) } else { (VEL, k - 3) };
            for j in 0..3 {
                out.h[(i, col0 + j)] = m[(axis, j)];
            }
            bias_columns(ctx, out, i);
            out.dim += 1;
        }
        if out.dim == 0 {
            return Err(ChannelError::Empty);
        }
        for a in 0..out.dim {
            for b in 0..out.dim {
                let (ka, kb) = (rows[a], rows[b]);
                out.r[(a, b)] = match (&obs.covariance, obs.sigma) {
                    (Some(c), _) => c[(ka, kb)],
                    (None, Some(_)) if a == b => {
                        sigma_of(obs, ka, self.covariance[(ka, ka)].sqrt()).powi(2)
                    }
                    (None, Some(_)) => 0.0,
                    (None, None) => self.covariance[(ka, kb)],
                };
            }
        }
        Ok(())
    }
}
