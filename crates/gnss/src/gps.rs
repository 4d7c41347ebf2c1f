//! GPS LNAV broadcast ephemeris and the IS-GPS-200 user algorithm
//! (IS-GPS-200N, Table 20-IV, with the velocity equations of Table 20-IV's
//! continuation, and the clock of 20.3.3.3.3.1).

use crate::error::GnssError;
use crate::kepler::{require_lines, BroadcastClock, KeplerOrbit, GPS};
use crate::nav::RawRecord;
use crate::sat::SatId;
use crate::state::SatState;
use hifitime::{Epoch, TimeScale};

/// WGS-84 gravitational constant as IS-GPS-200 fixes it for the user
/// algorithm, m³/s² (IS-GPS-200N, Table 20-IV: μ = 3.986005 × 10¹⁴).
pub const GPS_MU_M3PS2: f64 = GPS.mu_m3ps2;
/// WGS-84 Earth rotation rate as IS-GPS-200 fixes it, rad/s (Table 20-IV).
pub const GPS_OMEGA_E_RADPS: f64 = GPS.omega_e_radps;
/// Relativistic clock constant F = −2√μ/c², s/√m (IS-GPS-200N, 20.3.3.3.3.1).
pub const GPS_F_S_PER_SQRTM: f64 = GPS.f_s_per_sqrtm;
/// Seconds in a GPS week.
pub const WEEK_S: f64 = crate::kepler::WEEK_S;
/// Fit interval assumed when the record says 0, h (IS-GPS-200N, 20.3.4.4:
/// fit interval flag 0 means 4 hours).
pub const DEFAULT_FIT_H: f64 = 4.0;

/// One GPS LNAV ephemeris record.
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
    /// The Keplerian elements and their corrections.
    pub orbit: KeplerOrbit,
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
        require_lines(r, file, 8, "GPS")?;
        let g = |i, name| r.get(i, name, file);
        let fit = r.fields.get(28).copied().flatten().unwrap_or(0.0);
        Ok(Self {
            sat: r.sat,
            toc: r.epoch,
            af0_s: g(0, "af0")?,
            af1: g(1, "af1")?,
            af2_per_s: g(2, "af2")?,
            iode: g(3, "IODE")?,
            orbit: KeplerOrbit::from_raw(r, file)?,
            week: g(21, "GPS week")?,
            health: g(24, "SV health")?,
            tgd_s: g(25, "TGD")?,
            fit_interval_h: if fit > 0.0 { fit } else { DEFAULT_FIT_H },
        })
    }

    /// Whether the record may be used at `t`: healthy, and within half the
    /// fit interval of toe.
    pub fn is_valid_at(&self, t: Epoch) -> bool {
        crate::ephemeris::within(self.validity_s(), t - self.orbit.toe)
    }

    /// When healthy, the interval around toe it is valid in, s: half the
    /// fit interval either side.
    pub fn validity_s(&self) -> Option<(f64, f64)> {
        let half_s = self.fit_interval_h * 1800.0;
        (self.health == 0.0).then_some((-half_s, half_s))
    }

    /// Position and velocity (ECEF WGS-84 at `t`) and clock at GPST `t`.
    /// The clock includes the relativistic term F·e·√A·sin E but not TGD
    /// (it is the dual-frequency reference that SP3 clocks also use).
    pub fn state_at(&self, t: Epoch) -> SatState {
        let clock = BroadcastClock {
            toc: self.toc,
            af_s: [self.af0_s, self.af1, self.af2_per_s],
            group_delay_s: self.tgd_s,
        };
        self.orbit.broadcast_state(&GPS, &clock, t)
    }

    /// The record's reference time (toe), used to pick the newest record.
    pub fn reference(&self) -> Epoch {
        self.orbit.toe
    }
}

/// The GPST epoch of a GPS week and second of week.
pub fn gpst_from_week(week: u32, sow_s: f64) -> Epoch {
    Epoch::from_gpst_seconds(f64::from(week) * WEEK_S + sow_s).to_time_scale(TimeScale::GPST)
}
