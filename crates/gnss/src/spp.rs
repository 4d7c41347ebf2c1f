//! Single-point positioning and velocity from C1C pseudoranges and D1C
//! Dopplers of GPS and GLONASS: iterated weighted least squares with
//! elevation-dependent (or uniform) weights, a χ² test of the residuals and exclusion of
//! the worst satellite while it fails.

use crate::ephemeris::SatelliteSource;
use crate::model::{predict_at, wavelength_m, Antenna, Corrections, Prediction, Receiver};
use crate::obs::{ObsEpoch, SatObs};
use crate::sat::{SatId, System};
use hifitime::Epoch;
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};
use thiserror::Error;

/// Settings of the solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SppConfig {
    /// Elevation mask, rad.
    pub elevation_mask_rad: f64,
    /// Pseudorange σ = √(a² + (a / sin E)²) with this a, m (GPS); just a
    /// when `elevation_weighting` is off.
    pub sigma_pr_m: f64,
    /// Pseudorange-rate σ, the same form, m/s.
    pub sigma_prr_mps: f64,
    /// GLONASS σ factor (its ranging and broadcast orbits are noisier).
    pub glonass_factor: f64,
    /// Propagation corrections.
    pub corrections: Corrections,
    /// Most satellites excluded by the χ² test.
    pub max_exclusions: usize,
    /// Weight by elevation (real receivers: multipath and troposphere grow
    /// towards the horizon); off for a receiver whose errors do not depend
    /// on it, as the simulator's.
    pub elevation_weighting: bool,
}

impl Default for SppConfig {
    fn default() -> Self {
        Self {
            elevation_mask_rad: 10f64.to_radians(),
            sigma_pr_m: 0.5,
            sigma_prr_mps: 0.05,
            glonass_factor: 1.5,
            corrections: Corrections::default(),
            max_exclusions: 3,
            elevation_weighting: true,
        }
    }
}

/// Why no solution was found.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SppError {
    /// Fewer usable satellites than unknowns.
    #[error("{have} usable satellites, {need} needed")]
    TooFew {
        /// Satellites available.
        have: usize,
        /// Unknowns.
        need: usize,
    },
    /// The iteration did not converge or the geometry is singular.
    #[error("no convergence: {0}")]
    Diverged(&'static str),
}

/// A position solution.
#[derive(Debug, Clone, PartialEq)]
pub struct PositionSolution {
    /// Time tag (GPST).
    pub epoch: Epoch,
    /// ECEF position, m.
    pub pos_m: Vector3<f64>,
    /// Receiver clock bias, m.
    pub clock_bias_m: f64,
    /// GLONASS − GPS offset, m (when GLONASS was used with GPS).
    pub glonass_offset_m: Option<f64>,
    /// Galileo − GPS offset, m (when Galileo was used with GPS or GLONASS;
    /// without GPS it is taken against GLONASS time).
    pub galileo_offset_m: Option<f64>,
    /// Position covariance, m².
    pub pos_cov_m2: Matrix3<f64>,
    /// Satellites used.
    pub used: Vec<SatId>,
    /// Satellites excluded by the χ² test.
    pub excluded: Vec<SatId>,
    /// χ² of the weighted residuals and its degrees of freedom.
    pub chi2: (f64, usize),
    /// Whether the final χ² passed.
    pub chi2_ok: bool,
}

/// A velocity solution.
#[derive(Debug, Clone, PartialEq)]
pub struct VelocitySolution {
    /// ECEF velocity, m/s.
    pub vel_mps: Vector3<f64>,
    /// Receiver clock drift, m/s.
    pub clock_drift_mps: f64,
    /// Velocity covariance, m²/s².
    pub vel_cov_m2ps2: Matrix3<f64>,
    /// Satellites used.
    pub used: Vec<SatId>,
    /// Satellites excluded by the χ² test.
    pub excluded: Vec<SatId>,
}

