//! The contract's stations CSV: `name,lat_deg,lon_deg,alt_m` and optional
//! columns in any order after a header line; `#` lines are comments.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::station::{
    first_duplicate, Measures, Station, StationError, StationErrorKind, StationProblem,
};
use crate::text::{cells, excerpt};

/// Columns every stations CSV has.
const REQUIRED: [&str; 4] = ["name", "lat_deg", "lon_deg", "alt_m"];
/// Optional columns: the contract's four, then Ascent's additions (the
/// calibrated biases, written only when a station has one, and the
/// range-rate σ, written only when a station measures range-rate).
const OPTIONAL: [&str; 12] = [
    "sigma_range_m",
    "sigma_az_rad",
    "sigma_el_rad",
    "min_el_deg",
    "measures",
    "max_range_m",
    "rate_hz",
    "range_bias_m",
    "az_bias_rad",
    "el_bias_rad",
    "time_bias_s",
    "sigma_range_rate_mps",
];
/// How many of [`OPTIONAL`] every file written has.
const BASE_COLUMNS: usize = 8;
/// The biases added by calibration, in [`OPTIONAL`].
const CALIBRATION_COLUMNS: std::ops::Range<usize> = BASE_COLUMNS..BASE_COLUMNS + 3;
/// The range-rate σ, in [`OPTIONAL`].
const RANGE_RATE_COLUMN: usize = BASE_COLUMNS + 3;

/// Whether a CSV header line is a stations header.
pub(crate) fn is_stations_header(line: &str) -> bool {
    let c = cells(line);
    c.get(..REQUIRED.len()) == Some(REQUIRED.as_slice())
}

/// Reads the contract's stations CSV; `source` names the file in errors.
/// An empty optional cell takes the default (see [`Station::new`]).
pub fn read_stations_csv(text: &str, source: &str) -> Result<Vec<Station>, StationError> {
    let err = |line: usize, station: Option<&str>, kind| StationError {
        source_name: source.to_string(),
        line,
        station: station.map(str::to_string),
        kind,
    };
    let mut rows = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((header_line, header)) = rows.next() else {
        return Err(err(0, None, StationErrorKind::Empty));
    };
    let columns = cells(header);
    for req in REQUIRED {
        if !columns.contains(&req) {
            let kind = StationErrorKind::Header(format!("missing column {req}"));
            return Err(err(header_line, None, kind));
        }
    }
    for (i, c) in columns.iter().enumerate() {
        if !REQUIRED.contains(c) && !OPTIONAL.contains(c) {
            let kind = StationErrorKind::Header(format!("unknown column {:?}", excerpt(c, 40)));
            return Err(err(header_line, None, kind));
        }
        if columns.iter().take(i).any(|earlier| earlier == c) {
            let kind = StationErrorKind::Header(format!("column {c} twice"));
            return Err(err(header_line, None, kind));
        }
    }
    let mut stations = Vec::new();
    let mut lines = Vec::new();
    for (line, row) in rows {
        let values = cells(row);
        if values.len() != columns.len() {
            let kind = StationErrorKind::CellCount {
                expected: columns.len(),
                found: values.len(),
            };
            return Err(err(line, None, kind));
        }
        let mut s = Station::new("", 0.0, 0.0, 0.0);
        let first_cell = values.first().copied();
        for (&column, &cell) in columns.iter().zip(&values) {
            apply_cell(&mut s, column, cell).map_err(|kind| err(line, first_cell, kind))?;
        }
        s.validate()
            .map_err(|p| err(line, Some(&s.name), StationErrorKind::Invalid(p)))?;
        stations.push(s);
        lines.push(line);
    }
    if let Some(i) = first_duplicate(&stations) {
        let name = stations.get(i).map(|s| s.name.clone()).unwrap_or_default();
        let line = lines.get(i).copied().unwrap_or(0);
        let kind = StationErrorKind::Invalid(StationProblem::Duplicate(name.clone()));
        return Err(err(line, Some(&name), kind));
    }
    if stations.is_empty() {
        return Err(err(header_line, None, StationErrorKind::Empty));
    }
    Ok(stations)
}

fn apply_cell(s: &mut Station, column: &str, cell: &str) -> Result<(), StationErrorKind> {
    let bad = || StationErrorKind::BadCell {
        column: column.to_string(),
        text: excerpt(cell, 40),
    };
    if column == "name" {
        s.name = cell.to_string();
        return Ok(());
    }
    if column == "measures" {
        if !cell.is_empty() {
            s.measures = Measures::parse(cell).ok_or_else(bad)?;
        }
        return Ok(());
    }
    let required = REQUIRED.contains(&column);
    if cell.is_empty() && !required {
        return Ok(());
    }
    let v: f64 = cell.parse().map_err(|_| bad())?;
    match column {
        "lat_deg" => s.lat_deg = v,
        "lon_deg" => s.lon_deg = v,
        "alt_m" => s.alt_m = v,
        "sigma_range_m" => s.sigma_range_m = v,
        "sigma_az_rad" => s.sigma_az_rad = v,
        "sigma_el_rad" => s.sigma_el_rad = v,
        "min_el_deg" => s.min_el_deg = v,
        "max_range_m" => s.max_range_m = Some(v),
        "rate_hz" => s.rate_hz = v,
        "range_bias_m" => s.range_bias_m = Some(v),
        "az_bias_rad" => s.az_bias_rad = Some(v),
        "el_bias_rad" => s.el_bias_rad = Some(v),
        "time_bias_s" => s.time_bias_s = Some(v),
        "sigma_range_rate_mps" => s.sigma_range_rate_mps = v,
        _ => return Err(bad()),
    }
    Ok(())
}

/// Writes stations as the CSV [`read_stations_csv`] reads: every column,
/// the calibrated angle and time biases only when a station has one and
/// the range-rate σ only when a station measures range-rate (so files
/// without them stay as they were).
pub fn write_stations_csv(stations: &[Station]) -> String {
    let calibrated = stations
        .iter()
        .any(|s| s.az_bias_rad.is_some() || s.el_bias_rad.is_some() || s.time_bias_s.is_some());
    let doppler = stations.iter().any(|s| s.measures.range_rate);
    let mut columns: Vec<&str> = OPTIONAL.iter().take(BASE_COLUMNS).copied().collect();
    if calibrated {
        columns.extend(OPTIONAL.get(CALIBRATION_COLUMNS).unwrap_or_default());
    }
    if doppler {
        columns.extend(OPTIONAL.get(RANGE_RATE_COLUMN));
    }
    let mut out = String::from("name,lat_deg,lon_deg,alt_m,");
    out.push_str(&columns.join(","));
    out.push('\n');
    let opt = |v: Option<f64>| v.map(|x| x.to_string()).unwrap_or_default();
    for s in stations {
        out.push_str(&format!(
            "{},{},{},{},{},{},{},{},{},{},{},{}",
            s.name,
            s.lat_deg,
            s.lon_deg,
            s.alt_m,
            s.sigma_range_m,
            s.sigma_az_rad,
            s.sigma_el_rad,
            s.min_el_deg,
            s.measures.to_text(),
            opt(s.max_range_m),
            s.rate_hz,
            opt(s.range_bias_m),
        ));
        if calibrated {
            let biases = [s.az_bias_rad, s.el_bias_rad, s.time_bias_s];
            biases
                .iter()
                .for_each(|b| out.push_str(&format!(",{}", opt(*b))));
        }
        if doppler {
            out.push_str(&format!(",{}", s.sigma_range_rate_mps));
        }
        out.push('\n');
    }
    out
}
