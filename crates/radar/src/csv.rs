//! The contract's radar CSV: `time_s,station,range_m,az_rad,el_rad`, times
//! in seconds from the `# epoch:` comment line (or an override), an empty
//! cell for a value not measured.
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

use crate::measurement::{Origin, RadarMeasurement, ReadError, ReadErrorKind};
use crate::text::{cells, comment_key_value, excerpt};
use ascent_core::time::{format_gpst, parse_epoch};
use hifitime::{Duration, Epoch};
use std::sync::Arc;

/// Largest |time_s| accepted, s (a year: guards the epoch arithmetic).
pub const MAX_ABS_TIME_S: f64 = 3.2e7;

/// The columns, in the contract's order; `time_s` and `station` are required.
pub const COLUMNS: [&str; 5] = ["time_s", "station", "range_m", "az_rad", "el_rad"];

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
    let err = |line, kind| ReadError::new(source, line, kind);
    let mut epoch = epoch_override;
    let mut header: Option<(usize, Vec<&str>)> = None;
    let mut rows = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        if trimmed.starts_with('#') {
            if let Some(("epoch", value)) = comment_key_value(trimmed) {
                if header.is_some() {
                    let kind = ReadErrorKind::Structure("`# epoch:` after the header".into());
                    return Err(err(line, kind));
                }
                let parsed = parse_epoch(value).map_err(|e| {
                    err(
                        line,
                        ReadErrorKind::BadEpoch {
                            text: excerpt(value, 60),
                            reason: e.reason,
                        },
                    )
                })?;
                epoch = epoch_override.or(Some(parsed));
            }
            continue;
        }
        match &header {
            None => header = Some((line, parse_header(trimmed).map_err(|k| err(line, k))?)),
            Some(_) => rows.push((line, trimmed)),
        }
    }
    let Some((header_line, names)) = header else {
        return Err(err(0, ReadErrorKind::Header("no header line".into())));
    };
    let columns: Vec<Column> = names.iter().map(|n| Column::of(n)).collect();
    let epoch = epoch.ok_or_else(|| err(header_line, ReadErrorKind::MissingEpoch))?;
    let source_name: Arc<str> = source.into();
    let measurements = rows
        .into_iter()
        .map(|(line, row)| {
            parse_row(row, &columns, epoch, &source_name, line).map_err(|k| err(line, k))
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(RadarCsv {
        epoch,
        measurements,
    })
}

fn parse_header(line: &str) -> Result<Vec<&str>, ReadErrorKind> {
    let columns = cells(line);
    for req in ["time_s", "station"] {
        if !columns.contains(&req) {
            return Err(ReadErrorKind::Header(format!("missing column {req}")));
        }
    }
    for (i, c) in columns.iter().enumerate() {
        if !COLUMNS.contains(c) {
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
    Range,
    Azimuth,
    Elevation,
}

impl Column {
    fn of(name: &str) -> Self {
        match name {
            "time_s" => Self::Time,
            "station" => Self::Station,
            "range_m" => Self::Range,
            "az_rad" => Self::Azimuth,
            _ => Self::Elevation,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Time => "time_s",
            Self::Station => "station",
            Self::Range => "range_m",
            Self::Azimuth => "az_rad",
            Self::Elevation => "el_rad",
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
    let mut m = RadarMeasurement {
        epoch,
        station: String::new(),
        range_m: None,
        az_rad: None,
        el_rad: None,
        origin: Origin {
            source_name: source_name.clone(),
            line,
        },
    };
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
            Column::Range => m.range_m = number(field, cell)?,
            Column::Azimuth => m.az_rad = number(field, cell)?,
            Column::Elevation => m.el_rad = number(field, cell)?,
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
/// seconds from `epoch` (written in GPST).
pub fn write_radar_csv(measurements: &[RadarMeasurement], epoch: Epoch) -> String {
    let mut out = format!("# epoch: {}\n{}\n", format_gpst(epoch), COLUMNS.join(","));
    let cell = |v: Option<f64>| v.map(|x| format!("{x:?}")).unwrap_or_default();
    for m in measurements {
        out.push_str(&format!(
            "{:?},{},{},{},{}\n",
            (m.epoch - epoch).to_seconds(),
            m.station,
            cell(m.range_m),
            cell(m.az_rad),
            cell(m.el_rad)
        ));
    }
    out
}