/// Upper χ² quantile at probability 0.999 for `dof` degrees of freedom, by
/// the Wilson–Hilferty approximation (Wilson & Hilferty 1931), good to
/// ~1 % for dof ≥ 3: k (1 − 2/(9k) + z √(2/(9k)))³ with z = 3.0902.
pub fn chi2_999(dof: usize) -> f64 {
    let k = dof.max(1) as f64;
    let a = 2.0 / (9.0 * k);
    k * (1.0 - a + 3.090_232 * a.sqrt()).powi(3)
}

/// Solves position, clock and the time offset of every system used
/// besides the reference (GPS, or GLONASS when there is no GPS), whose
/// offset the clock absorbs.
pub fn solve_position(
    src: &dyn SatelliteSource,
    obs: &ObsEpoch,
    cfg: &SppConfig,
    start: Vector3<f64>,
) -> Result<PositionSolution, SppError> {
    let start = Receiver {
        pos_m: start,
        ..Receiver::default()
    };
    solve(src, obs, cfg, &start, false)
}

/// [`solve_position`] from a prior close to the answer (position, clock
/// bias and GLONASS offset, e.g. the previous fix moved on by its
/// velocity): the corrections apply from the first iteration, so a receiver
/// tracking at 1 Hz converges in two iterations instead of four.
pub fn solve_position_near(
    src: &dyn SatelliteSource,
    obs: &ObsEpoch,
    cfg: &SppConfig,
    prior: &Receiver,
) -> Result<PositionSolution, SppError> {
    solve(src, obs, cfg, prior, prior.pos_m.norm() > NEAR_EARTH_M)
}

/// A position this far from the centre is near the Earth's surface or
/// above it, where the atmospheric corrections mean something, m.
const NEAR_EARTH_M: f64 = 6.0e6;

fn solve(
    src: &dyn SatelliteSource,
    obs: &ObsEpoch,
    cfg: &SppConfig,
    start: &Receiver,
    warm: bool,
) -> Result<PositionSolution, SppError> {
    let mut excluded = Vec::new();
    loop {
        let sol = position_once(src, obs, cfg, start, warm, &excluded)?;
        let (chi2, dof) = sol.0.chi2;
        if chi2 <= chi2_999(dof) || dof == 0 || excluded.len() >= cfg.max_exclusions {
            let mut s = sol.0;
            s.chi2_ok = dof > 0 && chi2 <= chi2_999(dof);
            s.excluded = excluded;
            return Ok(s);
        }
        excluded.push(sol.1);
    }
}

fn sigma(cfg: &SppConfig, sat: SatId, el: f64, a: f64) -> f64 {
    let f = if sat.system == System::Glonass {
        cfg.glonass_factor
    } else {
        1.0
    };
    if !cfg.elevation_weighting {
        return f * a;
    }
    let s = el.sin().max(0.1);
    f * (a * a + (a / s).powi(2)).sqrt()
}

/// One least-squares solution without the `skip` satellites: the solution
/// and the satellite with the largest normalised residual.
fn position_once(
    src: &dyn SatelliteSource,
    obs: &ObsEpoch,
    cfg: &SppConfig,
    start: &Receiver,
    warm: bool,
    skip: &[SatId],
) -> Result<(PositionSolution, SatId), SppError> {
    let cands: Vec<&SatObs> = obs
        .sats
        .iter()
        .filter(|o| o.c1c_m.is_some() && !skip.contains(&o.sat))
        .collect();
    let mut rx = Receiver {
        vel_mps: Vector3::zeros(),
        clock_drift_mps: 0.0,
        ..*start
    };
    for iter in 0..15 {
        let near = rx.pos_m.norm() > NEAR_EARTH_M && (iter > 0 || warm);
        let corr = if near {
            cfg.corrections
        } else {
            Corrections::default()
        };
        let rows = rows_pr(src, obs.epoch, &cands, &rx, &corr, cfg, near);
        // The systems of the rows, not of the observations: a GLONASS
        // satellite without an ephemeris (GPS-only navigation file) adds
        // no row and must not add the offset's column.
        let offsets = OffsetColumns::of(&rows);
        let m = 4 + offsets.count();
        if rows.len() < m {
            return Err(SppError::TooFew {
                have: rows.len(),
                need: m,
            });
        }
        let (dx, cov, chi2, worst) =
            wls(&rows, m, &offsets).ok_or(SppError::Diverged("singular geometry"))?;
        rx.pos_m += Vector3::new(dx[0], dx[1], dx[2]);
        rx.clock_bias_m += dx[3];
        let column = |system| offsets.column(system).map(|c| dx[c]);
        rx.glonass_offset_m += column(System::Glonass).unwrap_or(0.0);
        rx.galileo_offset_m += column(System::Galileo).unwrap_or(0.0);
        if near && dx.norm() < 1e-4 {
            let sol = PositionSolution {
                epoch: obs.epoch,
                pos_m: rx.pos_m,
                clock_bias_m: rx.clock_bias_m,
                glonass_offset_m: column(System::Glonass).map(|_| rx.glonass_offset_m),
                galileo_offset_m: column(System::Galileo).map(|_| rx.galileo_offset_m),
                pos_cov_m2: symmetric_block(&cov),
                used: rows.iter().map(|r| r.sat).collect(),
                excluded: Vec::new(),
                chi2: (chi2, rows.len() - m),
                chi2_ok: true,
            };
            return Ok((sol, rows[worst].sat));
        }
    }
    Err(SppError::Diverged("position iteration"))
}

