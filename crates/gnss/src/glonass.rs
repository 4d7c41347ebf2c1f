//! GLONASS broadcast ephemeris and its propagation by the ICD's method
//! (GLONASS ICD edition 5.1, 2008, appendix A.3.1.2): fourth-order
//! Runge–Kutta integration in PZ-90.11 of the central field with J2⁰, the
//! Earth-rotation terms, and the broadcast luni-solar accelerations held
//! constant; valid within ±15 min of tb.

use crate::error::{ErrorKind, GnssError};
use crate::nav::RawRecord;
use crate::sat::SatId;
use crate::state::SatState;
use ascent_core::earth::PZ90_11;
use hifitime::Epoch;
use nalgebra::Vector3;

/// Half-width of the interval around tb in which a record is used, s
/// (ICD 5.1, A.3.1.2: the simplified algorithm is for |t − tb| ≤ 15 min).
pub const VALIDITY_S: f64 = 15.0 * 60.0;
/// Largest RK4 step, s (ICD 5.1 A.3.1.2 leaves the step to the user; 10 s
/// keeps the integration error under a millimetre over 15 min).
pub const MAX_STEP_S: f64 = 10.0;

/// One GLONASS ephemeris record, in SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GlonassEphemeris {
    /// The satellite (slot number).
    pub sat: SatId,
    /// Reference time tb as an instant (RINEX 3 writes it in UTC).
    pub tb: Epoch,
    /// Clock bias −τn, s.
    pub minus_tau_n_s: f64,
    /// Relative frequency bias γn.
    pub gamma_n: f64,
    /// Message frame time tk as written (s of the UTC week).
    pub frame_time_s: f64,
    /// PZ-90.11 position at tb, m.
    pub pos_m: Vector3<f64>,
    /// PZ-90.11 velocity at tb, m/s.
    pub vel_mps: Vector3<f64>,
    /// Broadcast luni-solar acceleration, m/s².
    pub acc_mps2: Vector3<f64>,
    /// Health flag Bn (0 = healthy).
    pub health: f64,
    /// Frequency channel number k (L1 = 1602 MHz + k · 0.5625 MHz).
    pub channel: i8,
}

impl GlonassEphemeris {
    pub(crate) fn from_raw(r: &RawRecord, file: &str) -> Result<Self, GnssError> {
        if !(4..=5).contains(&r.lines()) {
            return Err(GnssError::at(
                file,
                r.line,
                ErrorKind::Truncated(format!(
                    "GLONASS record of {} lines, expected 4 or 5",
                    r.lines()
                )),
            ));
        }
        let g = |i, name| r.get(i, name, file);
        let km = |i, j, k, name| -> Result<Vector3<f64>, GnssError> {
            Ok(Vector3::new(g(i, name)?, g(j, name)?, g(k, name)?) * 1000.0)
        };
        let k = g(10, "frequency number")?;
        if !(-7.0..=13.0).contains(&k) || k.fract() != 0.0 {
            return Err(GnssError::at(
                file,
                r.line_of(10),
                ErrorKind::Range(format!("frequency number {k} outside -7..13")),
            ));
        }
        let eph = Self {
            sat: r.sat,
            tb: r.epoch,
            minus_tau_n_s: g(0, "-TauN")?,
            gamma_n: g(1, "GammaN")?,
            frame_time_s: g(2, "message frame time")?,
            pos_m: km(3, 7, 11, "position")?,
            vel_mps: km(4, 8, 12, "velocity")?,
            acc_mps2: km(5, 9, 13, "acceleration")?,
            health: g(6, "health")?,
            channel: k as i8,
        };
        let r_m = eph.pos_m.norm();
        if !(20.0e6..30.0e6).contains(&r_m) || eph.vel_mps.norm() > 10.0e3 {
            return Err(GnssError::at(
                file,
                r.line,
                ErrorKind::Range(format!("{}: not a GLONASS orbit (|r| = {r_m:.0} m)", r.sat)),
            ));
        }
        Ok(eph)
    }

