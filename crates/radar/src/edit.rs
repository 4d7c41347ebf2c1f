//! Stage-1 editing (paper section 6, stage 1): checks that do not depend on
//! the estimate. Every input measurement gets a [`Disposition`]: accepted,
//! or rejected with a [`RejectReason`] whose [`RejectReason::code`] is the
//! stable `reason` of the contract's `measurements_<mode>.csv`.

use crate::geometry::wrap_two_pi;
use crate::measurement::{RadarMeasurement, COMPONENT_KEYS};
use crate::station::{Station, MIN_DOCUMENTED_EL_DEG};
use ascent_core::nominal::Nominal;
use hifitime::{Duration, Epoch};
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, TAU};

/// Why a measurement was rejected at stage 1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RejectReason {
    /// The station is not in the station list.
    UnknownStation,
    /// No component present, or none the station measures.
    NoValue,
    /// A value is NaN or infinite.
    NotFinite,
    /// The time tag is outside the flight window.
    OutsideWindow,
    /// The same time tag as the station's previous measurement.
    DuplicateTime,
    /// A time tag earlier than the station's previous measurement.
    TimeNotIncreasing,
    /// Negative slant range.
    NegativeRange,
    /// Slant range past the station's maximum range.
    RangeBeyondMax,
    /// Azimuth outside [0, 2π).
    AzimuthOutOfRange,
    /// Elevation outside [−5°, 90°].
    ElevationOutOfRange,
    /// Elevation below the station's mask.
    BelowElevationMask,
    /// Range-rate faster than anything in Earth orbit
    /// ([`MAX_RANGE_RATE_MPS`]).
    RangeRateOutOfRange,
}

/// Largest range-rate magnitude accepted, m/s: escape speed at the
/// surface (11.2 km/s) with margin; nothing a station tracks to orbit
/// recedes or approaches faster.
pub const MAX_RANGE_RATE_MPS: f64 = 12_000.0;

impl RejectReason {
    /// Every reason, in check order.
    pub const ALL: [Self; 12] = [
        Self::UnknownStation,
        Self::NoValue,
        Self::NotFinite,
        Self::OutsideWindow,
        Self::DuplicateTime,
        Self::TimeNotIncreasing,
        Self::NegativeRange,
        Self::RangeBeyondMax,
        Self::AzimuthOutOfRange,
        Self::ElevationOutOfRange,
        Self::BelowElevationMask,
        Self::RangeRateOutOfRange,
    ];

    /// Stable snake_case code (a public interface: never renamed).
    pub fn code(&self) -> &'static str {
        match self {
            Self::UnknownStation => "unknown_station",
            Self::NoValue => "no_value",
            Self::NotFinite => "not_finite",
            Self::OutsideWindow => "outside_window",
            Self::DuplicateTime => "duplicate_time",
            Self::TimeNotIncreasing => "time_not_increasing",
            Self::NegativeRange => "negative_range",
            Self::RangeBeyondMax => "range_beyond_max",
            Self::AzimuthOutOfRange => "azimuth_out_of_range",
            Self::ElevationOutOfRange => "elevation_out_of_range",
            Self::BelowElevationMask => "below_elevation_mask",
            Self::RangeRateOutOfRange => "range_rate_out_of_range",
        }
    }

    /// One-line explanation for people.
    pub fn message(&self) -> &'static str {
        match self {
            Self::UnknownStation => "station not in the station list",
            Self::NoValue => "no value the station measures",
            Self::NotFinite => "a value is NaN or infinite",
            Self::OutsideWindow => "time tag outside the flight window",
            Self::DuplicateTime => "same time tag as the station's previous measurement",
            Self::TimeNotIncreasing => "time tag before the station's previous measurement",
            Self::NegativeRange => "negative range",
            Self::RangeBeyondMax => "range beyond the station's maximum",
            Self::AzimuthOutOfRange => "azimuth outside [0, 2π)",
            Self::ElevationOutOfRange => "elevation outside [-5°, 90°]",
            Self::BelowElevationMask => "elevation below the station's mask",
            Self::RangeRateOutOfRange => "range-rate beyond ±12 km/s",
        }
    }
}

impl std::fmt::Display for RejectReason {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.code(), self.message())
    }
}

/// What stage 1 decided for one measurement.
#[derive(Debug, Clone, PartialEq)]
pub enum Disposition {
    /// Passed; `unused` has a bit set for each component present in the
    /// file that the station is not configured to measure (not used).
    Accepted {
        /// Components present but not measured by the station.
        unused: u8,
    },
    /// Rejected, with the reason and the offending value in words.
    Rejected {
        /// Why.
        reason: RejectReason,
        /// The value concerned, e.g. `range_m = -5`.
        detail: String,
    },
}

impl Disposition {
    /// Whether the measurement goes on to the filter.
    pub fn is_accepted(&self) -> bool {
        matches!(self, Self::Accepted { .. })
    }
}

/// The time window measurements must fall in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlightWindow {
    /// First allowed time tag.
    pub start: Epoch,
    /// Last allowed time tag.
    pub end: Epoch,
}

impl FlightWindow {
    /// The nominal trajectory's span.
    pub fn of_nominal(nominal: &Nominal) -> Self {
        let (t0, t1) = nominal.span_s();
        Self {
            start: nominal.liftoff() + Duration::from_seconds(t0),
            end: nominal.liftoff() + Duration::from_seconds(t1),
        }
    }
}

