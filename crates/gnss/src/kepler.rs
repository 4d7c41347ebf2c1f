//! The Keplerian broadcast orbit that GPS LNAV (IS-GPS-200N, Table 20-IV)
//! and Galileo (OS SIS ICD 2.0, §5.1.1, Table 58) share: sixteen elements
//! and harmonic corrections, evaluated with each system's own constants.

use crate::error::{ErrorKind, GnssError};
use crate::nav::RawRecord;
use crate::sat::SatId;
use crate::state::SatState;
use hifitime::Epoch;
use nalgebra::Vector3;

/// Seconds in a GPS (and Galileo) week.
pub const WEEK_S: f64 = 604_800.0;

/// The constants a system fixes for its user algorithm.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerConstants {
    /// Gravitational constant, m³/s².
    pub mu_m3ps2: f64,
    /// Earth rotation rate, rad/s.
    pub omega_e_radps: f64,
    /// Relativistic clock constant F = −2√μ/c², s/√m.
    pub f_s_per_sqrtm: f64,
}

/// GPS: IS-GPS-200N, Table 20-IV (μ = 3.986005e14) and 20.3.3.3.3.1 (F).
pub const GPS: KeplerConstants = KeplerConstants {
    mu_m3ps2: 3.986005e14,
    omega_e_radps: 7.292_115_146_7e-5,
    f_s_per_sqrtm: -4.442_807_633e-10,
};

/// Galileo: OS SIS ICD 2.0, §5.1.1 (μ = 3.986004418e14, Ω̇e as GPS's) and
/// §5.1.4 (F = −4.442807309e-10).
pub const GALILEO: KeplerConstants = KeplerConstants {
    mu_m3ps2: 3.986_004_418e14,
    omega_e_radps: 7.292_115_146_7e-5,
    f_s_per_sqrtm: -4.442_807_309e-10,
};

/// The orbital part of a GPS or Galileo broadcast record (angles in rad,
/// as RINEX gives them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KeplerOrbit {
    /// Sine harmonic correction to the orbit radius Crs, m.
    pub crs_m: f64,
    /// Mean motion difference Δn, rad/s.
    pub delta_n_radps: f64,
    /// Mean anomaly at toe M0, rad.
    pub m0_rad: f64,
    /// Cosine harmonic correction to the argument of latitude Cuc, rad.
    pub cuc_rad: f64,
    /// Eccentricity.
    pub e: f64,
    /// Sine harmonic correction to the argument of latitude Cus, rad.
    pub cus_rad: f64,
    /// Square root of the semi-major axis, √m.
    pub sqrt_a_sqrtm: f64,
    /// Time of ephemeris as an instant, its week taken from toc.
    pub toe: Epoch,
    /// Time of ephemeris, seconds of the week.
    pub toe_sow_s: f64,
    /// Cosine harmonic correction to inclination Cic, rad.
    pub cic_rad: f64,
    /// Longitude of the ascending node at the week epoch Ω0, rad.
    pub omega0_rad: f64,
    /// Sine harmonic correction to inclination Cis, rad.
    pub cis_rad: f64,
    /// Inclination at toe i0, rad.
    pub i0_rad: f64,
    /// Cosine harmonic correction to the orbit radius Crc, m.
    pub crc_m: f64,
    /// Argument of perigee ω, rad.
    pub omega_rad: f64,
    /// Rate of right ascension Ω̇, rad/s.
    pub omega_dot_radps: f64,
    /// Rate of inclination IDOT, rad/s.
    pub idot_radps: f64,
}

/// The orbit's answer at one instant.
struct OrbitState {
    pos_m: Vector3<f64>,
    vel_mps: Vector3<f64>,
    /// Eccentric anomaly E, rad.
    ek_rad: f64,
    /// Ė, rad/s.
    ek_dot_radps: f64,
}