/// One linearised observation: satellite, partials (position or
/// velocity, clock, the system's offset), residual, σ.
struct Row {
    sat: SatId,
    h: [f64; 5],
    residual: f64,
    sigma: f64,
}

/// Which systems have an offset column after the four of position and
/// clock: every system of the rows but the reference, GPS if any row is
/// GPS, else GLONASS, else Galileo, whose offset the clock absorbs.
struct OffsetColumns {
    systems: [Option<System>; 2],
}

impl OffsetColumns {
    /// For velocity rows: no offset column (the offsets are constant).
    const NONE: Self = Self { systems: [None; 2] };

    fn of(rows: &[Row]) -> Self {
        let has = |s: &System| rows.iter().any(|r| r.sat.system == *s);
        let order = [System::Gps, System::Glonass, System::Galileo];
        let mut present = order.iter().filter(|s| has(s)).skip(1);
        Self {
            systems: [present.next().copied(), present.next().copied()],
        }
    }

    fn count(&self) -> usize {
        self.systems.iter().flatten().count()
    }

    /// The column of `system`'s offset, if it has one.
    fn column(&self, system: System) -> Option<usize> {
        (self.systems.iter())
            .position(|s| *s == Some(system))
            .map(|k| 4 + k)
    }
}

fn rows_pr(
    src: &dyn SatelliteSource,
    t: Epoch,
    cands: &[&SatObs],
    rx: &Receiver,
    corr: &Corrections,
    cfg: &SppConfig,
    near: bool,
) -> Vec<Row> {
    let mut rows = Vec::new();
    let Ok(antenna) = Antenna::new(t, rx) else {
        return rows;
    };
    for o in cands {
        let (Some(pr), Ok(p)) = (o.c1c_m, predict_at(src, o.sat, &antenna, corr)) else {
            continue;
        };
        if near && p.elevation_rad < cfg.elevation_mask_rad {
            continue;
        }
        let el = if near {
            p.elevation_rad
        } else {
            std::f64::consts::FRAC_PI_2
        };
        rows.push(Row {
            sat: o.sat,
            h: [
                p.dpr_dpos.x,
                p.dpr_dpos.y,
                p.dpr_dpos.z,
                p.dpr_dbias,
                p.dpr_doffset,
            ],
            residual: pr - p.pr_m,
            sigma: sigma(cfg, o.sat, el, cfg.sigma_pr_m),
        });
    }
    rows
}

/// The leading 3×3 block of a covariance, made exactly symmetric (the
/// inverse of the normal matrix is so only to rounding).
fn symmetric_block(cov: &DMatrix<f64>) -> Matrix3<f64> {
    let b = cov.fixed_view::<3, 3>(0, 0);
    (b + b.transpose()) * 0.5
}

