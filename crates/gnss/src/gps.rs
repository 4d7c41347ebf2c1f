//! GPS LNAV broadcast ephemeris and the IS-GPS-200 user algorithm
//! (IS-GPS-200N, Table 20-IV, with the velocity equations of Table 20-IV's
//! continuation, and the clock of 20.3.3.3.3.1).

use crate::error::GnssError;
use crate::nav::RawRecord;
use crate::sat::SatId;
use crate::state::SatState;
use hifitime::{Epoch, TimeScale};
use nalgebra::Vector3;

/// WGS-84 gravitational constant as IS-GPS-200 fixes it for the user
/// algorithm, m³/s² (IS-GPS-200N, Table 20-IV: μ = 3.986005 × 10¹⁴).
pub const GPS_MU_M3PS2: f64 = 3.986005e14;
/// WGS-84 Earth rotation rate as IS-GPS-200 fixes it, rad/s (Table 20-IV).
pub const GPS_OMEGA_E_RADPS: f64 = 7.292_115_146_7e-5;
/// Relativistic clock constant F = −2√μ/c², s/√m (IS-GPS-200N, 20.3.3.3.3.1).
pub const GPS_F_S_PER_SQRTM: f64 = -4.442_807_633e-10;
/// Seconds in a GPS week.
pub const WEEK_S: f64 = 604_800.0;
/// Fit interval assumed when the record says 0, h (IS-GPS-200N, 20.3.4.4:
/// fit interval flag 0 means 4 hours).
pub const DEFAULT_FIT_H: f64 = 4.0;

/// One GPS LNAV ephemeris record (angles in rad, as RINEX gives them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpsEphemeris {
    /// The satellite.
    pub sat: SatId,
    /// Time of clock (GPST).
    pub toc: Epoch,
    /// Clock bias af0, s.
    pub af0_s: f64,
    /// Clock drift af1, s/s.
    pub af1: f64,
    /// Clock drift rate af2, 1/s.
    pub af2_per_s: f64,
    /// Issue of data, ephemeris.
    pub iode: f64,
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
    /// Time of ephemeris as an epoch (GPST), its week taken from toc.
    pub toe: Epoch,
    /// Time of ephemeris, seconds of the GPS week.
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
    /// GPS week as written in the record.
    pub week: f64,
    /// SV health (0 = all signals OK).
    pub health: f64,
    /// L1/L2 group delay TGD, s.
    pub tgd_s: f64,
    /// Fit interval, h (0 in the file is taken as 4 h).
    pub fit_interval_h: f64,
}

impl GpsEphemeris {
    pub(crate) fn from_raw(r: &RawRecord, file: &str) -> Result<Self, GnssError> {
        if r.lines() != 8 {
            return Err(GnssError::at(
                file,
                r.line,
                crate::error::ErrorKind::Truncated(format!(
                    "GPS record of {} lines, expected 8",
                    r.lines()
                )),
            ));
        }
        let g = |i, name| r.get(i, name, file);
        let toe_sow_s = g(11, "toe")?;
        let toc_s = r.epoch.to_gpst_seconds();
        let week_n = ((toc_s - toe_sow_s) / WEEK_S).round();
        let fit = r.fields.get(28).copied().flatten().unwrap_or(0.0);
        let eph = Self {
            sat: r.sat,
            toc: r.epoch,
            af0_s: g(0, "af0")?,
            af1: g(1, "af1")?,
            af2_per_s: g(2, "af2")?,
            iode: g(3, "IODE")?,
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
            week: g(21, "GPS week")?,
            health: g(24, "SV health")?,
            tgd_s: g(25, "TGD")?,
            fit_interval_h: if fit > 0.0 { fit } else { DEFAULT_FIT_H },
        };
        eph.check()
            .map_err(|m| GnssError::at(file, r.line, crate::error::ErrorKind::Range(m)))?;
        Ok(eph)
    }