impl KeplerOrbit {
    /// Reads fields 4–19 of a record (RINEX 3.05 Tables A4 and A8 agree on
    /// them); toe's week is the one nearest toc's.
    pub(crate) fn from_raw(r: &RawRecord, file: &str) -> Result<Self, GnssError> {
        let g = |i, name| r.get(i, name, file);
        let toe_sow_s = g(11, "toe")?;
        let toc_s = r.epoch.to_gpst_seconds();
        let week_n = ((toc_s - toe_sow_s) / WEEK_S).round();
        let orbit = Self {
            crs_m: g(4, "Crs")?,
            delta_n_radps: g(5, "delta n")?,
            m0_rad: g(6, "M0")?,
            cuc_rad: g(7, "Cuc")?,
            e: g(8, "e")?,
            cus_rad: g(9, "Cus")?,
            sqrt_a_sqrtm: g(10, "sqrt A")?,
            toe: Epoch::from_gpst_seconds(week_n * WEEK_S + toe_sow_s),
            toe_sow_s,
            cic_rad: g(12, "Cic")?,
            omega0_rad: g(13, "OMEGA0")?,
            cis_rad: g(14, "Cis")?,
            i0_rad: g(15, "i0")?,
            crc_m: g(16, "Crc")?,
            omega_rad: g(17, "omega")?,
            omega_dot_radps: g(18, "OMEGA DOT")?,
            idot_radps: g(19, "IDOT")?,
        };
        orbit
            .check(r.sat)
            .map_err(|m| GnssError::at(file, r.line, ErrorKind::Range(m)))?;
        Ok(orbit)
    }

    fn check(&self, sat: SatId) -> Result<(), String> {
        if !(0.0..1.0).contains(&self.e) {
            return Err(format!("{sat}: eccentricity {} outside [0, 1)", self.e));
        }
        if !(2_000.0..10_000.0).contains(&self.sqrt_a_sqrtm) {
            return Err(format!(
                "{sat}: sqrt(A) {} m^0.5 is not a GNSS orbit",
                self.sqrt_a_sqrtm
            ));
        }
        if !(0.0..=WEEK_S).contains(&self.toe_sow_s) {
            return Err(format!("{sat}: toe {} s outside the week", self.toe_sow_s));
        }
        Ok(())
    }

    /// Eccentric anomaly and corrected mean motion at `tk` seconds from
    /// toe, by Newton's method.
    fn eccentric_anomaly(&self, c: &KeplerConstants, tk: f64) -> (f64, f64) {
        let a = self.sqrt_a_sqrtm * self.sqrt_a_sqrtm;
        let n = (c.mu_m3ps2 / (a * a * a)).sqrt() + self.delta_n_radps;
        let m = self.m0_rad + n * tk;
        let mut e_anom = m;
        for _ in 0..30 {
            let d = (e_anom - self.e * e_anom.sin() - m) / (1.0 - self.e * e_anom.cos());
            e_anom -= d;
            if d.abs() < 1e-14 {
                break;
            }
        }
        (e_anom, n)
    }

    /// Relativistic clock term F·e·√A·sin E and its rate (IS-GPS-200N
    /// 20.3.3.3.3.1; Galileo OS SIS ICD §5.1.4).
    fn relativity(&self, c: &KeplerConstants, s: &OrbitState) -> (f64, f64) {
        let k = c.f_s_per_sqrtm * self.e * self.sqrt_a_sqrtm;
        (k * s.ek_rad.sin(), k * s.ek_rad.cos() * s.ek_dot_radps)
    }

