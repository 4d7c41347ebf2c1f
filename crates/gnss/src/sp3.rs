//! SP3-c and SP3-d precise orbit files (positions in km, clocks in µs).
//!
//! Format: NGS/IGS "The Extended Standard Product 3 Orbit Format (SP3-c)",
//! 2006, and "SP3-d", 2016. Velocity (`V`) and correlation (`EP`, `EV`)
//! records are skipped; a position of exactly 0.000000 km or a clock of
//! 999999.999999 µs is "no value".

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::sat::SatId;
use crate::text::{calendar, col, int, real, req, Lines};
use hifitime::{Epoch, TimeScale};
use nalgebra::Vector3;
use std::path::Path;

/// Clock value meaning "no clock", µs (SP3-c, section "Clock").
pub const BAD_CLOCK_US: f64 = 999_999.0;

/// The header of an SP3 file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sp3Header {
    /// `c` or `d`.
    pub version: char,
    /// Number of epochs the header announces.
    pub n_epochs: usize,
    /// Coordinate system, e.g. `IGb14`.
    pub frame: String,
    /// Agency, e.g. `GRGS`.
    pub agency: String,
    /// Time system of the epochs (`GPS`, `UTC`, ...).
    pub time_system: String,
    /// Satellites listed in the header.
    pub sats: Vec<SatId>,
}

/// One satellite position record.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sp3Position {
    /// The satellite.
    pub sat: SatId,
    /// ECEF position (the file's frame), m.
    pub pos_m: Vector3<f64>,
    /// Clock offset, s, when given.
    pub clock_s: Option<f64>,
}

/// All positions at one epoch.
#[derive(Debug, Clone, PartialEq)]
pub struct Sp3Epoch {
    /// The epoch, as an instant (GPST inside).
    pub epoch: Epoch,
    /// Satellites with a position at this epoch.
    pub positions: Vec<Sp3Position>,
}

/// An SP3 file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Sp3 {
    /// Header values.
    pub header: Sp3Header,
    /// Epochs in file order.
    pub epochs: Vec<Sp3Epoch>,
    /// What is odd but usable: a product cut short (no `EOF`, fewer
    /// epochs than the header announces) is read as far as it goes.
    pub warnings: Vec<String>,
}

/// Reads an SP3 file from disk (`.gz` or plain).
pub fn read_sp3(path: &Path) -> Result<Sp3, GnssError> {
    let text = crate::text::read_path(path)?;
    parse_sp3(&path.display().to_string(), &text)
}

/// Parses the text of an SP3-c/d file; `file` names it in errors.
pub fn parse_sp3(file: &str, text: &str) -> Result<Sp3, GnssError> {
    let mut lines = Lines::new(file, text);
    let mut sp3 = Sp3 {
        header: parse_header(&mut lines)?,
        ..Sp3::default()
    };
    let scale = time_scale(&sp3.header.time_system);
    let mut saw_eof = false;
    while let Some((n, line)) = lines.next_line() {
        let tag = col(line, 0, 2);
        match tag {
            "* " | "*" => {
                let epoch = epoch_line(line, scale).map_err(|k| lines.error(n, k))?;
                // The interpolation divides by the spacing of epochs.
                if sp3.epochs.last().is_some_and(|e| epoch <= e.epoch) {
                    return Err(lines.error(
                        n,
                        ErrorKind::Range(format!("epoch {epoch} not after the previous one")),
                    ));
                }
                sp3.epochs.push(Sp3Epoch {
                    epoch,
                    positions: Vec::new(),
                });
            }
            _ if tag.starts_with('P') => {
                let epoch = sp3.epochs.last_mut().ok_or_else(|| {
                    lines.error(
                        n,
                        ErrorKind::Header("position before the first epoch".into()),
                    )
                })?;
                if let Some(p) = position_line(line).map_err(|k| lines.error(n, k))? {
                    epoch.positions.push(p);
                }
            }
            _ if tag.starts_with('V') || tag == "EP" || tag == "EV" || tag == "/*" => {}
            "EO" if line.trim() == "EOF" => {
                saw_eof = true;
                break;
            }
            _ if line.trim().is_empty() => {}
            _ => {
                return Err(lines.error(
                    n,
                    ErrorKind::Range(format!("unexpected SP3 line {:?}", col(line, 0, 20))),
                ))
            }
        }
    }
    // A real product cut short (a download interrupted) is still good up
    // to where it ends: read it, and say so.
    if !saw_eof {
        sp3.warnings.push(format!(
            "{file}: no EOF line: the file is cut short after line {}",
            lines.line()
        ));
    }
    if sp3.epochs.len() != sp3.header.n_epochs {
        sp3.warnings.push(format!(
            "{file}: {} epochs, the header announces {}",
            sp3.epochs.len(),
            sp3.header.n_epochs
        ));
    }
    if sp3.epochs.is_empty() {
        return Err(lines.error(lines.line(), ErrorKind::NoRecords("SP3 epochs")));
    }
    Ok(sp3)
}

