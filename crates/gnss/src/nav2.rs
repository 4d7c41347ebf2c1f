//! RINEX 2 navigation files: GPS (`N`, 2.10/2.11) and GLONASS (`G`).
//!
//! Format: Gurtner and Estey, "RINEX Version 2.11", 2007, tables A3
//! (GPS) and A11 (GLONASS). A record has a fixed number of lines (GPS 8,
//! GLONASS 4); the first holds the PRN (I2), the epoch with a two-digit
//! year and the clock terms from column 23, the others four D19.12 fields
//! from column 4 — one column left of RINEX 3. The values are those of
//! RINEX 3, so the records go through the same constructors.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::glonass::GlonassEphemeris;
use crate::gps::GpsEphemeris;
use crate::nav::{push_fields, NavData, RawRecord, CLOCK_COLUMN_V3, ORBIT_COLUMN_V3};
use crate::sat::{SatId, System};
use crate::text::{calendar, col, columns, int, Lines};
use hifitime::TimeScale;

/// Lines per record (RINEX 2.11 tables A3 and A11).
const GPS_LINES: usize = 8;
const GLONASS_LINES: usize = 4;

/// Reads the records after the header into `data`.
pub(crate) fn parse_body(lines: &mut Lines<'_>, data: &mut NavData) -> Result<(), GnssError> {
    let glonass = data.header.system == 'R';
    let file = lines.file();
    while let Some((n, line)) = lines.next_line() {
        if line.trim().is_empty() {
            continue;
        }
        let prn = int(col(line, 0, 2), "PRN").map_err(|k| lines.error(n, k))?;
        let prn = u8::try_from(prn)
            .ok()
            .filter(|p| (1..=99).contains(p))
            .ok_or_else(|| lines.error(n, ErrorKind::Satellite(col(line, 0, 2).into())))?;
        if glonass {
            let raw = record(lines, n, line, SatId::glonass(prn), GLONASS_LINES)?;
            data.glonass.push(GlonassEphemeris::from_raw(&raw, file)?);
        } else {
            let raw = record(lines, n, line, SatId::gps(prn), GPS_LINES)?;
            data.gps.push(GpsEphemeris::from_raw(&raw, file)?);
        }
    }
    Ok(())
}

fn record(
    lines: &mut Lines<'_>,
    n: usize,
    first: &str,
    sat: SatId,
    count: usize,
) -> Result<RawRecord, GnssError> {
    let scale = match sat.system {
        System::Glonass => TimeScale::UTC,
        _ => TimeScale::GPST,
    };
    let yy = int(col(first, 2, 5), "year").map_err(|k| lines.error(n, k))?;
    let year = crate::obs2::full_year(yy).to_string();
    let [month, day, hour, minute, second] =
        columns(first, [(5, 8), (8, 11), (11, 14), (14, 17), (17, 22)]);
    let date = [year.as_str(), month, day, hour, minute, second];
    let epoch = calendar(date, scale).map_err(|k| lines.error(n, k))?;
    let mut fields = Vec::with_capacity(3 + 4 * (count - 1));
    push_fields(
        lines,
        n,
        first,
        &mut fields,
        CLOCK_COLUMN_V3 - 1,
        3,
        "clock field",
    )?;
    for _ in 1..count {
        let (m, line) = lines.require("a navigation record")?;
        push_fields(
            lines,
            m,
            line,
            &mut fields,
            ORBIT_COLUMN_V3 - 1,
            4,
            "orbit field",
        )?;
    }
    Ok(RawRecord {
        line: n,
        sat,
        epoch,
        fields,
    })
}
