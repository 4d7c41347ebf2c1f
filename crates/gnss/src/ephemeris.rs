//! Broadcast ephemerides by satellite, and the choice of record for an
//! instant: the newest healthy record whose validity interval covers it.

use crate::error::EphemerisError;
use crate::galileo::{GalileoEphemeris, GalileoMessage};
use crate::glonass::GlonassEphemeris;
use crate::gps::GpsEphemeris;
use crate::nav::{Klobuchar, NavData};
use crate::sat::SatId;
use crate::state::SatState;
use hifitime::Epoch;
use std::collections::BTreeMap;

/// Anything that gives satellite states at instants (broadcast
/// ephemerides, precise orbits, a simulator's constellation).
pub trait SatelliteSource: Send + Sync {
    /// State of `sat` at the GPST instant `t`.
    fn sat_state(&self, sat: SatId, t: Epoch) -> Result<SatState, EphemerisError>;

    /// Whether [`SatelliteSource::sat_state`] of `sat` at `t` succeeds: the
    /// same answer, where a source can give it without computing the state
    /// (a receiver asks it of every satellite at every epoch).
    fn has_state(&self, sat: SatId, t: Epoch) -> bool {
        self.sat_state(sat, t).is_ok()
    }

    /// GLONASS frequency channel of `sat`, when known.
    fn glonass_channel(&self, sat: SatId) -> Option<i8>;

    /// Which smooth piece of the source's orbit of `sat` covers `t`: states
    /// with the same segment lie on one smooth curve, so they may be
    /// interpolated between ([`crate::table::SatelliteTable`]). A source that
    /// is smooth everywhere keeps the default, one segment.
    fn segment(&self, _sat: SatId, _t: Epoch) -> u64 {
        0
    }
}

/// One broadcast record of any kind.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Record {
    /// A GPS LNAV record.
    Gps(GpsEphemeris),
    /// A GLONASS record.
    Glonass(GlonassEphemeris),
    /// A Galileo I/NAV or F/NAV record.
    Galileo(GalileoEphemeris),
}

impl Record {
    /// Reference time (toe or tb).
    pub fn reference(&self) -> Epoch {
        match self {
            Self::Gps(e) => e.reference(),
            Self::Glonass(e) => e.reference(),
            Self::Galileo(e) => e.reference(),
        }
    }

    /// Order of records of one satellite: by reference time, and at equal
    /// times the preferred message last (Galileo I/NAV after F/NAV), so
    /// that [`Broadcast::select`], which takes the last valid, prefers it.
    fn order(&self) -> (Epoch, u8) {
        let rank = match self {
            Self::Galileo(e) => u8::from(e.message() == GalileoMessage::INav),
            _ => 0,
        };
        (self.reference(), rank)
    }

    /// Whether the record may be used at `t`.
    pub fn is_valid_at(&self, t: Epoch) -> bool {
        match self {
            Self::Gps(e) => e.is_valid_at(t),
            Self::Glonass(e) => e.is_valid_at(t),
            Self::Galileo(e) => e.is_valid_at(t),
        }
    }

    /// The state the record gives at `t`.
    pub fn state_at(&self, t: Epoch) -> SatState {
        match self {
            Self::Gps(e) => e.state_at(t),
            Self::Glonass(e) => e.state_at(t),
            Self::Galileo(e) => e.state_at(t),
        }
    }
}

/// Broadcast ephemerides of GPS, GLONASS and Galileo, by satellite.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Broadcast {
    records: BTreeMap<SatId, Vec<Record>>,
    channels: BTreeMap<SatId, i8>,
    klobuchar: Option<Klobuchar>,
}

impl Broadcast {
    /// Indexes the records of a navigation file.
    pub fn new(nav: &NavData) -> Self {
        let mut b = Self {
            klobuchar: nav.header.klobuchar,
            ..Self::default()
        };
        for e in &nav.gps {
            b.records.entry(e.sat).or_default().push(Record::Gps(*e));
        }
        for e in &nav.glonass {
            b.records
                .entry(e.sat)
                .or_default()
                .push(Record::Glonass(*e));
            b.channels.insert(e.sat, e.channel);
        }
        for e in &nav.galileo {
            b.records
                .entry(e.sat)
                .or_default()
                .push(Record::Galileo(*e));
        }
        for list in b.records.values_mut() {
            list.sort_by_key(Record::order);
        }
        b
    }

    /// Adds GLONASS frequency channels known from elsewhere (an observation
    /// header's `GLONASS SLOT / FRQ #`) for slots the navigation file lacks.
    pub fn add_glonass_channels(&mut self, channels: &BTreeMap<SatId, i8>) {
        for (sat, k) in channels {
            self.channels.entry(*sat).or_insert(*k);
        }
    }

    /// Satellites with at least one record.
    pub fn sats(&self) -> impl Iterator<Item = SatId> + '_ {
        self.records.keys().copied()
    }

    /// Records of `sat`, oldest first.
    pub fn records(&self, sat: SatId) -> &[Record] {
        self.records.get(&sat).map_or(&[], Vec::as_slice)
    }

    /// The newest healthy record of `sat` valid at `t`.
    pub fn select(&self, sat: SatId, t: Epoch) -> Option<&Record> {
        self.records(sat).iter().rev().find(|r| r.is_valid_at(t))
    }

    /// Klobuchar coefficients of the file's header.
    pub fn klobuchar(&self) -> Option<Klobuchar> {
        self.klobuchar
    }

    /// First and last reference times over all records.
    pub fn span(&self) -> Option<(Epoch, Epoch)> {
        let refs = self.records.values().flatten().map(Record::reference);
        let first = refs.clone().min()?;
        Some((first, refs.max()?))
    }
}

impl SatelliteSource for Broadcast {
    /// Each record is one smooth piece: the segment is its reference time
    /// (whole GPS seconds), `u64::MAX` where no record is valid.
    fn segment(&self, sat: SatId, t: Epoch) -> u64 {
        self.select(sat, t)
            .map_or(u64::MAX, |r| r.reference().to_gpst_seconds().round() as u64)
    }

    fn sat_state(&self, sat: SatId, t: Epoch) -> Result<SatState, EphemerisError> {
        let rec = self
            .select(sat, t)
            .ok_or(EphemerisError::NoEphemeris { sat, epoch: t })?;
        let s = rec.state_at(t);
        let finite = s
            .pos_m
            .iter()
            .chain(s.vel_mps.iter())
            .all(|v| v.is_finite())
            && s.clock_s.is_finite();
        if finite {
            Ok(s)
        } else {
            Err(EphemerisError::Numerical(sat.to_string()))
        }
    }

    fn glonass_channel(&self, sat: SatId) -> Option<i8> {
        self.channels.get(&sat).copied()
    }
}
