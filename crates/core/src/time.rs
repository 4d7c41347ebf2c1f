//! Time scales at the edges of Ascent.
//!
//! Inside, every instant is a hifitime [`Epoch`] kept in GPST (or TAI):
//! differences of UTC epochs across a leap second would be wrong by a second.
//! At the edges Ascent also accepts GLONASS system time and Moscow decree
//! time, both UTC + 3 h (GLONASS ICD 5.1, section 3.3.3), the scale of the
//! paper's launch times.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use hifitime::{Duration, Epoch, TimeScale};
use std::str::FromStr;
use thiserror::Error;

/// Offset of GLONASS system time and of Moscow decree time from UTC, s.
pub const MOSCOW_OFFSET_FROM_UTC_S: f64 = 3.0 * 3600.0;

/// An epoch string that could not be read.
#[derive(Debug, Error, Clone, PartialEq)]
#[error("cannot read epoch {text:?}: {reason}")]
pub struct EpochError {
    /// The text as given.
    pub text: String,
    /// Why it was refused.
    pub reason: String,
}

/// Scale names accepted after the date that hifitime does not know itself.
const UTC_PLUS_3H: [&str; 4] = ["GLONASST", "GLST", "MSK", "MSD"];

/// Parses an ISO 8601 epoch with a time-scale suffix (`UTC`, `GPST`, `TAI`,
/// `TT`, `GST`, `BDT`, or `GLONASST`/`MSK` for UTC + 3 h) and returns it in
/// GPST. With no suffix the epoch is taken as UTC, as hifitime does.
/// Only calendar dates with a four-digit year: hifitime's numeric forms
/// (`JD …`, `MJD …`, `SEC …`) are refused, as they panic inside hifitime on
/// a non-finite number. Fractional seconds beyond nanoseconds (more than
/// nine digits, which overflow hifitime's parser) are cut to nanoseconds.
///
/// ```
/// use ascent_core::time::parse_epoch;
/// let msk = parse_epoch("1998-01-29T19:33:42 MSK").unwrap();
/// let utc = parse_epoch("1998-01-29T16:33:42 UTC").unwrap();
/// assert_eq!(msk, utc);
/// ```
pub fn parse_epoch(text: &str) -> Result<Epoch, EpochError> {
    let trimmed = text.trim();
    let fail = |reason: String| EpochError {
        text: text.to_string(),
        reason,
    };
    // hifitime reads the year as the leading run of numeric characters.
    let year: String = trimmed.chars().take_while(|c| c.is_numeric()).collect();
    if !(year.len() == 4 && year.bytes().all(|b| b.is_ascii_digit())) {
        return Err(fail(
            "not an ISO 8601 date with a four-digit year (want e.g. 2024-03-20T12:00:00 UTC)"
                .into(),
        ));
    }
    let cut = cut_fraction(trimmed);
    let trimmed = cut.as_str();
    let (body, suffix) = match trimmed.rsplit_once(' ') {
        Some((b, s)) => (b.trim(), s.trim()),
        None => (trimmed, ""),
    };
    let epoch = if UTC_PLUS_3H.contains(&suffix.to_ascii_uppercase().as_str()) {
        let utc = Epoch::from_str(&format!("{body} UTC")).map_err(|e| fail(e.to_string()))?;
        utc - Duration::from_seconds(MOSCOW_OFFSET_FROM_UTC_S)
    } else {
        Epoch::from_str(trimmed).map_err(|e| fail(e.to_string()))?
    };
    Ok(to_gpst(epoch))
}

/// Most digits of fractional seconds hifitime's parser takes (nanoseconds).
const MAX_FRACTION_DIGITS: usize = 9;

/// `text` with every run of digits after a `.` cut to
/// [`MAX_FRACTION_DIGITS`] (truncation, at most 1 ns).
fn cut_fraction(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut digits: Option<usize> = None;
    for c in text.chars() {
        match digits {
            Some(n) if c.is_ascii_digit() => {
                if n < MAX_FRACTION_DIGITS {
                    out.push(c);
                }
                digits = Some(n + 1);
                continue;
            }
            _ => digits = None,
        }
        if c == '.' {
            digits = Some(0);
        }
        out.push(c);
    }
    out
}

/// The same instant, labelled in GPST.
pub fn to_gpst(epoch: Epoch) -> Epoch {
    epoch.to_time_scale(TimeScale::GPST)
}

/// GLONASS system time (UTC + 3 h) of an instant, as a "UTC" calendar
/// reading shifted by three hours: the form GLONASS ephemerides give tb in.
pub fn glonass_calendar(epoch: Epoch) -> Epoch {
    epoch.to_time_scale(TimeScale::UTC) + Duration::from_seconds(MOSCOW_OFFSET_FROM_UTC_S)
}

/// The instant whose GLONASS system time reads as the given UTC-labelled epoch.
pub fn from_glonass_calendar(reading: Epoch) -> Epoch {
    to_gpst(
        reading.to_time_scale(TimeScale::UTC) - Duration::from_seconds(MOSCOW_OFFSET_FROM_UTC_S),
    )
}

/// ISO 8601 text of an epoch in GPST, e.g. `2020-06-25T06:00:00 GPST`.
pub fn format_gpst(epoch: Epoch) -> String {
    epoch.to_gregorian_str(TimeScale::GPST)
}

