//! RINEX 3 navigation files (3.00–3.05; RINEX 2 in [`crate::nav2`]): GPS
//! LNAV, GLONASS and Galileo records are kept; records of other systems
//! are skipped whole; mixed files are fine.
//!
//! Records are split on layout, not on a per-version line count: a record
//! starts with a satellite id in column 1 and goes on with lines that start
//! with blanks. GPS and Galileo records must have 8 lines, GLONASS 4
//! (≤ 3.04) or 5 (3.05, with the extra status line).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::galileo::GalileoEphemeris;
use crate::glonass::GlonassEphemeris;
use crate::gps::GpsEphemeris;
use crate::sat::{SatId, System};
use crate::text::{calendar, col, columns, int, label, real, Lines};
use hifitime::{Epoch, TimeScale};
use std::collections::BTreeMap;
use std::path::Path;

/// Klobuchar ionosphere coefficients from the header (`GPSA`, `GPSB`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Klobuchar {
    /// α0..α3: s, s/semicircle, s/semicircle², s/semicircle³.
    pub alpha: [f64; 4],
    /// β0..β3: s, s/semicircle, s/semicircle², s/semicircle³.
    pub beta: [f64; 4],
}

/// What the header of a navigation file says that Ascent uses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NavHeader {
    /// Format version, e.g. 3.05.
    pub version: f64,
    /// Satellite system letter of the file (`M` for mixed).
    pub system: char,
    /// GPS Klobuchar coefficients, when both `GPSA` and `GPSB` are given.
    pub klobuchar: Option<Klobuchar>,
    /// `LEAP SECONDS` (GPST − UTC), when given.
    pub leap_seconds: Option<i64>,
}

/// The content of a navigation file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct NavData {
    /// Header values.
    pub header: NavHeader,
    /// GPS LNAV ephemerides, in file order.
    pub gps: Vec<GpsEphemeris>,
    /// GLONASS ephemerides, in file order.
    pub glonass: Vec<GlonassEphemeris>,
    /// Galileo ephemerides (I/NAV and F/NAV), in file order.
    pub galileo: Vec<GalileoEphemeris>,
    /// Records skipped, by system.
    pub skipped: BTreeMap<System, usize>,
}

/// One record as read: its first line number, satellite, epoch fields and
/// the numbers (three on the first line, four on each of the others).
pub(crate) struct RawRecord {
    /// Line number of the record's first line.
    pub line: usize,
    /// The satellite.
    pub sat: SatId,
    /// Epoch as written (time scale chosen by the caller).
    pub epoch: Epoch,
    /// The numbers, blank fields as `None`.
    pub fields: Vec<Option<f64>>,
}

impl RawRecord {
    /// Number of lines the record had.
    pub fn lines(&self) -> usize {
        1 + (self.fields.len() - 3) / 4
    }

    /// Line on which field `i` was.
    pub fn line_of(&self, i: usize) -> usize {
        if i < 3 {
            self.line
        } else {
            self.line + 1 + (i - 3) / 4
        }
    }

    /// Required field `i`.
    pub fn get(&self, i: usize, name: &'static str, file: &str) -> Result<f64, GnssError> {
        self.fields
            .get(i)
            .copied()
            .flatten()
            .ok_or_else(|| GnssError::at(file, self.line_of(i), ErrorKind::Missing(name)))
    }
}

/// Reads a navigation file from disk (`.gz` or plain).
pub fn read_nav(path: &Path) -> Result<NavData, GnssError> {
    let text = crate::text::read_path(path)?;
    parse_nav(&path.display().to_string(), &text)
}

/// Parses the text of a navigation file (RINEX 3, or RINEX 2 GPS `N` /
/// GLONASS `G`); `file` names it in errors.
pub fn parse_nav(file: &str, text: &str) -> Result<NavData, GnssError> {
    let mut lines = Lines::new(file, text);
    let header = parse_header(&mut lines)?;
    let mut data = NavData {
        header,
        ..NavData::default()
    };
    if data.header.version < 3.0 {
        crate::nav2::parse_body(&mut lines, &mut data)?;
        return finish(&lines, data);
    }
    while let Some((n, line)) = lines.next_line() {
        if line.trim().is_empty() {
            continue;
        }
        let sat = col(line, 0, 3);
        let sat = SatId::parse(sat)
            .filter(|_| !line.starts_with(' '))
            .ok_or_else(|| lines.error(n, ErrorKind::Satellite(sat.to_string())))?;
        match sat.system {
            System::Gps => data.gps.push(GpsEphemeris::from_raw(
                &read_record(&mut lines, n, line, sat, TimeScale::GPST)?,
                file,
            )?),
            System::Glonass => {
                let raw = read_record(&mut lines, n, line, sat, TimeScale::UTC)?;
                data.glonass.push(GlonassEphemeris::from_raw(&raw, file)?);
            }
            System::Galileo => {
                let raw = read_record(&mut lines, n, line, sat, TimeScale::GST)?;
                data.galileo.push(GalileoEphemeris::from_raw(&raw, file)?);
            }
            other => {
                skip_continuation(&mut lines);
                *data.skipped.entry(other).or_default() += 1;
            }
        }
    }
    finish(&lines, data)
}

fn finish(lines: &Lines<'_>, data: NavData) -> Result<NavData, GnssError> {
    let kept = data.gps.len() + data.glonass.len() + data.galileo.len();
    if kept == 0 && data.skipped.is_empty() {
        return Err(lines.error(lines.line(), ErrorKind::NoRecords("navigation records")));
    }
    Ok(data)
}