    fn check(&self) -> Result<(), String> {
        if !(0.0..1.0).contains(&self.e) {
            return Err(format!(
                "{}: eccentricity {} outside [0, 1)",
                self.sat, self.e
            ));
        }
        if !(2_000.0..10_000.0).contains(&self.sqrt_a_sqrtm) {
            return Err(format!(
                "{}: sqrt(A) {} m^0.5 is not a GNSS orbit",
                self.sat, self.sqrt_a_sqrtm
            ));
        }
        if !(0.0..=WEEK_S).contains(&self.toe_sow_s) {
            return Err(format!(
                "{}: toe {} s outside the week",
                self.sat, self.toe_sow_s
            ));
        }
        Ok(())
    }

    /// Whether the record may be used at `t`: healthy, and within half the
    /// fit interval of toe.
    pub fn is_valid_at(&self, t: Epoch) -> bool {
        self.health == 0.0 && (t - self.toe).to_seconds().abs() <= self.fit_interval_h * 1800.0
    }

    /// Eccentric anomaly at `tk` seconds from toe, by Newton's method.
    fn eccentric_anomaly(&self, tk: f64) -> (f64, f64) {
        let a = self.sqrt_a_sqrtm * self.sqrt_a_sqrtm;
        let n = (GPS_MU_M3PS2 / (a * a * a)).sqrt() + self.delta_n_radps;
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

    /// Position and velocity (ECEF WGS-84 at `t`) and clock at GPST `t`.
    /// The clock includes the relativistic term F·e·√A·sin E but not TGD
    /// (it is the dual-frequency reference that SP3 clocks also use).
    pub fn state_at(&self, t: Epoch) -> SatState {
        let tk = (t - self.toe).to_seconds();
        let (ek, n) = self.eccentric_anomaly(tk);
        let (pos_m, vel_mps) = self.orbit(tk, ek, n);
        let dt = (t - self.toc).to_seconds();
        let one_minus = 1.0 - self.e * ek.cos();
        let e_dot = n / one_minus;
        let rel = GPS_F_S_PER_SQRTM * self.e * self.sqrt_a_sqrtm;
        SatState {
            pos_m,
            vel_mps,
            clock_s: self.af0_s + self.af1 * dt + self.af2_per_s * dt * dt + rel * ek.sin(),
            clock_rate: self.af1 + 2.0 * self.af2_per_s * dt + rel * ek.cos() * e_dot,
            group_delay_s: self.tgd_s,
        }
    }

    fn orbit(&self, tk: f64, ek: f64, n: f64) -> (Vector3<f64>, Vector3<f64>) {
        let a = self.sqrt_a_sqrtm * self.sqrt_a_sqrtm;
        let e = self.e;
        let one_minus = 1.0 - e * ek.cos();
        let nu = ((1.0 - e * e).sqrt() * ek.sin()).atan2(ek.cos() - e);
        let phi = nu + self.omega_rad;
        let (s2, c2) = (2.0 * phi).sin_cos();
        let u = phi + self.cus_rad * s2 + self.cuc_rad * c2;
        let r = a * one_minus + self.crs_m * s2 + self.crc_m * c2;
        let i = self.i0_rad + self.cis_rad * s2 + self.cic_rad * c2 + self.idot_radps * tk;
        let om_dot = self.omega_dot_radps - GPS_OMEGA_E_RADPS;
        let om = self.omega0_rad + om_dot * tk - GPS_OMEGA_E_RADPS * self.toe_sow_s;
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
        (pos, vel)
    }

    /// The record's reference time (toe), used to pick the newest record.
    pub fn reference(&self) -> Epoch {
        self.toe
    }
}

/// The GPST epoch of a GPS week and second of week.
pub fn gpst_from_week(week: u32, sow_s: f64) -> Epoch {
    Epoch::from_gpst_seconds(f64::from(week) * WEEK_S + sow_s).to_time_scale(TimeScale::GPST)
}
