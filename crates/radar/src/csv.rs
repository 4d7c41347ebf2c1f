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
    let Some((header_line, columns)) = header else {
        return Err(err(0, ReadErrorKind::Header("no header line".into())));
    };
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

fn parse_row(
    row: &str,
    columns: &[&str],
    epoch: Epoch,
    source_name: &Arc<str>,
    line: usize,
) -> Result<RadarMeasurement, ReadErrorKind> {
    let values = cells(row);
    if values.len() != columns.len() {
        return Err(ReadErrorKind::CellCount {
            expected: columns.len(),
            found: values.len(),
        });
    }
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
    for (&column, &cell) in columns.iter().zip(&values) {
        match column {
            "station" if cell.is_empty() => {
                return Err(ReadErrorKind::BadValue {
                    field: "station".into(),
                    reason: "empty".into(),
                })
            }
            "station" => m.station = cell.to_string(),
            "time_s" => {
                let t = number(column, cell)?.ok_or_else(|| ReadErrorKind::BadValue {
                    field: column.into(),
                    reason: "empty".into(),
                })?;
                if t.is_nan() || t.abs() > MAX_ABS_TIME_S {
                    let reason = format!("{t} is not a finite time within ±{MAX_ABS_TIME_S} s");
                    return Err(ReadErrorKind::BadValue {
                        field: column.into(),
                        reason,
                    });
                }
                m.epoch = epoch + Duration::from_seconds(t);
            }
            "range_m" => m.range_m = number(column, cell)?,
            "az_rad" => m.az_rad = number(column, cell)?,
            _ => m.el_rad = number(column, cell)?,
        }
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
