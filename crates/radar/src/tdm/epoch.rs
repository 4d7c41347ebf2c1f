//! CCSDS time codes as TDMs use them: `YYYY-MM-DDThh:mm:ss[.d…][Z]` and the
//! day-of-year form `YYYY-DDDThh:mm:ss[.d…][Z]` (CCSDS 503.0-B-1, 4.3.9 and
//! CCSDS 301.0-B ASCII time codes A and B), in the segment's time system.

use hifitime::{Epoch, TimeScale};

/// The TDM time systems Ascent converts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeSystem {
    /// Coordinated Universal Time.
    Utc,
    /// GPS time.
    Gps,
    /// International Atomic Time.
    Tai,
    /// Terrestrial Time.
    Tt,
}

impl TimeSystem {
    /// From the TDM's TIME_SYSTEM value.
    pub fn parse(text: &str) -> Option<Self> {
        match text.trim() {
            "UTC" => Some(Self::Utc),
            "GPS" => Some(Self::Gps),
            "TAI" => Some(Self::Tai),
            "TT" => Some(Self::Tt),
            _ => None,
        }
    }

    /// The TDM's TIME_SYSTEM value.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Utc => "UTC",
            Self::Gps => "GPS",
            Self::Tai => "TAI",
            Self::Tt => "TT",
        }
    }

    /// The hifitime scale.
    pub fn scale(&self) -> TimeScale {
        match self {
            Self::Utc => TimeScale::UTC,
            Self::Gps => TimeScale::GPST,
            Self::Tai => TimeScale::TAI,
            Self::Tt => TimeScale::TT,
        }
    }
}

/// Cumulative days before each month, common year.
const DAYS_BEFORE_MONTH: [u16; 12] = [0, 31, 59, 90, 120, 151, 181, 212, 243, 273, 304, 334];

fn is_leap(year: i32) -> bool {
    (year % 4 == 0 && year % 100 != 0) || year % 400 == 0
}

/// Month and day of a day of year, or `None` past the year's end.
fn month_day(year: i32, doy: u16) -> Option<(u8, u8)> {
    let leap = u16::from(is_leap(year));
    let days_in_year = 365 + leap;
    if doy == 0 || doy > days_in_year {
        return None;
    }
    let (month, before) = (1..=12u8)
        .zip(DAYS_BEFORE_MONTH)
        .map(|(m, before)| (m, before + if m > 2 { leap } else { 0 }))
        .rev()
        .find(|&(_, before)| doy > before)?;
    Some((month, u8::try_from(doy - before).ok()?))
}

fn digits<T: std::str::FromStr>(text: &str, len: usize) -> Option<T> {
    if text.len() == len && text.bytes().all(|b| b.is_ascii_digit()) {
        text.parse().ok()
    } else {
        None
    }
}

/// Why a TDM epoch cannot be read.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TdmEpochError {
    /// Neither the calendar nor the day-of-year form.
    #[error("expected YYYY-MM-DDThh:mm:ss[.fff] or YYYY-DDDThh:mm:ss[.fff], got {0:?}")]
    Form(String),
    /// A day of year past the year's end (or 0).
    #[error("day of year {doy} does not exist in {year}")]
    DayOfYear {
        /// The day given.
        doy: u16,
        /// Its year.
        year: i32,
    },
    /// More than nanosecond digits that are not zeros.
    #[error("fraction of a second {0:?}: at most 9 digits (ns)")]
    Fraction(String),
    /// An hour, minute or second out of range.
    #[error("time of day {0:?} out of range")]
    TimeOfDay(String),
    /// A date the calendar has not (hifitime's reason).
    #[error("{text:?}: {reason}")]
    Calendar {
        /// The epoch as given.
        text: String,
        /// Why.
        reason: String,
    },
}

/// Parses a TDM epoch in `system`.
pub fn parse_tdm_epoch(text: &str, system: TimeSystem) -> Result<Epoch, TdmEpochError> {
    let t = text.trim();
    let t = t.strip_suffix('Z').unwrap_or(t);
    let bad = || TdmEpochError::Form(t.to_string());
    let (date, time) = t.split_once('T').ok_or_else(bad)?;
    let (year_text, rest) = date.split_once('-').ok_or_else(bad)?;
    let year: i32 = digits(year_text, 4).ok_or_else(bad)?;
    let (month, day) = match rest.split_once('-') {
        Some((m, d)) => (digits(m, 2).ok_or_else(bad)?, digits(d, 2).ok_or_else(bad)?),
        None => {
            let doy: u16 = digits(rest, 3).ok_or_else(bad)?;
            month_day(year, doy).ok_or(TdmEpochError::DayOfYear { doy, year })?
        }
    };
    let mut hms = time.splitn(3, ':');
    let hour: u8 = hms.next().and_then(|h| digits(h, 2)).ok_or_else(bad)?;
    let minute: u8 = hms.next().and_then(|m| digits(m, 2)).ok_or_else(bad)?;
    let sec_text = hms.next().ok_or_else(bad)?;
    let (whole, frac) = sec_text.split_once('.').unwrap_or((sec_text, ""));
    let second: u8 = digits(whole, 2).ok_or_else(bad)?;
    // All ASCII digits, so byte 9 is digit 10.
    if !frac.bytes().all(|b| b.is_ascii_digit())
        || frac
            .get(9..)
            .is_some_and(|tail| !tail.bytes().all(|b| b == b'0'))
    {
        return Err(TdmEpochError::Fraction(frac.to_string()));
    }
    let frac9 = format!("{:0<9}", frac.get(..9).unwrap_or(frac));
    let nanos: u32 = frac9.parse().map_err(|_| bad())?;
    if hour > 23 || minute > 59 || second > 60 {
        return Err(TdmEpochError::TimeOfDay(time.to_string()));
    }
    Epoch::maybe_from_gregorian(
        year,
        month,
        day,
        hour,
        minute,
        second,
        nanos,
        system.scale(),
    )
    .map_err(|e| TdmEpochError::Calendar {
        text: t.to_string(),
        reason: e.to_string(),
    })
}