fn time_scale(name: &str) -> TimeScale {
    match name {
        "UTC" => TimeScale::UTC,
        "TAI" => TimeScale::TAI,
        "GAL" => TimeScale::GST,
        "BDT" => TimeScale::BDT,
        _ => TimeScale::GPST,
    }
}

fn epoch_line(line: &str, scale: TimeScale) -> Result<Epoch, ErrorKind> {
    let f = [
        col(line, 3, 7),
        col(line, 8, 10),
        col(line, 11, 13),
        col(line, 14, 16),
        col(line, 17, 19),
        col(line, 20, 31),
    ];
    calendar(f, scale).map(ascent_core::time::to_gpst)
}

fn position_line(line: &str) -> Result<Option<Sp3Position>, ErrorKind> {
    let id = col(line, 1, 4);
    let sat = SatId::parse(id).ok_or_else(|| ErrorKind::Satellite(id.to_string()))?;
    let x = req(col(line, 4, 18), "x")?;
    let y = req(col(line, 18, 32), "y")?;
    let z = req(col(line, 32, 46), "z")?;
    let clk = real(col(line, 46, 60), "clock")?;
    if x == 0.0 && y == 0.0 && z == 0.0 {
        return Ok(None);
    }
    Ok(Some(Sp3Position {
        sat,
        pos_m: Vector3::new(x, y, z) * 1000.0,
        clock_s: clk.filter(|c| c.abs() < BAD_CLOCK_US).map(|c| c * 1e-6),
    }))
}

fn parse_header(lines: &mut Lines<'_>) -> Result<Sp3Header, GnssError> {
    let (n, first) = lines.require("the header")?;
    let version = col(first, 1, 2).chars().next().unwrap_or(' ');
    if !first.starts_with('#') || !matches!(version, 'c' | 'd') {
        let found = col(first, 0, 60).trim().to_string();
        return Err(lines.error(
            n,
            ErrorKind::WrongType {
                expected: "SP3-c/d",
                found,
            },
        ));
    }
    let n_epochs = int(col(first, 32, 39), "number of epochs").map_err(|k| lines.error(n, k))?;
    let mut h = Sp3Header {
        version,
        n_epochs: usize::try_from(n_epochs)
            .map_err(|_| lines.error(n, ErrorKind::Range("negative epoch count".into())))?,
        frame: col(first, 46, 51).trim().to_string(),
        agency: col(first, 56, 60).trim().to_string(),
        ..Sp3Header::default()
    };
    while let Some(next) = lines.peek() {
        if next.starts_with('*') {
            break;
        }
        let (n, line) = lines.require("the header")?;
        match col(line, 0, 2) {
            "+ " => read_sats(line, &mut h.sats).map_err(|k| lines.error(n, k))?,
            "%c" if h.time_system.is_empty() => h.time_system = col(line, 9, 12).trim().to_string(),
            "##" | "++" | "%c" | "%f" | "%i" | "/*" => {}
            _ => {
                return Err(lines.error(
                    n,
                    ErrorKind::Header(format!("unexpected line {:?}", col(line, 0, 20))),
                ))
            }
        }
    }
    Ok(h)
}

fn read_sats(line: &str, sats: &mut Vec<SatId>) -> Result<(), ErrorKind> {
    for k in 0..17 {
        let id = col(line, 9 + 3 * k, 12 + 3 * k);
        if id.trim().is_empty() || id.trim() == "0" || id == "  0" {
            continue;
        }
        sats.push(SatId::parse(id).ok_or_else(|| ErrorKind::Satellite(id.to_string()))?);
    }
    Ok(())
}

impl Sp3 {
    /// Position record of `sat` at epoch index `i`.
    pub fn position(&self, i: usize, sat: SatId) -> Option<&Sp3Position> {
        self.epochs.get(i)?.positions.iter().find(|p| p.sat == sat)
    }
}