fn reject(reason: RejectReason, detail: String) -> Disposition {
    Disposition::Rejected { reason, detail }
}

/// Checks the values of one measurement against their documented ranges
/// and the station's limits.
fn check_values(m: &RadarMeasurement, s: &Station) -> Result<(), Disposition> {
    use RejectReason::*;
    if let Some(r) = m.range_m {
        if r < 0.0 {
            return Err(reject(NegativeRange, format!("range_m = {r}")));
        }
        if s.max_range_m.is_some_and(|max| r > max) {
            return Err(reject(
                RangeBeyondMax,
                format!("range_m = {r} > {:?}", s.max_range_m),
            ));
        }
    }
    if let Some(a) = m.az_rad {
        if !(0.0..TAU).contains(&a) {
            return Err(reject(AzimuthOutOfRange, format!("az_rad = {a}")));
        }
    }
    if let Some(e) = m.el_rad {
        if !(MIN_DOCUMENTED_EL_DEG.to_radians()..=FRAC_PI_2).contains(&e) {
            return Err(reject(ElevationOutOfRange, format!("el_rad = {e}")));
        }
        if e < s.min_el_deg.to_radians() {
            let detail = format!("el = {:.3}° < {}°", e.to_degrees(), s.min_el_deg);
            return Err(reject(BelowElevationMask, detail));
        }
    }
    if let Some(rr) = m.range_rate_mps {
        if rr.abs() > MAX_RANGE_RATE_MPS {
            return Err(reject(
                RangeRateOutOfRange,
                format!("range_rate_mps = {rr}"),
            ));
        }
    }
    Ok(())
}

/// Stage-1 editing of a batch, in input order: one disposition per input
/// measurement, index for index. Time order is checked per station against
/// the latest time tag that passed the window check.
pub fn edit_stage1(
    measurements: &[RadarMeasurement],
    stations: &[Station],
    window: &FlightWindow,
) -> Vec<Disposition> {
    let by_name: HashMap<&str, &Station> = stations.iter().map(|s| (s.name.as_str(), s)).collect();
    let mut last: HashMap<&str, Epoch> = HashMap::new();
    measurements
        .iter()
        .map(|m| {
            let Some(station) = by_name.get(m.station.as_str()) else {
                return reject(
                    RejectReason::UnknownStation,
                    format!("station {:?}", m.station),
                );
            };
            edit_one(m, station, window, &mut last).unwrap_or_else(|d| d)
        })
        .collect()
}

fn edit_one<'a>(
    m: &'a RadarMeasurement,
    s: &Station,
    window: &FlightWindow,
    last: &mut HashMap<&'a str, Epoch>,
) -> Result<Disposition, Disposition> {
    use RejectReason::*;
    let accepted = check_measurement(m, s, window);
    if !accepted.is_accepted() {
        return Err(accepted);
    }
    if let Some(&prev) = last.get(m.station.as_str()) {
        if m.epoch == prev {
            return Err(reject(DuplicateTime, format!("{}", m.epoch)));
        }
        if m.epoch < prev {
            return Err(reject(TimeNotIncreasing, format!("{} < {prev}", m.epoch)));
        }
    }
    last.insert(m.station.as_str(), m.epoch);
    Ok(accepted)
}

/// Stage-1 checks of one measurement that need no history: finite values,
/// something the station measures, the flight window and the documented
/// ranges. Time order across a station's measurements is the caller's
/// (see [`edit_stage1`] for a batch); a streaming pipeline keeps it itself.
pub fn check_measurement(m: &RadarMeasurement, s: &Station, window: &FlightWindow) -> Disposition {
    match check_present(m, s) {
        Err(d) => d,
        Ok(_) if m.epoch < window.start || m.epoch > window.end => {
            reject(RejectReason::OutsideWindow, format!("{}", m.epoch))
        }
        Ok(_) => check_station_values(m, s),
    }
}

/// The checks of [`check_measurement`] but the flight window, for a
/// pipeline that judges every sensor's time tags itself
/// ([`crate::sensor::RadarSensor`]).
pub fn check_station_values(m: &RadarMeasurement, s: &Station) -> Disposition {
    let present = check_present(m, s);
    match present.and_then(|used| check_values(m, s).map(|()| used)) {
        Ok(used) => Disposition::Accepted {
            unused: m.present_mask() & !used,
        },
        Err(d) => d,
    }
}

/// Finite values, and at least one the station measures: the mask of
/// those used.
fn check_present(m: &RadarMeasurement, s: &Station) -> Result<u8, Disposition> {
    use RejectReason::*;
    let present = m.present_mask();
    let used = present & s.measures.mask();
    for (v, name) in m.values().iter().zip(COMPONENT_KEYS) {
        if let Some(v) = v.filter(|v| !v.is_finite()) {
            return Err(reject(NotFinite, format!("{name} = {v}")));
        }
    }
    if used == 0 {
        let detail = format!(
            "present {present:03b}, station measures {}",
            s.measures.to_text()
        );
        return Err(reject(NoValue, detail));
    }
    Ok(used)
}

/// An azimuth reading brought into [0, 2π) (e.g. −10° → 350°), for
/// sources that use another convention; stage 1 rejects unwrapped ones.
pub fn normalize_azimuth(az_rad: f64) -> f64 {
    wrap_two_pi(az_rad)
}

#[cfg(test)]
#[path = "edit_tests.rs"]
mod tests;
