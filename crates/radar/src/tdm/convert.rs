//! The radar measurements a TDM holds, under the TDM's own metadata.
//!
//! Used: RANGE (RANGE_UNITS km, or s = round-trip light time, converted to
//! the two-way range c·t/2) on a two-way PATH (first participant = last =
//! the station), ANGLE_1/ANGLE_2 when ANGLE_TYPE = AZEL (degrees, azimuth
//! from north towards east) at the path's receiving participant,
//! DOPPLER_INSTANTANEOUS (km/s, the range-rate) on a two-way PATH. Data lines
//! at one epoch in one segment form one measurement. Corrections are added
//! when CORRECTIONS_APPLIED is not YES. TIMETAG_REF = TRANSMIT moves the
//! time tag to reception by the round-trip light time 2·range/c. Everything
//! else is skipped with a [`SkipReason`], never silently.

use super::{DataLine, Segment, Tdm};
use crate::measurement::{Origin, RadarMeasurement, AZIMUTH, ELEVATION, RANGE, RANGE_RATE};

/// m/s in one km/s (the TDM's Doppler unit).
const MPS_PER_KMPS: f64 = 1000.0;
use ascent_core::earth::SPEED_OF_LIGHT_MPS;
use hifitime::{Duration, Epoch};
use std::sync::Arc;

/// Why a TDM data line was not turned into a radar measurement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SkipReason {
    /// A data type Ascent's radar model does not use (Doppler, frequency, …).
    UnsupportedDataType,
    /// RANGE in units Ascent cannot convert (RU needs the ranging code).
    UnsupportedRangeUnits,
    /// RANGE or DOPPLER_INSTANTANEOUS on a path that is not two-way (first
    /// participant ≠ last).
    NotTwoWayRange,
    /// ANGLE_1/ANGLE_2 with an ANGLE_TYPE other than AZEL, or none.
    UnsupportedAngleType,
    /// No PATH in the metadata: the station cannot be identified.
    NoPath,
    /// Time tag at transmission and no usable range at that epoch to move it.
    TransmitTagWithoutRange,
}

impl SkipReason {
    /// Stable snake_case code.
    pub fn code(&self) -> &'static str {
        match self {
            Self::UnsupportedDataType => "unsupported_data_type",
            Self::UnsupportedRangeUnits => "unsupported_range_units",
            Self::NotTwoWayRange => "not_two_way_range",
            Self::UnsupportedAngleType => "unsupported_angle_type",
            Self::NoPath => "no_path",
            Self::TransmitTagWithoutRange => "transmit_tag_without_range",
        }
    }
}

/// A skipped data line.
#[derive(Debug, Clone, PartialEq)]
pub struct Skipped {
    /// Its keyword.
    pub keyword: String,
    /// Its line.
    pub line: usize,
    /// Why.
    pub reason: SkipReason,
}

/// What [`Tdm::radar_measurements`] found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RadarData {
    /// The measurements, segment by segment, in order of first data line.
    pub measurements: Vec<RadarMeasurement>,
    /// Every data line not used, with the reason.
    pub skipped: Vec<Skipped>,
}

/// How one segment's metadata maps its data lines.
struct Rules<'a> {
    station: Option<&'a str>,
    two_way: bool,
    range_scale_m: Option<f64>,
    azel: bool,
    add_corrections: bool,
    transmit_tag: bool,
    correction: [f64; 4],
}

