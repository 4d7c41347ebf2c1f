//! Galileo broadcast ephemeris (I/NAV and F/NAV) and its user algorithm
//! (Galileo OS SIS ICD 2.0, §5.1.1 orbit, §5.1.4 clock, §5.1.5 group
//! delay), on the Keplerian model GPS shares ([`crate::kepler`]).
//!
//! Times are GST, which is steered to GPST: the two differ by the GGTO of a
//! few ns (`GAGP` in the header), which a tracker estimates as the
//! Galileo − GPS clock offset rather than taking from the header.

use crate::error::{ErrorKind, GnssError};
use crate::kepler::{require_lines, BroadcastClock, KeplerOrbit, GALILEO};
use crate::nav::RawRecord;
use crate::sat::SatId;
use crate::state::SatState;
use hifitime::Epoch;

/// Largest t − toe at which a record is used, s. The ICD states no fit
/// interval. Against SP3 on the 2020-06-25 file the fit holds for 3 h
/// (worst error 1.34 m) and then fails fast (3.2 m by 3.5 h, 7.2 m by the
/// 4 h RTKLIB 2.4.3 allows, `MAXDTOE_GAL`); a receiver that tracks the
/// satellite never holds a batch that old, since each is broadcast at most
/// 88 min after its toe (the same file's transmission times). A record is
/// not used before its toe either: the toe precedes the first
/// transmission (by 665 s at least), so a later toe is a batch no
/// receiver had yet, and extrapolated back it was off by up to 140 m.
pub const MAX_AGE_S: f64 = 3.0 * 3600.0;

/// Data-source bits of the record (RINEX 3.05, Table A8).
mod source {
    /// I/NAV from E1-B.
    pub const INAV_E1B: u32 = 1 << 0;
    /// F/NAV from E5a-I.
    pub const FNAV_E5A: u32 = 1 << 1;
    /// I/NAV from E5b-I.
    pub const INAV_E5B: u32 = 1 << 2;
    /// Clock and SISA are for the E5a/E1 pair.
    pub const CLOCK_E5A_E1: u32 = 1 << 8;
    /// Clock and SISA are for the E5b/E1 pair.
    pub const CLOCK_E5B_E1: u32 = 1 << 9;
}

/// Health bits that concern a signal (RINEX 3.05, Table A8: E1-B data
/// validity and signal health in bits 0–2, E5a in 3–5, E5b in 6–8).
const HEALTH_E1B: u32 = 0b111;
const HEALTH_E5A: u32 = 0b111 << 3;

/// Which message a record was decoded from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum GalileoMessage {
    /// F/NAV (E5a-I), clock for the E5a/E1 pair.
    FNav,
    /// I/NAV (E1-B and/or E5b-I), clock for the E5b/E1 pair: the message
    /// an E1 receiver decodes itself, preferred when both are given.
    INav,
}

/// One Galileo ephemeris record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GalileoEphemeris {
    /// The satellite.
    pub sat: SatId,
    /// Time of clock (GST).
    pub toc: Epoch,
    /// Clock bias af0, s.
    pub af0_s: f64,
    /// Clock drift af1, s/s.
    pub af1: f64,
    /// Clock drift rate af2, 1/s.
    pub af2_per_s: f64,
    /// Issue of data of the navigation batch, IODnav.
    pub iod_nav: f64,
    /// The Keplerian elements and their corrections.
    pub orbit: KeplerOrbit,
    /// Data-source bits as written.
    pub data_sources: u32,
    /// Galileo week (continuous with the GPS week, as RINEX writes it).
    pub week: f64,
    /// Signal-in-space accuracy, m (negative: none predicted, "NAPA").
    pub sisa_m: f64,
    /// SV health bits as written.
    pub health: u32,
    /// Broadcast group delay E5a/E1, s.
    pub bgd_e5a_e1_s: f64,
    /// Broadcast group delay E5b/E1, s (0 in F/NAV records).
    pub bgd_e5b_e1_s: f64,
}

impl GalileoEphemeris {
    pub(crate) fn from_raw(r: &RawRecord, file: &str) -> Result<Self, GnssError> {
        require_lines(r, file, 8, "Galileo")?;
        let g = |i, name| r.get(i, name, file);
        let bits = |i, name| -> Result<u32, GnssError> {
            let v = g(i, name)?;
            if v.fract() != 0.0 || !(0.0..=f64::from(u16::MAX)).contains(&v) {
                return Err(GnssError::at(
                    file,
                    r.line_of(i),
                    ErrorKind::Range(format!("{}: {name} {v} is not a bit field", r.sat)),
                ));
            }
            Ok(v as u32)
        };
        Ok(Self {
            sat: r.sat,
            toc: r.epoch,
            af0_s: g(0, "af0")?,
            af1: g(1, "af1")?,
            af2_per_s: g(2, "af2")?,
            iod_nav: g(3, "IODnav")?,
            orbit: KeplerOrbit::from_raw(r, file)?,
            data_sources: bits(20, "data sources")?,
            week: g(21, "GAL week")?,
            sisa_m: g(23, "SISA")?,
            health: bits(24, "SV health")?,
            bgd_e5a_e1_s: g(25, "BGD E5a/E1")?,
            bgd_e5b_e1_s: r.fields.get(26).copied().flatten().unwrap_or(0.0),
        })
    }

    /// The message the record came from: F/NAV when only its bit is set.
    pub fn message(&self) -> GalileoMessage {
        let inav = source::INAV_E1B | source::INAV_E5B;
        if self.data_sources & source::FNAV_E5A != 0 && self.data_sources & inav == 0 {
            GalileoMessage::FNav
        } else {
            GalileoMessage::INav
        }
    }

    /// The group delay an E1 single-frequency user subtracts from the
    /// clock (ICD §5.1.5): the BGD of the pair the clock was made for.
    pub fn e1_group_delay_s(&self) -> f64 {
        let e5a = self.data_sources & source::CLOCK_E5A_E1 != 0
            || (self.data_sources & source::CLOCK_E5B_E1 == 0
                && self.message() == GalileoMessage::FNav);
        if e5a {
            self.bgd_e5a_e1_s
        } else {
            self.bgd_e5b_e1_s
        }
    }

    /// Whether the record may be used at `t`: the signal of its message
    /// healthy and valid, an accuracy predicted, and t at most
    /// [`MAX_AGE_S`] after toe, never before it.
    pub fn is_valid_at(&self, t: Epoch) -> bool {
        crate::ephemeris::within(self.validity_s(), t - self.orbit.toe)
    }

    /// When its message's signal is healthy and an accuracy is predicted,
    /// the interval after toe it is valid in, s.
    pub fn validity_s(&self) -> Option<(f64, f64)> {
        let mask = match self.message() {
            GalileoMessage::INav => HEALTH_E1B,
            GalileoMessage::FNav => HEALTH_E5A,
        };
        (self.health & mask == 0 && self.sisa_m >= 0.0).then_some((0.0, MAX_AGE_S))
    }

    /// Position and velocity (ECEF, GTRF ≈ ITRF at `t`) and clock at `t`,
    /// with the relativistic term and without the group delay, as for GPS.
    pub fn state_at(&self, t: Epoch) -> SatState {
        let clock = BroadcastClock {
            toc: self.toc,
            af_s: [self.af0_s, self.af1, self.af2_per_s],
            group_delay_s: self.e1_group_delay_s(),
        };
        self.orbit.broadcast_state(&GALILEO, &clock, t)
    }

    /// The record's reference time (toe).
    pub fn reference(&self) -> Epoch {
        self.orbit.toe
    }
}
