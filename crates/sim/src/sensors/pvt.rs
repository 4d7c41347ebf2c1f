//! The receiver's own position-velocity solution: single-point positioning
//! from its (simulated) pseudoranges and Dopplers with the broadcast
//! ephemeris, as a real receiver computes it, and the simulated
//! receiver's solutions over a flight ([`Observed::with_fixes`]).

use super::gnss::{Constellation, GnssSimConfig, Observed};
use super::{sort_by_epoch, SIM_ORIGIN};
use ascent_core::earth::SPEED_OF_LIGHT_MPS as C;
use ascent_core::nominal::Nominal;
use ascent_gnss::model::Receiver;
use ascent_gnss::obs::ObsEpoch;
use ascent_gnss::spp::{solve_position, solve_position_near, solve_velocity, SppConfig};
use ascent_gnss::{SatId, SatelliteSource};
use ascent_track::{FixCovariance, GnssMeasurement, Measurement, Payload};
use hifitime::{Duration, Epoch};
use nalgebra::{Matrix3, Vector3};

/// One receiver solution.
#[derive(Debug, Clone, PartialEq)]
pub struct ReceiverSolution {
    /// The instant the solution is for (GPST): the time tag minus the
    /// solved clock bias, as receivers report their fix time.
    pub epoch: Epoch,
    /// ECEF position, m.
    pub r_ecef_m: Vector3<f64>,
    /// ECEF velocity, m/s.
    pub v_ecef_mps: Vector3<f64>,
    /// RMS of the position σ over the three axes, m (from the solution's
    /// covariance).
    pub sigma_pos_m: f64,
    /// RMS of the velocity σ over the three axes, m/s.
    pub sigma_vel_mps: f64,
    /// ECEF position covariance, m² (the solution's, from its weights).
    pub pos_cov_m2: Matrix3<f64>,
    /// ECEF velocity covariance, m²/s².
    pub vel_cov_m2ps2: Matrix3<f64>,
    /// Solved receiver clock bias, m.
    pub clock_bias_m: f64,
    /// Solved GLONASS − GPS offset, m, when both systems were used.
    pub glonass_offset_m: Option<f64>,
    /// Solved Galileo − GPS offset, m, when Galileo was used with another.
    pub galileo_offset_m: Option<f64>,
    /// Satellites the position solution used (after χ² exclusions).
    pub used: Vec<SatId>,
}

impl ReceiverSolution {
    /// This fix moved on to the tag `t` (GPST) by its velocity: the prior of
    /// the next epoch's solution.
    pub fn prior_at(&self, t: Epoch) -> Receiver {
        let dt_s = ascent_core::time::seconds_between(self.epoch, t);
        Receiver {
            pos_m: self.r_ecef_m + self.v_ecef_mps * dt_s,
            vel_mps: self.v_ecef_mps,
            clock_bias_m: self.clock_bias_m,
            clock_drift_mps: 0.0,
            glonass_offset_m: self.glonass_offset_m.unwrap_or(0.0),
            galileo_offset_m: self.galileo_offset_m.unwrap_or(0.0),
        }
    }
}

/// Solves position, clock, velocity and drift of one epoch of observations
/// with `broadcast` (the receiver's ephemeris), from `prior` (e.g. the
/// previous fix moved on, [`ReceiverSolution::prior_at`]) or, without one,
/// from the Earth's centre. `None` when either solution fails (too few
/// satellites, divergence).
pub fn receiver_solution(
    broadcast: &dyn SatelliteSource,
    obs: &ObsEpoch,
    spp: &SppConfig,
    prior: Option<&Receiver>,
) -> Option<ReceiverSolution> {
    let pos = match prior {
        Some(p) => solve_position_near(broadcast, obs, spp, p),
        None => solve_position(broadcast, obs, spp, Vector3::zeros()),
    }
    .ok()?;
    let vel = solve_velocity(broadcast, obs, spp, &pos).ok()?;
    let rms = |trace: f64| (trace.max(0.0) / 3.0).sqrt();
    Some(ReceiverSolution {
        epoch: obs.epoch - Duration::from_seconds(pos.clock_bias_m / C),
        r_ecef_m: pos.pos_m,
        v_ecef_mps: vel.vel_mps,
        sigma_pos_m: rms(pos.pos_cov_m2.trace()),
        sigma_vel_mps: rms(vel.vel_cov_m2ps2.trace()),
        pos_cov_m2: pos.pos_cov_m2,
        vel_cov_m2ps2: vel.vel_cov_m2ps2,
        clock_bias_m: pos.clock_bias_m,
        glonass_offset_m: pos.glonass_offset_m,
        galileo_offset_m: pos.galileo_offset_m,
        used: pos.used,
    })
}

impl Observed {
    /// Every measurement with the receiver's solutions (from `sky.receiver`,
    /// each from the previous one moved on), time-ordered by tag: what
    /// [`super::simulate_gnss`] returns.
    pub fn with_fixes(
        self,
        truth: &Nominal,
        sky: &Constellation,
        cfg: &GnssSimConfig,
    ) -> Vec<Measurement> {
        let spp = cfg.spp(sky.broadcast);
        let mut last_fix: Option<ReceiverSolution> = None;
        let mut fixes = Vec::new();
        for e in &self.fix_epochs {
            let prior = last_fix.as_ref().map(|f| f.prior_at(e.obs.epoch));
            let fix = receiver_solution(sky.receiver, &e.obs, &spp, prior.as_ref());
            // A fix for an instant before the truth starts (the clock bias
            // moves it back) describes no part of the flight: dropped.
            if let Some(fix) = fix.filter(|f| truth.state_at(f.epoch).is_ok()) {
                let fault = fix.used.iter().any(|s| e.gross_sats.contains(s));
                fixes.push((e.at, fix_measurement(&fix, fault)));
                last_fix = Some(fix);
            }
        }
        let mut out = Vec::with_capacity(self.measurements.len() + fixes.len());
        let mut fixes = fixes.into_iter().peekable();
        for (i, m) in self.measurements.into_iter().enumerate() {
            while let Some((_, fix)) = fixes.next_if(|(at, _)| *at == i) {
                out.push(fix);
            }
            out.push(m);
        }
        out.extend(fixes.map(|(_, fix)| fix));
        // Stable: a solution keeps its place after its epoch's observations.
        sort_by_epoch(&mut out);
        out
    }
}

/// The receiver's solution as a measurement; `fault` when it used a
/// satellite given a gross error.
fn fix_measurement(fix: &ReceiverSolution, fault: bool) -> Measurement {
    Measurement {
        epoch: fix.epoch,
        payload: Payload::Gnss(GnssMeasurement::Pvt {
            r_ecef_m: fix.r_ecef_m,
            v_ecef_mps: fix.v_ecef_mps,
            sigma_pos_m: Some(fix.sigma_pos_m),
            sigma_vel_mps: Some(fix.sigma_vel_mps),
            covariance: Some(Box::new(FixCovariance {
                pos_m2: fix.pos_cov_m2,
                vel_m2ps2: fix.vel_cov_m2ps2,
            })),
        }),
        origin: SIM_ORIGIN.to_string(),
        fault: Some(fault),
    }
}
