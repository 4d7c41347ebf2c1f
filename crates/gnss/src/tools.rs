//! Library side of two `ascent` commands: `ephemeris` (satellite positions
//! and clocks as CSV, per the interface contract) and `inspect` (recognise
//! a GNSS file, check it whole, say what it holds).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::ephemeris::{Broadcast, SatelliteSource};
use crate::error::{ErrorKind, GnssError};
use crate::sat::{SatId, System};
use ascent_core::time::format_gpst;
use hifitime::{Duration, Epoch};
use std::collections::BTreeSet;
use std::fmt;
use std::io::Write;
use std::path::Path;

/// Header of the ephemeris CSV (interface contract, "Ephemeris output").
pub const EPHEMERIS_HEADER: &str = "sat,epoch,x_m,y_m,z_m,clock_s";
/// Most epochs one request may produce (a week at 1 s is 604 800).
pub const MAX_EPOCHS: u64 = 1_000_000;

/// What to compute.
#[derive(Debug, Clone, PartialEq)]
pub struct EphemerisRequest {
    /// First instant (GPST inside).
    pub from: Epoch,
    /// Last instant, included when on the step grid.
    pub to: Epoch,
    /// Step, s (> 0).
    pub step_s: f64,
    /// Satellites; `None` = every GPS and GLONASS satellite of the file.
    pub sats: Option<Vec<SatId>>,
}

/// Why the CSV could not be written.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EphemerisCsvError {
    /// A bad request (step, interval, satellite list).
    #[error("{0}")]
    Request(String),
    /// The output could not be written.
    #[error("cannot write output: {0}")]
    Io(String),
}

/// Parses a satellite list like `G05,R12, G7`.
pub fn parse_sat_list(text: &str) -> Result<Vec<SatId>, EphemerisCsvError> {
    text.split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(|s| {
            SatId::parse(s)
                .filter(|id| matches!(id.system, System::Gps | System::Glonass | System::Galileo))
                .ok_or_else(|| {
                    EphemerisCsvError::Request(format!(
                        "bad satellite {s:?} (want G01..G32, R01..R24, E01..E36)"
                    ))
                })
        })
        .collect()
}

/// Writes the CSV: one row per satellite and epoch where the satellite has
/// a valid broadcast record (others are left out). Returns the row count.
pub fn write_ephemeris_csv<W: Write>(
    b: &Broadcast,
    req: &EphemerisRequest,
    out: &mut W,
) -> Result<usize, EphemerisCsvError> {
    let span_s = (req.to - req.from).to_seconds();
    if !(req.step_s.is_finite() && req.step_s > 0.0) {
        return Err(EphemerisCsvError::Request(format!(
            "step {} s must be positive",
            req.step_s
        )));
    }
    if span_s < 0.0 {
        return Err(EphemerisCsvError::Request("--to is before --from".into()));
    }
    let n = (span_s / req.step_s + 1e-9).floor() as u64 + 1;
    if n > MAX_EPOCHS {
        return Err(EphemerisCsvError::Request(format!(
            "{n} epochs; at most {MAX_EPOCHS}"
        )));
    }
    let sats: Vec<SatId> = match &req.sats {
        Some(list) => list.clone(),
        None => b.sats().collect(),
    };
    let io = |e: std::io::Error| EphemerisCsvError::Io(e.to_string());
    writeln!(out, "{EPHEMERIS_HEADER}").map_err(io)?;
    let mut rows = 0;
    for i in 0..n {
        let t = req.from + Duration::from_seconds(i as f64 * req.step_s);
        let label = format_gpst(t);
        for &sat in &sats {
            let Ok(s) = b.sat_state(sat, t) else { continue };
            writeln!(
                out,
                "{sat},{label},{:.3},{:.3},{:.3},{:.12e}",
                s.pos_m.x, s.pos_m.y, s.pos_m.z, s.clock_s
            )
            .map_err(io)?;
            rows += 1;
        }
    }
    Ok(rows)
}