/// Weighted least squares on position, clock and the `offsets` columns
/// (`m` in all): correction, covariance, χ² and the index of the largest
/// normalised residual after the update.
fn wls(
    rows: &[Row],
    m: usize,
    offsets: &OffsetColumns,
) -> Option<(DVector<f64>, DMatrix<f64>, f64, usize)> {
    let n = rows.len();
    let mut h = DMatrix::zeros(n, m);
    let mut z = DVector::zeros(n);
    for (i, r) in rows.iter().enumerate() {
        let w = 1.0 / r.sigma;
        for j in 0..4 {
            h[(i, j)] = r.h[j] * w;
        }
        // The reference system's offset stays where it is: the clock
        // absorbs it.
        if let Some(c) = offsets.column(r.sat.system).filter(|&c| c < m) {
            h[(i, c)] = r.h[4] * w;
        }
        z[i] = r.residual * w;
    }
    let normal = h.transpose() * &h;
    let cov = normal.clone().cholesky()?.inverse();
    let dx = &cov * (h.transpose() * &z);
    let post = &z - &h * &dx;
    let chi2 = post.norm_squared();
    let worst = post.iamax();
    Some((dx, cov, chi2, worst))
}

/// Solves velocity and clock drift from D1C at a known position.
pub fn solve_velocity(
    src: &dyn SatelliteSource,
    obs: &ObsEpoch,
    cfg: &SppConfig,
    pos: &PositionSolution,
) -> Result<VelocitySolution, SppError> {
    let mut excluded: Vec<SatId> = Vec::new();
    loop {
        let rx = Receiver {
            pos_m: pos.pos_m,
            clock_bias_m: pos.clock_bias_m,
            glonass_offset_m: pos.glonass_offset_m.unwrap_or(0.0),
            galileo_offset_m: pos.galileo_offset_m.unwrap_or(0.0),
            ..Receiver::default()
        };
        let rows = rows_prr(src, obs, cfg, &rx, pos, &excluded);
        if rows.len() < 4 {
            return Err(SppError::TooFew {
                have: rows.len(),
                need: 4,
            });
        }
        // The model is linear in v and d: one step from zero is the solution.
        let (dx, cov, chi2, worst) =
            wls(&rows, 4, &OffsetColumns::NONE).ok_or(SppError::Diverged("singular geometry"))?;
        let dof = rows.len() - 4;
        if chi2 <= chi2_999(dof) || dof == 0 || excluded.len() >= cfg.max_exclusions {
            return Ok(VelocitySolution {
                vel_mps: Vector3::new(dx[0], dx[1], dx[2]),
                clock_drift_mps: dx[3],
                vel_cov_m2ps2: symmetric_block(&cov),
                used: rows.iter().map(|r| r.sat).collect(),
                excluded,
            });
        }
        excluded.push(rows[worst].sat);
    }
}

fn rows_prr(
    src: &dyn SatelliteSource,
    obs: &ObsEpoch,
    cfg: &SppConfig,
    rx: &Receiver,
    pos: &PositionSolution,
    skip: &[SatId],
) -> Vec<Row> {
    let mut rows = Vec::new();
    let Ok(antenna) = Antenna::new(obs.epoch, rx) else {
        return rows;
    };
    for o in obs
        .sats
        .iter()
        .filter(|o| pos.used.contains(&o.sat) && !skip.contains(&o.sat))
    {
        let Some(d_hz) = o.d1c_hz else { continue };
        let Some(lambda) = wavelength_m(o.sat, src.glonass_channel(o.sat)) else {
            continue;
        };
        let Ok(p): Result<Prediction, _> = predict_at(src, o.sat, &antenna, &cfg.corrections)
        else {
            continue;
        };
        rows.push(Row {
            sat: o.sat,
            h: [
                p.dprr_dvel.x,
                p.dprr_dvel.y,
                p.dprr_dvel.z,
                p.dprr_ddrift,
                0.0,
            ],
            residual: -lambda * d_hz - p.prr_mps,
            sigma: sigma(cfg, o.sat, p.elevation_rad, cfg.sigma_prr_mps),
        });
    }
    rows
}