/// Seconds from `from` to `to` (scale-independent: hifitime counts TAI).
/// Two epochs of one continuous time scale (GPST inside Ascent) are
/// subtracted directly, without hifitime's scale conversion: hot paths call
/// this. UTC, with its leap seconds, always goes through the conversion.
pub fn seconds_between(from: Epoch, to: Epoch) -> f64 {
    if from.time_scale == to.time_scale && from.time_scale != TimeScale::UTC {
        (to.duration - from.duration).to_seconds()
    } else {
        (to - from).to_seconds()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gpst_is_utc_plus_18_s_in_2020() {
        // IERS Bulletin C: TAI − UTC = 37 s since 2017; GPST = TAI − 19 s.
        let utc = parse_epoch("2020-06-25T00:00:00 UTC").unwrap();
        let gps = parse_epoch("2020-06-25T00:00:18 GPST").unwrap();
        assert_eq!(utc, gps);
        assert_eq!(format_gpst(utc), "2020-06-25T00:00:18 GPST");
    }

    #[test]
    fn seconds_between_agrees_within_and_across_time_scales() {
        let a = parse_epoch("2020-06-25T00:00:00 GPST").unwrap();
        let b = a + Duration::from_seconds(12.25);
        assert_eq!(seconds_between(a, b), 12.25);
        let b_utc = b.to_time_scale(TimeScale::UTC);
        assert_eq!(b_utc.time_scale, TimeScale::UTC);
        assert!((seconds_between(a, b_utc) - 12.25).abs() < 1e-9);
        assert!((seconds_between(b_utc, a) + 12.25).abs() < 1e-9);
        // Across the 2016 leap second, both ends in UTC.
        let before = parse_epoch("2016-12-31T23:59:59 UTC").unwrap();
        let after = parse_epoch("2017-01-01T00:00:00 UTC").unwrap();
        let (u0, u1) = (
            before.to_time_scale(TimeScale::UTC),
            after.to_time_scale(TimeScale::UTC),
        );
        assert_eq!(seconds_between(u0, u1), 2.0);
    }

    #[test]
    fn difference_across_the_2016_leap_second() {
        // 2016-12-31T23:59:60 UTC was inserted: 00:00:00 minus 23:59:59 is 2 s.
        let a = parse_epoch("2016-12-31T23:59:59 UTC").unwrap();
        let b = parse_epoch("2017-01-01T00:00:00 UTC").unwrap();
        assert!((seconds_between(a, b) - 2.0).abs() < 1e-9);
    }

    #[test]
    fn moscow_and_glonass_times_are_utc_plus_three_hours() {
        let utc = parse_epoch("1998-01-29T16:33:42 UTC").unwrap();
        assert_eq!(parse_epoch("1998-01-29T19:33:42 MSK").unwrap(), utc);
        assert_eq!(parse_epoch("1998-01-29T19:33:42 GLONASST").unwrap(), utc);
        let reading = glonass_calendar(utc);
        assert_eq!(from_glonass_calendar(reading), utc);
    }

    #[test]
    fn garbage_is_an_error_not_a_panic() {
        for bad in [
            "",
            "yesterday",
            "2020-13-45T99:99:99 UTC",
            "2020-06-25T00:00:00 MARS",
        ] {
            assert!(parse_epoch(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn numeric_epoch_forms_are_refused_not_a_panic() {
        // Found by cargo fuzz (target radar_csv, 2026-12-14): hifitime's
        // `JD`/`MJD`/`SEC` forms panic on a non-finite number.
        for bad in [
            "JD 19e23018UTC",
            "JD 1e400 UTC",
            "MJD inf UTC",
            "SEC NaN TAI",
            "SEC 1e999 GPST",
            "JD 1e400 MSK",
            "JD 2451545.0 UTC",
        ] {
            let e = parse_epoch(bad).unwrap_err();
            assert!(e.reason.contains("ISO 8601"), "{bad}: {e}");
        }
    }

    #[test]
    fn long_fractions_are_cut_to_nanoseconds_not_a_panic() {
        // Found by cargo fuzz (target opm, 2026-12-14): ten or more digits
        // of fractional seconds overflow hifitime's Gregorian parser.
        let cut = parse_epoch("5999-12-18T14:28:15.110000000 UTC").unwrap();
        assert_eq!(parse_epoch("5999-12-18T14:28:15.1100000007 UTC"), Ok(cut));
        let ns = parse_epoch("2020-06-25T00:00:00.123456789 GPST").unwrap();
        for long in [
            "2020-06-25T00:00:00.1234567890 GPST",
            "2020-06-25T00:00:00.123456789999999999999999 GPST",
        ] {
            assert_eq!(parse_epoch(long), Ok(ns), "{long}");
        }
        let msk = parse_epoch("1998-01-29T19:33:42.0000000001 MSK").unwrap();
        assert_eq!(msk, parse_epoch("1998-01-29T16:33:42 UTC").unwrap());
    }

    #[test]
    fn years_must_have_four_digits() {
        for bad in [
            "20200-01-01T00:00:00 UTC",
            "2147483647-01-01T00:00:00 UTC",
            "99999999999-01-01T00:00:00 UTC",
            "202-01-01T00:00:00 UTC",
        ] {
            let e = parse_epoch(bad).unwrap_err();
            assert!(e.reason.contains("ISO 8601"), "{bad}: {e}");
        }
    }
}