/// What `inspect` found in a file.
#[derive(Debug, Clone, PartialEq)]
pub enum FileSummary {
    /// A RINEX navigation file.
    Nav {
        /// Format version.
        version: f64,
        /// GPS records and satellites.
        gps: (usize, usize),
        /// GLONASS records and satellites.
        glonass: (usize, usize),
        /// Galileo records (I/NAV and F/NAV) and satellites.
        galileo: (usize, usize),
        /// Records skipped, as `E 1602, C 357`.
        skipped: String,
        /// First and last reference times.
        span: Option<(Epoch, Epoch)>,
        /// Whether the header has Klobuchar coefficients.
        klobuchar: bool,
    },
    /// A RINEX observation file.
    Obs {
        /// Format version.
        version: f64,
        /// Marker name.
        marker: String,
        /// Epoch count and first/last epoch.
        epochs: (usize, Option<(Epoch, Epoch)>),
        /// Satellite lines with C1C, per system (GPS, GLONASS).
        c1c: (usize, usize),
        /// Satellite lines with D1C, per system (GPS, GLONASS).
        d1c: (usize, usize),
        /// Galileo satellite lines with C1C and with D1C.
        galileo: (usize, usize),
        /// GLONASS frequency channels in the header.
        glonass_channels: usize,
    },
    /// An SP3 file.
    Sp3 {
        /// `c` or `d`.
        version: char,
        /// Agency and frame.
        source: (String, String),
        /// Epoch count and first/last epoch.
        epochs: (usize, Option<(Epoch, Epoch)>),
        /// Satellites in the header, per system letter, as `G 30, R 21`.
        sats: String,
        /// The reader's warnings (a product cut short).
        warnings: Vec<String>,
    },
}

fn span(first: Option<Epoch>, last: Option<Epoch>) -> String {
    match (first, last) {
        (Some(a), Some(b)) => format!("{} to {}", format_gpst(a), format_gpst(b)),
        _ => "none".into(),
    }
}

impl fmt::Display for FileSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Nav { version, gps, glonass, galileo, skipped, span: s, klobuchar } => write!(
                f,
                "RINEX {version:.2} navigation: {} GPS records ({} satellites), {} GLONASS records ({} satellites), {} Galileo records ({} satellites); skipped: {}; reference times {}; Klobuchar: {}",
                gps.0, gps.1, glonass.0, glonass.1, galileo.0, galileo.1, if skipped.is_empty() { "none" } else { skipped },
                span(s.map(|x| x.0), s.map(|x| x.1)), if *klobuchar { "yes" } else { "no" }
            ),
            Self::Obs { version, marker, epochs, c1c, d1c, galileo, glonass_channels } => write!(
                f,
                "RINEX {version:.2} observation, marker {marker}: {} epochs, {}; C1C on {} GPS / {} GLONASS / {} Galileo lines, D1C on {} / {} / {}; {glonass_channels} GLONASS channels",
                epochs.0, span(epochs.1.map(|x| x.0), epochs.1.map(|x| x.1)), c1c.0, c1c.1, galileo.0, d1c.0, d1c.1, galileo.1
            ),
            Self::Sp3 { version, source, epochs, sats, warnings } => {
                write!(
                    f,
                    "SP3-{version} precise orbit ({}, {}): {} epochs, {}; satellites {sats}",
                    source.0, source.1, epochs.0, span(epochs.1.map(|x| x.0), epochs.1.map(|x| x.1))
                )?;
                warnings.iter().try_for_each(|w| write!(f, "\n  warning: {w}"))
            }
        }
    }
}

/// Recognises a RINEX 2/3 NAV or OBS file (Hatanaka-compressed or not)
/// or an SP3-c/d file (plain, `.gz` or `.Z`), reads it whole and
/// summarises it.
pub fn inspect_path(path: &Path) -> Result<FileSummary, GnssError> {
    let text = crate::text::read_path(path)?;
    inspect_text(&path.display().to_string(), &text)
}

/// [`inspect_path`] on text already read; `file` names it in errors.
pub fn inspect_text(file: &str, text: &str) -> Result<FileSummary, GnssError> {
    let first = text.lines().next().unwrap_or("");
    let kind = crate::text::col(first, 20, 21);
    let rinex = crate::text::label(first) == "RINEX VERSION / TYPE";
    let version_2 = crate::text::col(first, 5, 6) == "2";
    if first.starts_with("#c") || first.starts_with("#d") {
        crate::inspect::sp3(file, text)
    } else if rinex && (kind == "N" || (version_2 && kind == "G")) {
        crate::inspect::nav(file, text)
    } else if rinex && kind == "O" {
        crate::inspect::obs(file, text)
    } else if crate::crinex::is_compact(text) {
        crate::inspect::obs(file, &crate::crinex::decompress(file, text)?)
    } else {
        let found = crate::text::col(first, 0, 60).trim().to_string();
        Err(GnssError::at(
            file,
            1,
            ErrorKind::WrongType {
                expected: "RINEX 2/3 NAV/OBS, Compact RINEX or SP3-c/d",
                found,
            },
        ))
    }
}

pub(crate) fn count_sats<'a>(ids: impl Iterator<Item = &'a SatId>) -> usize {
    ids.collect::<BTreeSet<_>>().len()
}