    /// Earth-fixed position and velocity at the instant `t`.
    fn state_at(&self, c: &KeplerConstants, t: Epoch) -> OrbitState {
        let tk = (t - self.toe).to_seconds();
        let (ek, n) = self.eccentric_anomaly(c, tk);
        let a = self.sqrt_a_sqrtm * self.sqrt_a_sqrtm;
        let e = self.e;
        let one_minus = 1.0 - e * ek.cos();
        let nu = ((1.0 - e * e).sqrt() * ek.sin()).atan2(ek.cos() - e);
        let phi = nu + self.omega_rad;
        let (s2, c2) = (2.0 * phi).sin_cos();
        let u = phi + self.cus_rad * s2 + self.cuc_rad * c2;
        let r = a * one_minus + self.crs_m * s2 + self.crc_m * c2;
        let i = self.i0_rad + self.cis_rad * s2 + self.cic_rad * c2 + self.idot_radps * tk;
        let om_dot = self.omega_dot_radps - c.omega_e_radps;
        let om = self.omega0_rad + om_dot * tk - c.omega_e_radps * self.toe_sow_s;
        let (su, cu) = u.sin_cos();
        let (xp, yp) = (r * cu, r * su);
        let (so, co) = om.sin_cos();
        let (si, ci) = i.sin_cos();
        let pos = Vector3::new(xp * co - yp * ci * so, xp * so + yp * ci * co, yp * si);
        // Rates (IS-GPS-200N Table 20-IV, "SV velocity").
        let e_dot = n / one_minus;
        let nu_dot = e_dot * (1.0 - e * e).sqrt() / one_minus;
        let i_dot = self.idot_radps + 2.0 * nu_dot * (self.cis_rad * c2 - self.cic_rad * s2);
        let u_dot = nu_dot * (1.0 + 2.0 * (self.cus_rad * c2 - self.cuc_rad * s2));
        let r_dot = e * a * e_dot * ek.sin() + 2.0 * nu_dot * (self.crs_m * c2 - self.crc_m * s2);
        let xp_dot = r_dot * cu - r * u_dot * su;
        let yp_dot = r_dot * su + r * u_dot * cu;
        let vel = Vector3::new(
            -xp * om_dot * so + xp_dot * co
                - yp_dot * so * ci
                - yp * (om_dot * co * ci - i_dot * so * si),
            xp * om_dot * co + xp_dot * so + yp_dot * co * ci
                - yp * (om_dot * so * ci + i_dot * co * si),
            yp_dot * si + yp * i_dot * ci,
        );
        OrbitState {
            pos_m: pos,
            vel_mps: vel,
            ek_rad: ek,
            ek_dot_radps: e_dot,
        }
    }
}

/// The polynomial clock of a broadcast record: af0, af1, af2 at toc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct BroadcastClock {
    pub toc: Epoch,
    pub af_s: [f64; 3],
    /// The group delay its single-frequency user subtracts, s.
    pub group_delay_s: f64,
}

impl KeplerOrbit {
    /// Position, velocity and clock at `t`: af0 + af1·dt + af2·dt² plus
    /// the relativistic term, without the group delay (which the state
    /// carries for the user to subtract).
    pub(crate) fn broadcast_state(
        &self,
        c: &KeplerConstants,
        clock: &BroadcastClock,
        t: Epoch,
    ) -> SatState {
        let s = self.state_at(c, t);
        let (rel_s, rel_rate) = self.relativity(c, &s);
        let dt = (t - clock.toc).to_seconds();
        let [af0, af1, af2] = clock.af_s;
        SatState {
            pos_m: s.pos_m,
            vel_mps: s.vel_mps,
            clock_s: af0 + af1 * dt + af2 * dt * dt + rel_s,
            clock_rate: af1 + 2.0 * af2 * dt + rel_rate,
            group_delay_s: clock.group_delay_s,
        }
    }
}

/// The record must have `expected` lines; `what` names the system.
pub(crate) fn require_lines(
    r: &RawRecord,
    file: &str,
    expected: usize,
    what: &str,
) -> Result<(), GnssError> {
    if r.lines() == expected {
        return Ok(());
    }
    Err(GnssError::at(
        file,
        r.line,
        ErrorKind::Truncated(format!(
            "{what} record of {} lines, expected {expected}",
            r.lines()
        )),
    ))
}