/// Formats an epoch as the TDM calendar form in `system`, to the nanosecond.
pub fn format_tdm_epoch(epoch: Epoch, system: TimeSystem) -> String {
    let (y, mo, d, h, mi, s, ns) = epoch.to_gregorian(system.scale());
    format!("{y:04}-{mo:02}-{d:02}T{h:02}:{mi:02}:{s:02}.{ns:09}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use ascent_core::time::parse_epoch;
    use hifitime::Duration;

    #[test]
    fn day_of_year_and_calendar_agree() {
        // 2005 day 159 is 8 June (2005 is a common year: 31+28+31+30+31 = 151).
        let a = parse_tdm_epoch("2005-159T17:41:00", TimeSystem::Utc).unwrap();
        let b = parse_tdm_epoch("2005-06-08T17:41:00.000", TimeSystem::Utc).unwrap();
        assert_eq!(a, b);
        assert_eq!(a, parse_epoch("2005-06-08T17:41:00 UTC").unwrap());
        // Leap year: 2024 day 60 is 29 February, day 366 is 31 December.
        let c = parse_tdm_epoch("2024-060T00:00:00Z", TimeSystem::Utc).unwrap();
        assert_eq!(c, parse_epoch("2024-02-29T00:00:00 UTC").unwrap());
        assert!(parse_tdm_epoch("2024-366T00:00:00", TimeSystem::Utc).is_ok());
        assert!(parse_tdm_epoch("2023-366T00:00:00", TimeSystem::Utc).is_err());
    }

    #[test]
    fn every_day_of_year_is_the_calendar_day() {
        for (year, days) in [(2023, 365), (2024, 366)] {
            let jan1 = parse_epoch(&format!("{year}-01-01T00:00:00 UTC")).unwrap();
            for doy in 1..=days {
                let e = parse_tdm_epoch(&format!("{year}-{doy:03}T00:00:00"), TimeSystem::Utc);
                let expected = jan1 + Duration::from_days(f64::from(doy - 1));
                assert_eq!(e.unwrap(), expected, "{year} day {doy}");
            }
            let past = format!("{year}-{:03}T00:00:00", days + 1);
            assert!(parse_tdm_epoch(&past, TimeSystem::Utc).is_err(), "{past}");
        }
    }

    #[test]
    fn time_systems_and_fractions() {
        let gps = parse_tdm_epoch("2020-06-25T00:00:18.5", TimeSystem::Gps).unwrap();
        let utc = parse_tdm_epoch("2020-06-25T00:00:00.500000000", TimeSystem::Utc).unwrap();
        assert_eq!(gps, utc);
        let tai = parse_tdm_epoch("2020-06-25T00:00:37.5", TimeSystem::Tai).unwrap();
        assert_eq!(tai, utc);
        for bad in [
            "",
            "2020-06-25",
            "2020-6-25T00:00:00",
            "2020-06-25T24:00:00",
            "2020-06-25T00:00:00.1234567891",
            "2020-06-25T00:00:0x",
            "２０２０-06-25T00:00:00",
        ] {
            assert!(parse_tdm_epoch(bad, TimeSystem::Utc).is_err(), "{bad}");
        }
        // Digits past the ninth are accepted when zero.
        let ns = parse_tdm_epoch("2020-06-25T00:00:00.123456789000", TimeSystem::Utc).unwrap();
        let e = parse_tdm_epoch("2020-06-25T00:00:00.123456789", TimeSystem::Utc).unwrap();
        assert_eq!(ns, e);
        let e = parse_tdm_epoch("1998-06-10T00:57:37.125", TimeSystem::Utc).unwrap();
        assert_eq!(
            format_tdm_epoch(e, TimeSystem::Utc),
            "1998-06-10T00:57:37.125000000"
        );
    }
}