    /// Whether the record may be used at `t`: healthy and |t − tb| ≤ 15 min.
    pub fn is_valid_at(&self, t: Epoch) -> bool {
        crate::ephemeris::within(self.validity_s(), t - self.tb)
    }

    /// When healthy, the interval around tb it is valid in, s.
    pub fn validity_s(&self) -> Option<(f64, f64)> {
        (self.health == 0.0).then_some((-VALIDITY_S, VALIDITY_S))
    }

    /// State at `t` (any instant; accuracy is meant for |t − tb| ≤ 15 min).
    pub fn state_at(&self, t: Epoch) -> SatState {
        let dt = (t - self.tb).to_seconds();
        let steps = (dt.abs() / MAX_STEP_S).ceil().max(1.0);
        let h = dt / steps;
        let mut y = [self.pos_m, self.vel_mps];
        for _ in 0..steps as usize {
            y = rk4_step(&y, h, &self.acc_mps2);
        }
        SatState {
            pos_m: y[0],
            vel_mps: y[1],
            clock_s: self.minus_tau_n_s + self.gamma_n * dt,
            clock_rate: self.gamma_n,
            group_delay_s: 0.0,
        }
    }

    /// The record's reference time (tb), used to pick the newest record.
    pub fn reference(&self) -> Epoch {
        self.tb
    }

    /// L1 carrier frequency of this satellite, Hz (ICD 5.1, 3.3.1.4).
    pub fn l1_hz(&self) -> f64 {
        glonass_l1_hz(self.channel)
    }
}

/// GLONASS L1 FDMA frequency for channel `k`, Hz: 1602 MHz + k · 562.5 kHz
/// (ICD 5.1, 3.3.1.4).
pub fn glonass_l1_hz(k: i8) -> f64 {
    1602.0e6 + f64::from(k) * 562.5e3
}

/// Acceleration in the rotating PZ-90.11 frame (ICD 5.1, A.3.1.2).
fn acceleration(r: &Vector3<f64>, v: &Vector3<f64>, lunisolar: &Vector3<f64>) -> Vector3<f64> {
    let (mu, ae, j2, w) = (
        PZ90_11.gm_m3ps2,
        PZ90_11.a_m,
        PZ90_11.j2,
        PZ90_11.omega_radps,
    );
    let r2 = r.norm_squared();
    let rn = r2.sqrt();
    let mu_r3 = mu / (r2 * rn);
    let k = 1.5 * j2 * mu * ae * ae / (r2 * r2 * rn);
    let z2 = 5.0 * r.z * r.z / r2;
    Vector3::new(
        -mu_r3 * r.x - k * r.x * (1.0 - z2) + w * w * r.x + 2.0 * w * v.y,
        -mu_r3 * r.y - k * r.y * (1.0 - z2) + w * w * r.y - 2.0 * w * v.x,
        -mu_r3 * r.z - k * r.z * (3.0 - z2),
    ) + lunisolar
}

fn rk4_step(y: &[Vector3<f64>; 2], h: f64, ls: &Vector3<f64>) -> [Vector3<f64>; 2] {
    let f = |r: &Vector3<f64>, v: &Vector3<f64>| (*v, acceleration(r, v, ls));
    let (k1r, k1v) = f(&y[0], &y[1]);
    let (k2r, k2v) = f(&(y[0] + k1r * (h / 2.0)), &(y[1] + k1v * (h / 2.0)));
    let (k3r, k3v) = f(&(y[0] + k2r * (h / 2.0)), &(y[1] + k2v * (h / 2.0)));
    let (k4r, k4v) = f(&(y[0] + k3r * h), &(y[1] + k3v * h));
    [
        y[0] + (k1r + k2r * 2.0 + k3r * 2.0 + k4r) * (h / 6.0),
        y[1] + (k1v + k2v * 2.0 + k3v * 2.0 + k4v) * (h / 6.0),
    ]
}