fn skip_continuation(lines: &mut Lines<'_>) {
    while lines.peek().is_some_and(|l| l.starts_with(' ')) {
        lines.next_line();
    }
}

/// First column of the clock fields of a RINEX 3 record's first line and
/// of the orbit fields of its other lines (RINEX 2: one less).
pub(crate) const CLOCK_COLUMN_V3: usize = 23;
/// See [`CLOCK_COLUMN_V3`].
pub(crate) const ORBIT_COLUMN_V3: usize = 4;
/// Width of a navigation field (D19.12).
const FIELD_WIDTH: usize = 19;

/// Reads `count` D19.12 fields of line `m` from column `start` into
/// `fields` (blank: `None`); a line beyond 80 columns is an error.
pub(crate) fn push_fields(
    lines: &Lines<'_>,
    m: usize,
    line: &str,
    fields: &mut Vec<Option<f64>>,
    start: usize,
    count: usize,
    what: &'static str,
) -> Result<(), GnssError> {
    if line.len() > 80 {
        return Err(lines.error(m, ErrorKind::Range("line longer than 80 columns".into())));
    }
    for k in 0..count {
        let at = start + FIELD_WIDTH * k;
        fields.push(real(col(line, at, at + FIELD_WIDTH), what).map_err(|e| lines.error(m, e))?);
    }
    Ok(())
}

fn read_record(
    lines: &mut Lines<'_>,
    n: usize,
    first: &str,
    sat: SatId,
    scale: TimeScale,
) -> Result<RawRecord, GnssError> {
    let fields6 = columns(
        first,
        [(4, 8), (9, 11), (12, 14), (15, 17), (18, 20), (21, 23)],
    );
    let epoch = calendar(fields6, scale).map_err(|k| lines.error(n, k))?;
    let mut fields = Vec::with_capacity(31);
    push_fields(
        lines,
        n,
        first,
        &mut fields,
        CLOCK_COLUMN_V3,
        3,
        "clock field",
    )?;
    while lines.peek().is_some_and(|l| l.starts_with(' ')) {
        let Some((m, line)) = lines.next_line() else {
            break;
        };
        push_fields(
            lines,
            m,
            line,
            &mut fields,
            ORBIT_COLUMN_V3,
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

fn parse_header(lines: &mut Lines<'_>) -> Result<NavHeader, GnssError> {
    let (n, first) = lines.require("the header")?;
    let found = || {
        first
            .chars()
            .take(60)
            .collect::<String>()
            .trim()
            .to_string()
    };
    let version = real(col(first, 0, 9), "version")
        .ok()
        .flatten()
        .unwrap_or(0.0);
    // RINEX 2 names GLONASS navigation `G` in the type column, RINEX 3 `N`.
    let kind = col(first, 20, 21);
    let v2_glonass = version < 3.0 && kind == "G";
    if label(first) != "RINEX VERSION / TYPE" || (kind != "N" && !v2_glonass) {
        return Err(lines.error(
            n,
            ErrorKind::WrongType {
                expected: "RINEX navigation",
                found: found(),
            },
        ));
    }
    if !(2.0..4.0).contains(&version) {
        return Err(lines.error(n, ErrorKind::Version(col(first, 0, 9).trim().to_string())));
    }
    let system = match (version < 3.0, v2_glonass) {
        (true, true) => 'R',
        (true, false) => 'G',
        (false, _) => col(first, 40, 41).chars().next().unwrap_or('G'),
    };
    let mut h = NavHeader {
        version,
        system,
        ..NavHeader::default()
    };
    let (mut alpha, mut beta) = (None, None);
    loop {
        let (n, line) = lines.require("the header (no END OF HEADER)")?;
        match label(line) {
            "END OF HEADER" => break,
            "IONOSPHERIC CORR" => {
                let v = four_coefficients(line).map_err(|k| lines.error(n, k))?;
                match col(line, 0, 4) {
                    "GPSA" => alpha = Some(v),
                    "GPSB" => beta = Some(v),
                    _ => {}
                }
            }
            // RINEX 2: `ION ALPHA` / `ION BETA`, 2X,4D12.4.
            "ION ALPHA" => coefficients_v2(line)
                .map(|v| alpha = Some(v))
                .map_err(|k| lines.error(n, k))?,
            "ION BETA" => coefficients_v2(line)
                .map(|v| beta = Some(v))
                .map_err(|k| lines.error(n, k))?,
            "LEAP SECONDS" => {
                h.leap_seconds =
                    Some(int(col(line, 0, 6), "leap seconds").map_err(|k| lines.error(n, k))?);
            }
            _ => {}
        }
    }
    if let (Some(alpha), Some(beta)) = (alpha, beta) {
        h.klobuchar = Some(Klobuchar { alpha, beta });
    }
    Ok(h)
}

fn coefficients_v2(line: &str) -> Result<[f64; 4], ErrorKind> {
    let mut v = [0.0; 4];
    for (k, slot) in v.iter_mut().enumerate() {
        *slot = real(col(line, 2 + 12 * k, 14 + 12 * k), "ionosphere coefficient")?.unwrap_or(0.0);
    }
    Ok(v)
}

fn four_coefficients(line: &str) -> Result<[f64; 4], ErrorKind> {
    let mut v = [0.0; 4];
    for (k, slot) in v.iter_mut().enumerate() {
        *slot = real(col(line, 5 + 12 * k, 17 + 12 * k), "ionosphere coefficient")?.unwrap_or(0.0);
    }
    Ok(v)
}