impl<'a> Rules<'a> {
    fn of(s: &'a Segment) -> Self {
        let m = &s.metadata;
        let path = m.path.as_deref();
        let station = path.and_then(|p| p.last()).and_then(|&n| m.participant(n));
        let two_way = path.is_some_and(|p| p.first() == p.last());
        let range_scale_m = match m.get("RANGE_UNITS").unwrap_or("km") {
            "km" => Some(1000.0),
            "s" => Some(0.5 * SPEED_OF_LIGHT_MPS),
            _ => None,
        };
        let num = |k: &str| m.get(k).and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0);
        Self {
            station,
            two_way,
            range_scale_m,
            azel: m.get("ANGLE_TYPE") == Some("AZEL"),
            add_corrections: m.get("CORRECTIONS_APPLIED") != Some("YES"),
            transmit_tag: m.get("TIMETAG_REF") == Some("TRANSMIT"),
            correction: [
                num("CORRECTION_RANGE"),
                num("CORRECTION_ANGLE_1"),
                num("CORRECTION_ANGLE_2"),
                num("CORRECTION_DOPPLER"),
            ],
        }
    }

    /// (component, value in m, rad or m/s) of a data line, or why it is
    /// skipped.
    fn map(&self, d: &DataLine) -> Result<(usize, f64), SkipReason> {
        let [range, angle_1, angle_2, doppler] = self.correction;
        let (k, correction) = match d.keyword.as_str() {
            "RANGE" => (RANGE, range),
            "ANGLE_1" => (AZIMUTH, angle_1),
            "ANGLE_2" => (ELEVATION, angle_2),
            "DOPPLER_INSTANTANEOUS" => (RANGE_RATE, doppler),
            _ => return Err(SkipReason::UnsupportedDataType),
        };
        if self.station.is_none() {
            return Err(SkipReason::NoPath);
        }
        let corrected = d.value
            + if self.add_corrections {
                correction
            } else {
                0.0
            };
        if k == RANGE {
            let scale = self
                .range_scale_m
                .ok_or(SkipReason::UnsupportedRangeUnits)?;
            if !self.two_way {
                return Err(SkipReason::NotTwoWayRange);
            }
            return Ok((k, corrected * scale));
        }
        if k == RANGE_RATE {
            if !self.two_way {
                return Err(SkipReason::NotTwoWayRange);
            }
            return Ok((k, corrected * MPS_PER_KMPS));
        }
        if !self.azel {
            return Err(SkipReason::UnsupportedAngleType);
        }
        Ok((k, corrected.to_radians()))
    }
}

impl Tdm {
    /// The radar measurements in this TDM, and every data line skipped;
    /// `source` names the file in the measurements' origins.
    pub fn radar_measurements(&self, source: &str) -> RadarData {
        let source: Arc<str> = source.into();
        let mut out = RadarData::default();
        for segment in &self.segments {
            segment.add_radar_measurements(&source, &mut out);
        }
        out
    }
}

impl Segment {
    /// The radar measurements of this segment alone, and its data lines
    /// skipped (what [`Tdm::radar_measurements`] gives of it).
    pub fn radar_measurements(&self, source: &str) -> RadarData {
        let mut out = RadarData::default();
        self.add_radar_measurements(&source.into(), &mut out);
        out
    }

    fn add_radar_measurements(&self, source: &Arc<str>, out: &mut RadarData) {
        let rules = Rules::of(self);
        let first = out.measurements.len();
        // (epoch, measurement index) of the measurements of this segment.
        let mut open: Vec<(Epoch, usize)> = Vec::new();
        for d in &self.data {
            let (k, value) = match rules.map(d) {
                Ok(x) => x,
                Err(reason) => {
                    out.skipped.push(Skipped {
                        keyword: d.keyword.clone(),
                        line: d.line,
                        reason,
                    });
                    continue;
                }
            };
            // Measurement `i` exists and has no value for component `k` yet.
            let free = |i: usize| {
                (out.measurements.get(i)).is_some_and(|m| m.values().get(k) == Some(&None))
            };
            let slot = open.iter().rev().find(|&&(e, i)| e == d.epoch && free(i));
            let i = match slot {
                Some(&(_, i)) => i,
                None => {
                    let origin = Origin {
                        source_name: source.clone(),
                        line: d.line,
                    };
                    let station = rules.station.unwrap_or_default();
                    out.measurements
                        .push(RadarMeasurement::new(d.epoch, station, origin));
                    open.push((d.epoch, out.measurements.len() - 1));
                    out.measurements.len() - 1
                }
            };
            // Always some: `i` was found or pushed just now.
            if let Some(m) = out.measurements.get_mut(i) {
                m.set(k, Some(value));
            }
        }
        if rules.transmit_tag {
            move_to_reception(out, first);
        }
    }
}

/// Moves transmit-tagged measurements (from index `first`) to reception;
/// those without a range cannot be moved and are skipped.
fn move_to_reception(out: &mut RadarData, first: usize) {
    let tail: Vec<RadarMeasurement> = out.measurements.drain(first..).collect();
    for mut m in tail {
        // A range past 10⁹ km (or not finite) cannot be a usable light time.
        match m.range_m.filter(|r| r.is_finite() && r.abs() < 1e12) {
            Some(r) => {
                m.epoch += Duration::from_seconds(2.0 * r / SPEED_OF_LIGHT_MPS);
                out.measurements.push(m);
            }
            None => {
                let keyword = if m.az_rad.is_some() {
                    "ANGLE_1"
                } else {
                    "ANGLE_2"
                };
                let reason = SkipReason::TransmitTagWithoutRange;
                out.skipped.push(Skipped {
                    keyword: keyword.into(),
                    line: m.origin.line,
                    reason,
                });
            }
        }
    }
}
