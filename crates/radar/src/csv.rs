//! The contract's radar CSV: `time_s,station,range_m,az_rad,el_rad`, times
//! in seconds from the `# epoch:` comment line (or an override), an empty
//! cell for a value not measured; Ascent's optional `range_rate_mps`
//! column after them.
//!
//! ```
//! use ascent_radar::csv::read_radar_csv;
//! let text = "# epoch: 2024-03-20T12:00:00 UTC\n\
//!             time_s,station,range_m,az_rad,el_rad\n\
//!             10.5,Tyuratam,120000,,0.5\n";
//! let file = read_radar_csv(text, "radar.csv", None).unwrap();
//! assert_eq!(file.measurements[0].range_m, Some(120000.0));
//! assert_eq!(file.measurements[0].az_rad, None);
//! ```

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

// Hand-written, not the `csv` crate, by measurement (issue 20; `cargo
// bench -p ascent-radar --bench radar_csv`, 100 000 rows, AMD EPYC):
// this reader 39 ms with its validation, `csv` 1.3 with cells trimmed as
// the contract's files need 70 ms (32 ms untrimmed, still without the
// checks); and its errors name file, line and column in the contract's
// words. The other contract CSV readers split cells the same way.

use crate::measurement::{
    Origin, RadarMeasurement, ReadError, ReadErrorKind, COMPONENT_KEYS, RANGE_RATE,
};
use crate::text::{cells, comment_key_value, excerpt};
use ascent_core::time::{format_gpst, parse_epoch};
use hifitime::{Duration, Epoch};
use std::sync::Arc;

/// Largest |time_s| accepted, s (a year: guards the epoch arithmetic).
pub const MAX_ABS_TIME_S: f64 = 3.2e7;

/// The columns, in the contract's order; `time_s` and `station` are required.
pub const COLUMNS: [&str; 5] = ["time_s", "station", "range_m", "az_rad", "el_rad"];
/// Ascent's column beyond the contract's, written only when a measurement
/// has a range-rate.
pub const RANGE_RATE_COLUMN: &str = COMPONENT_KEYS[RANGE_RATE];

/// A radar CSV as read.
#[derive(Debug, Clone, PartialEq)]
pub struct RadarCsv {
    /// The epoch times are counted from (the file's, or the override).
    pub epoch: Epoch,
    /// The measurements, in file order.
    pub measurements: Vec<RadarMeasurement>,
}

/// Whether a header line is a radar CSV header.
pub(crate) fn is_radar_header(line: &str) -> bool {
    let c = cells(line);
    c.contains(&"time_s") && c.contains(&"station")
}

/// Reads a radar CSV; `source` names the file in errors and origins;
/// `epoch_override` (the CLI's `--epoch`) replaces the file's `# epoch:`.
pub fn read_radar_csv(
    text: &str,
    source: &str,
    epoch_override: Option<Epoch>,
) -> Result<RadarCsv, ReadError> {
    let mut reader = RadarCsvRows::new(source, epoch_override);
    let mut measurements = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        measurements.extend(reader.line(i + 1, raw)?);
    }
    Ok(RadarCsv {
        epoch: reader.finish()?,
        measurements,
    })
}

/// The radar CSV read one line at a time, so that a file of any length is
/// read in bounded memory ([`read_radar_csv`] is this over a whole text).
///
/// ```
/// use ascent_radar::csv::RadarCsvRows;
/// let mut rows = RadarCsvRows::new("radar.csv", None);
/// assert!(rows.line(1, "# epoch: 2024-03-20T12:00:00 UTC")?.is_none());
/// assert!(rows.line(2, "time_s,station,range_m")?.is_none());
/// let m = rows.line(3, "10.5,Tyuratam,120000")?.expect("a row");
/// assert_eq!((m.range_m, m.origin.line), (Some(120000.0), 3));
/// rows.finish()?;
/// # Ok::<(), ascent_radar::measurement::ReadError>(())
/// ```
#[derive(Debug, Clone)]
pub struct RadarCsvRows {
    source: Arc<str>,
    epoch_override: Option<Epoch>,
    epoch: Option<Epoch>,
    /// The line of the file's `# epoch:`, once read.
    epoch_line: Option<usize>,
    /// The header's columns, once read, with the epoch they count from.
    columns: Option<(Vec<Column>, Epoch)>,
}

impl RadarCsvRows {
    /// A reader of the file `source` (named in errors and origins);
    /// `epoch_override` replaces the file's `# epoch:`.
    pub fn new(source: &str, epoch_override: Option<Epoch>) -> Self {
        Self {
            source: source.into(),
            epoch_override,
            epoch: epoch_override,
            epoch_line: None,
            columns: None,
        }
    }

