//! Broadcast ephemerides by satellite, and the choice of record for an
//! instant: the newest healthy record whose validity interval covers it.

use crate::error::EphemerisError;
use crate::galileo::{GalileoEphemeris, GalileoMessage};
use crate::glonass::GlonassEphemeris;
use crate::gps::GpsEphemeris;
use crate::nav::{Klobuchar, NavData};
use crate::sat::SatId;
use crate::state::SatState;
use hifitime::{Duration, Epoch};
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

    /// When the record is usable at all, the interval around its reference
    /// time it is valid in, s (see each system's `validity_s`).
    pub fn validity_s(&self) -> Option<(f64, f64)> {
        match self {
            Self::Gps(e) => e.validity_s(),
            Self::Glonass(e) => e.validity_s(),
            Self::Galileo(e) => e.validity_s(),
        }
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

/// Whether `offset` from a record's reference time lies in its validity
/// interval (`None`: the record is not usable).
pub(crate) fn within(validity_s: Option<(f64, f64)>, offset: Duration) -> bool {
    validity_s.is_some_and(|(from_s, to_s)| (from_s..=to_s).contains(&offset.to_seconds()))
}

/// Margin of a satellite's span of validity, s: more than a leap second
/// between a UTC reference time and the instant asked, and the rounding of
/// TAI seconds as f64 (≈ 0.5 µs).
const SPAN_MARGIN_S: f64 = 2.0;

/// Broadcast ephemerides of GPS, GLONASS and Galileo, by satellite.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Broadcast {
    records: BTreeMap<SatId, Vec<Record>>,
    /// Per satellite, the intervals its usable records are valid in, as
    /// TAI seconds widened by [`SPAN_MARGIN_S`], merged and in order:
    /// outside them no record is valid, which [`Broadcast::select`] then
    /// says without comparing instants record by record (a daily file of
    /// one station has no record of half the satellites for a given ten
    /// minutes).
    spans: BTreeMap<SatId, Vec<(f64, f64)>>,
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
        b.spans = b
            .records
            .iter()
            .map(|(sat, list)| (*sat, usable_spans_tai_s(list)))
            .collect();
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
        let spans = self.spans.get(&sat)?;
        let tai_s = t.to_tai_seconds();
        // The last span starting at or before t must reach t.
        let after = spans.partition_point(|span| span.0 <= tai_s);
        if !after.checked_sub(1).is_some_and(|i| spans[i].1 >= tai_s) {
            return None;
        }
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

/// The intervals the usable `records` are valid in, as TAI seconds widened
/// by [`SPAN_MARGIN_S`], overlapping ones merged, in order.
fn usable_spans_tai_s(records: &[Record]) -> Vec<(f64, f64)> {
    let mut spans: Vec<(f64, f64)> = records
        .iter()
        .filter_map(|r| {
            let (from_s, to_s) = r.validity_s()?;
            let at = r.reference().to_tai_seconds();
            Some((at + from_s - SPAN_MARGIN_S, at + to_s + SPAN_MARGIN_S))
        })
        .collect();
    spans.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut merged: Vec<(f64, f64)> = Vec::with_capacity(spans.len());
    for span in spans {
        match merged.last_mut() {
            Some(last) if span.0 <= last.1 => last.1 = last.1.max(span.1),
            _ => merged.push(span),
        }
    }
    merged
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
