//! What a radar-related input file holds, for `ascent inspect`: a CCSDS TDM
//! (KVN or XML), a radar CSV or a stations CSV is recognised, read whole
//! and summarised.
//!
//! ```
//! use ascent_radar::inspect::{inspect, FileKind};
//! let text = b"name,lat_deg,lon_deg,alt_m\nA,1,2,3\nB,4,5,6\n";
//! let d = inspect(text, "st.csv", None).unwrap().unwrap();
//! assert_eq!(d.kind, FileKind::StationsCsv);
//! assert!(d.to_string().contains("2 stations"));
//! ```

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::csv::{is_radar_header, read_radar_csv};
use crate::measurement::{RadarMeasurement, ReadError, RANGE_RATE};
use crate::station::{read_stations_csv, StationError};
use crate::station_csv::is_stations_header;
use crate::tdm::read_tdm;
use hifitime::Epoch;
use std::collections::BTreeMap;
use std::fmt;
use thiserror::Error;

/// The kinds of file [`inspect`] recognises.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileKind {
    /// CCSDS TDM, KVN.
    TdmKvn,
    /// CCSDS TDM, XML.
    TdmXml,
    /// The contract's radar CSV.
    RadarCsv,
    /// The contract's stations CSV.
    StationsCsv,
}

impl fmt::Display for FileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::TdmKvn => "CCSDS TDM (KVN)",
            Self::TdmXml => "CCSDS TDM (XML)",
            Self::RadarCsv => "radar measurements CSV",
            Self::StationsCsv => "stations CSV",
        })
    }
}

/// A short description of a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    /// The file name as given.
    pub source_name: String,
    /// What it is.
    pub kind: FileKind,
    /// Stations (CSV files) or participants (TDM).
    pub names: Vec<String>,
    /// First and last time tag, when the file has any.
    pub span: Option<(Epoch, Epoch)>,
    /// Named counts, e.g. `("segments", 2)`, `("radar measurements", 40)`.
    pub counts: Vec<(String, usize)>,
}

impl fmt::Display for Description {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "{}: {}", self.source_name, self.kind)?;
        let counts: Vec<String> = self
            .counts
            .iter()
            .map(|(k, n)| format!("{n} {k}"))
            .collect();
        writeln!(f, "  {}", counts.join(", "))?;
        let label = if matches!(self.kind, FileKind::TdmKvn | FileKind::TdmXml) {
            "participants"
        } else {
            "stations"
        };
        writeln!(f, "  {label}: {}", self.names.join(", "))?;
        if let Some((a, b)) = self.span {
            writeln!(
                f,
                "  time span: {} to {} ({:.3} s)",
                ascent_core::time::format_gpst(a),
                ascent_core::time::format_gpst(b),
                (b - a).to_seconds()
            )?;
        }
        Ok(())
    }
}

/// A recognised file that does not read.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum InspectError {
    /// A TDM or radar CSV error (file:line inside).
    #[error(transparent)]
    Read(#[from] ReadError),
    /// A stations CSV error (file:line inside).
    #[error(transparent)]
    Stations(#[from] StationError),
}

fn first_content_line(text: &str) -> Option<&str> {
    text.lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
}

/// Recognises and reads `bytes`: `Ok(None)` if it is not a radar-related
/// file (the CLI then tries its other readers), `Ok(Some(..))` if it reads
/// whole, `Err` with file and line if it is recognised but broken.
/// `epoch_override` is the CLI's `--epoch` for radar CSV files.
pub fn inspect(
    bytes: &[u8],
    source: &str,
    epoch_override: Option<Epoch>,
) -> Result<Option<Description>, InspectError> {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Ok(None);
    };
    let Some(first) = first_content_line(text) else {
        return Ok(None);
    };
    let d = |kind, names, span, counts| Description {
        source_name: source.to_string(),
        kind,
        names,
        span,
        counts,
    };
    let count = |k: &str, n: usize| (k.to_string(), n);
    if first.starts_with("CCSDS_TDM_VERS") || (first.starts_with('<') && text.contains("<tdm")) {
        let tdm = read_tdm(text, source)?;
        let kind = if first.starts_with('<') {
            FileKind::TdmXml
        } else {
            FileKind::TdmKvn
        };
        let mut names: Vec<String> = Vec::new();
        for s in &tdm.segments {
            for (_, p) in &s.metadata.participants {
                if !names.contains(p) {
                    names.push(p.clone());
                }
            }
        }
        let radar = tdm.radar_measurements(source);
        let mut counts = vec![
            count("segments", tdm.segments.len()),
            count("data lines", tdm.data_count()),
            count("radar measurements", radar.measurements.len()),
            count("data lines skipped", radar.skipped.len()),
        ];
        let mut by_reason: BTreeMap<&str, usize> = BTreeMap::new();
        for s in &radar.skipped {
            *by_reason.entry(s.reason.code()).or_default() += 1;
        }
        counts.extend(
            by_reason
                .into_iter()
                .map(|(k, n)| count(&format!("skipped: {k}"), n)),
        );
        return Ok(Some(d(kind, names, tdm.span(), counts)));
    }
    if is_radar_header(first) {
        let f = read_radar_csv(text, source, epoch_override)?;
        let (names, span) = stations_and_span(&f.measurements);
        let per = |k: usize| {
            f.measurements
                .iter()
                .filter(|m| m.values().get(k).is_some_and(Option::is_some))
                .count()
        };
        let mut counts = vec![
            count("measurements", f.measurements.len()),
            count("with range", per(0)),
            count("with azimuth", per(1)),
            count("with elevation", per(2)),
        ];
        // Ascent's optional column: counted only when there.
        if per(RANGE_RATE) > 0 {
            counts.push(count("with range-rate", per(RANGE_RATE)));
        }
        return Ok(Some(d(FileKind::RadarCsv, names, span, counts)));
    }
    if is_stations_header(first) {
        let s = read_stations_csv(text, source)?;
        let names = s.iter().map(|s| s.name.clone()).collect();
        return Ok(Some(d(
            FileKind::StationsCsv,
            names,
            None,
            vec![count("stations", s.len())],
        )));
    }
    Ok(None)
}

fn stations_and_span(ms: &[RadarMeasurement]) -> (Vec<String>, Option<(Epoch, Epoch)>) {
    let mut names: Vec<String> = Vec::new();
    for m in ms {
        if !names.contains(&m.station) {
            names.push(m.station.clone());
        }
    }
    let span = ms
        .iter()
        .map(|m| m.epoch)
        .fold(None, |acc: Option<(Epoch, Epoch)>, e| {
            Some(acc.map_or((e, e), |(a, b)| (a.min(e), b.max(e))))
        });
    (names, span)
}