    /// Takes line `line` (1-based) of the file: a data row gives its
    /// measurement; a comment, blank or header line gives none.
    pub fn line(&mut self, line: usize, raw: &str) -> Result<Option<RadarMeasurement>, ReadError> {
        let err = |kind| ReadError::new(&self.source, line, kind);
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            return Ok(None);
        }
        if trimmed.starts_with('#') {
            if let Some(("epoch", value)) = comment_key_value(trimmed) {
                if self.columns.is_some() {
                    let kind = ReadErrorKind::Structure("`# epoch:` after the header".into());
                    return Err(err(kind));
                }
                if let Some(first) = self.epoch_line {
                    let what = format!("`# epoch:` given twice (first at line {first})");
                    return Err(err(ReadErrorKind::Structure(what)));
                }
                self.epoch_line = Some(line);
                let parsed = parse_epoch(value).map_err(|e| {
                    err(ReadErrorKind::BadEpoch {
                        text: excerpt(value, 60),
                        reason: e.reason,
                    })
                })?;
                self.epoch = self.epoch_override.or(Some(parsed));
            }
            return Ok(None);
        }
        match &self.columns {
            Some((columns, epoch)) => parse_row(trimmed, columns, *epoch, &self.source, line)
                .map(Some)
                .map_err(err),
            None => {
                let names = parse_header(trimmed).map_err(err)?;
                let epoch = self.epoch.ok_or_else(|| err(ReadErrorKind::MissingEpoch))?;
                self.columns = Some((names.iter().map(|n| Column::of(n)).collect(), epoch));
                Ok(None)
            }
        }
    }

    /// Ends the file: its epoch, or an error if it had no header line.
    pub fn finish(&self) -> Result<Epoch, ReadError> {
        match &self.columns {
            Some((_, epoch)) => Ok(*epoch),
            None => Err(ReadError::new(
                &self.source,
                0,
                ReadErrorKind::Header("no header line".into()),
            )),
        }
    }
}

fn parse_header(line: &str) -> Result<Vec<&str>, ReadErrorKind> {
    let columns = cells(line);
    for req in ["time_s", "station"] {
        if !columns.contains(&req) {
            return Err(ReadErrorKind::Header(format!("missing column {req}")));
        }
    }
    for (i, c) in columns.iter().enumerate() {
        if !COLUMNS.contains(c) && *c != RANGE_RATE_COLUMN {
            return Err(ReadErrorKind::Header(format!(
                "unknown column {:?}",
                excerpt(c, 40)
            )));
        }
        if columns.iter().take(i).any(|earlier| earlier == c) {
            return Err(ReadErrorKind::Header(format!("column {c} twice")));
        }
    }
    Ok(columns)
}

fn number(field: &str, cell: &str) -> Result<Option<f64>, ReadErrorKind> {
    if cell.is_empty() {
        return Ok(None);
    }
    cell.parse()
        .map(Some)
        .map_err(|_| ReadErrorKind::BadNumber {
            field: field.to_string(),
            text: excerpt(cell, 40),
        })
}

/// A column of the header, resolved once so rows compare no names.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Column {
    Time,
    Station,
    /// Measurement component k ([`COMPONENT_KEYS`]).
    Value(usize),
}

impl Column {
    fn of(name: &str) -> Self {
        match name {
            "time_s" => Self::Time,
            "station" => Self::Station,
            _ => Self::Value(COMPONENT_KEYS.iter().position(|k| *k == name).unwrap_or(0)),
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Time => "time_s",
            Self::Station => "station",
            Self::Value(k) => COMPONENT_KEYS.get(k).copied().unwrap_or_default(),
        }
    }
}

fn parse_row(
    row: &str,
    columns: &[Column],
    epoch: Epoch,
    source_name: &Arc<str>,
    line: usize,
) -> Result<RadarMeasurement, ReadErrorKind> {
    let origin = Origin {
        source_name: source_name.clone(),
        line,
    };
    let mut m = RadarMeasurement::new(epoch, String::new(), origin);
    let mut found = 0;
    for (k, cell) in row.split(',').map(str::trim).enumerate() {
        found = k + 1;
        let Some(&column) = columns.get(k) else {
            continue; // counted, reported below
        };
        let field = column.name();
        match column {
            Column::Station if cell.is_empty() => {
                return Err(ReadErrorKind::BadValue {
                    field: field.into(),
                    reason: "empty".into(),
                })
            }
            Column::Station => m.station = cell.to_string(),
            Column::Time => {
                let t = number(field, cell)?.ok_or_else(|| ReadErrorKind::BadValue {
                    field: field.into(),
                    reason: "empty".into(),
                })?;
                if t.is_nan() || t.abs() > MAX_ABS_TIME_S {
                    let reason = format!("{t} is not a finite time within ±{MAX_ABS_TIME_S} s");
                    return Err(ReadErrorKind::BadValue {
                        field: field.into(),
                        reason,
                    });
                }
                m.epoch = epoch + Duration::from_seconds(t);
            }
            Column::Value(k) => m.set(k, number(field, cell)?),
        }
    }
    if found != columns.len() {
        return Err(ReadErrorKind::CellCount {
            expected: columns.len(),
            found,
        });
    }
    Ok(m)
}

/// Writes measurements as the radar CSV [`read_radar_csv`] reads, times in
/// seconds from `epoch` (written in GPST); the range-rate column only when
/// a measurement has one.
pub fn write_radar_csv(measurements: &[RadarMeasurement], epoch: Epoch) -> String {
    let doppler = measurements.iter().any(|m| m.range_rate_mps.is_some());
    let mut out = format!("# epoch: {}\n{}", format_gpst(epoch), COLUMNS.join(","));
    if doppler {
        out.push(',');
        out.push_str(RANGE_RATE_COLUMN);
    }
    out.push('\n');
    let cell = |v: Option<f64>| v.map(|x| format!("{x:?}")).unwrap_or_default();
    for m in measurements {
        out.push_str(&format!(
            "{:?},{},{},{},{}",
            (m.epoch - epoch).to_seconds(),
            m.station,
            cell(m.range_m),
            cell(m.az_rad),
            cell(m.el_rad)
        ));
        if doppler {
            out.push(',');
            out.push_str(&cell(m.range_rate_mps));
        }
        out.push('\n');
    }
    out
}
