//! RINEX 2 observation files (2.10, 2.11): the observation types are
//! mapped to their RINEX 3 codes, so the records come out as those of a
//! RINEX 3 file.
//!
//! Format: W. Gurtner and L. Estey, "RINEX: The Receiver Independent
//! Exchange Format, Version 2.11", 2007, section 5 and tables A1–A3. The
//! two-letter codes are mapped as RTKLIB maps them (band 1 C/A and
//! phase to `1C`; GPS P(Y) to `1W`/`2W`, GLONASS P to `1P`/`2P`; GPS `C2`
//! to the civil `2X`, the other bands to their combined `X` tracking).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::obs::{ObsEpoch, ObsHeader, SatObs, Slots};
use crate::sat::{SatId, System};
use crate::text::{calendar, col, columns, int, label, real};
use hifitime::TimeScale;

/// Observation types per header line (`# / TYPES OF OBSERV`).
const TYPES_PER_LINE: usize = 9;
/// Satellites per epoch line, observations per record line.
const SATS_PER_LINE: usize = 12;
const OBS_PER_LINE: usize = 5;
/// Two-digit years below this are 20xx (RINEX 2.11 section 6.5).
const CENTURY_PIVOT: i64 = 80;

/// The RINEX 3 code of a RINEX 2 observation type for `system`, e.g.
/// `P2` of GPS is `C2W`; `None` for a code RINEX 2 does not define.
pub fn rinex3_code(code: &str, system: System) -> Option<String> {
    let mut chars = code.chars();
    let (kind, band) = (chars.next()?, chars.next()?);
    if chars.next().is_some() || !band.is_ascii_digit() {
        return None;
    }
    let kind3 = match kind {
        'C' | 'P' => 'C',
        'L' | 'D' | 'S' => kind,
        _ => return None,
    };
    let p_code = kind == 'P';
    let attribute = match (system, band) {
        (System::Gps, '1' | '2') if p_code => 'W',
        (System::Glonass, '1' | '2') if p_code => 'P',
        (_, '1') => 'C',
        (System::Gps, '2') if kind == 'C' => 'X',
        (System::Gps, '2') => 'W',
        (System::Glonass, '2') => {
            if kind == 'C' {
                'C'
            } else {
                'P'
            }
        }
        _ if p_code => return None,
        _ => 'X',
    };
    Some(format!("{kind3}{band}{attribute}"))
}

/// Reads one `# / TYPES OF OBSERV` line into the header: the RINEX 2 codes
/// in order ([`ObsHeader::rinex2_types`], `declared` of them) and their
/// RINEX 3 codes for every system.
pub(crate) fn types_line(
    line: &str,
    h: &mut ObsHeader,
    declared: &mut usize,
) -> Result<(), ErrorKind> {
    if !col(line, 0, 6).trim().is_empty() {
        let count = int(col(line, 0, 6), "number of observation types")?;
        *declared = usize::try_from(count)
            .ok()
            .filter(|c| *c <= 99)
            .ok_or_else(|| ErrorKind::Header(format!("{count} observation types")))?;
        h.rinex2_types.clear();
    }
    let list = &mut h.rinex2_types;
    for k in 0..TYPES_PER_LINE {
        let t = col(line, 10 + 6 * k, 12 + 6 * k).trim();
        if !t.is_empty() && list.len() < *declared {
            list.push(t.to_string());
        }
    }
    for system in [System::Gps, System::Glonass, System::Galileo, System::Sbas] {
        let mapped = h
            .rinex2_types
            .iter()
            .map(|c| rinex3_code(c, system).unwrap_or_else(|| c.clone()))
            .collect();
        h.types.insert(system, mapped);
    }
    Ok(())
}

/// The body of a RINEX 2 file read one line at a time (the state of
/// [`crate::obs::EpochReader`] for RINEX 2): an epoch line, the
/// continuation lines of its satellite list, then each satellite's record
/// lines; an event's records are header lines, and new observation types
/// take effect from the next epoch.
#[derive(Debug)]
pub(crate) struct Rinex2Body {
    file: String,
    header: ObsHeader,
    declared: usize,
    scale: TimeScale,
    slots: Slots,
    state: State,
    last_line: usize,
}

/// What the next line is.
#[derive(Debug)]
enum State {
    Epoch,
    SatList(Box<Open>),
    Event { left: usize },
    Records(Box<Open>),
}

/// An epoch whose lines are still coming.
#[derive(Debug)]
struct Open {
    /// Its epoch line's number, and the line (the date is read at its end).
    n: usize,
    line: String,
    flag: u8,
    count: usize,
    clock_offset_s: Option<f64>,
    ids: Vec<SatId>,
    /// The record lines of the satellite being read, how many it has.
    record: Vec<(usize, String)>,
    record_lines: usize,
    /// Satellites whose records are read, and those kept.
    done: usize,
    sats: Vec<SatObs>,
}

impl Rinex2Body {
    pub(crate) fn new(file: &str, header: &ObsHeader) -> Self {
        Self {
            file: file.to_string(),
            declared: header.rinex2_types.len(),
            scale: header.time_scale.unwrap_or(TimeScale::GPST),
            slots: Slots::new(header),
            header: header.clone(),
            state: State::Epoch,
            last_line: 0,
        }
    }

    /// The header with the observation types the events set last.
    pub(crate) fn header(&self) -> &ObsHeader {
        &self.header
    }

    /// Takes line `n`; returns the epoch it completes.
    pub(crate) fn line(&mut self, n: usize, line: &str) -> Result<Option<ObsEpoch>, GnssError> {
        self.last_line = n;
        let at = |k| GnssError::at(&self.file, n, k);
        match std::mem::replace(&mut self.state, State::Epoch) {
            State::Epoch => self.epoch_line(n, line),
            State::SatList(mut open) => {
                push_ids(&mut open, line).map_err(at)?;
                self.after_ids(open)
            }
            State::Event { left } => {
                if label(line) == "# / TYPES OF OBSERV" {
                    types_line(line, &mut self.header, &mut self.declared).map_err(at)?;
                    self.slots = Slots::new(&self.header);
                }
                if left > 1 {
                    self.state = State::Event { left: left - 1 };
                }
                Ok(None)
            }
            State::Records(mut open) => {
                open.record.push((n, line.to_string()));
                if open.record.len() < open.record_lines {
                    self.state = State::Records(open);
                    return Ok(None);
                }
                let sat = open.ids.get(open.done).copied();
                if let (Some(sat), true) = (sat, open.flag <= 1) {
                    let record: Vec<(usize, &str)> =
                        open.record.iter().map(|(m, l)| (*m, l.as_str())).collect();
                    let o = sat_record(sat, &record, &self.slots)
                        .map_err(|(m, k)| GnssError::at(&self.file, m, k))?;
                    open.sats.extend(o);
                }
                open.done += 1;
                open.record.clear();
                self.after_records(open)
            }
        }
    }

    fn epoch_line(&mut self, n: usize, line: &str) -> Result<Option<ObsEpoch>, GnssError> {
        if line.trim().is_empty() {
            return Ok(None);
        }
        let head = epoch_line(line).map_err(|k| GnssError::at(&self.file, n, k))?;
        if (2..=5).contains(&head.flag) {
            if head.count > 0 {
                self.state = State::Event { left: head.count };
            }
            return Ok(None);
        }
        let mut open = Box::new(Open {
            n,
            line: line.to_string(),
            flag: head.flag,
            count: head.count,
            clock_offset_s: head.clock_offset_s,
            ids: Vec::with_capacity(head.count),
            record: Vec::new(),
            record_lines: self.header.rinex2_types.len().div_ceil(OBS_PER_LINE).max(1),
            done: 0,
            sats: Vec::new(),
        });
        push_ids(&mut open, line).map_err(|k| GnssError::at(&self.file, n, k))?;
        self.after_ids(open)
    }

    fn after_ids(&mut self, open: Box<Open>) -> Result<Option<ObsEpoch>, GnssError> {
        if open.ids.len() < open.count {
            self.state = State::SatList(open);
            return Ok(None);
        }
        self.after_records(open)
    }

    /// After a satellite's records (or the list): the next satellite's, or
    /// the epoch, done.
    fn after_records(&mut self, open: Box<Open>) -> Result<Option<ObsEpoch>, GnssError> {
        if open.done < open.ids.len() {
            self.state = State::Records(open);
            return Ok(None);
        }
        if open.flag > 1 {
            return Ok(None);
        }
        let at = |k| GnssError::at(&self.file, open.n, k);
        let head = epoch_line(&open.line).map_err(at)?;
        let year = int(head.date[0], "year")
            .map(full_year)
            .map_err(at)?
            .to_string();
        let [_, month, day, hour, minute, second] = head.date;
        let epoch = calendar([&year, month, day, hour, minute, second], self.scale)
            .map(ascent_core::time::to_gpst)
            .map_err(at)?;
        Ok(Some(ObsEpoch {
            epoch,
            flag: open.flag,
            clock_offset_s: open.clock_offset_s,
            sats: open.sats,
        }))
    }

    /// After the last line, `last_line`: an error if the file ends inside
    /// an epoch or an event.
    pub(crate) fn finish(&self, last_line: usize) -> Result<(), GnssError> {
        let inside = match self.state {
            State::Epoch => return Ok(()),
            State::SatList(_) => "an epoch's satellite list",
            State::Event { .. } => "an event's records",
            State::Records(_) => "an epoch's records",
        };
        Err(GnssError::at(
            &self.file,
            last_line.max(self.last_line),
            ErrorKind::Truncated(format!("file ends inside {inside}")),
        ))
    }
}

/// Parses the satellites of one line of an epoch's list (12 a line; the
/// first line is the epoch line itself).
fn push_ids(open: &mut Open, line: &str) -> Result<(), ErrorKind> {
    let first = open.ids.len();
    let last = open.count.min(first + SATS_PER_LINE);
    for k in first..last {
        let slot = k % SATS_PER_LINE;
        let id = col(line, 32 + 3 * slot, 35 + 3 * slot);
        open.ids
            .push(SatId::parse(id).ok_or_else(|| ErrorKind::Satellite(id.into()))?);
    }
    Ok(())
}

struct EpochHead<'a> {
    date: [&'a str; 6],
    flag: u8,
    count: usize,
    clock_offset_s: Option<f64>,
}

fn epoch_line(line: &str) -> Result<EpochHead<'_>, ErrorKind> {
    let flag = int(col(line, 28, 29), "epoch flag")?;
    let count = int(col(line, 29, 32), "number of satellites")?;
    if !(0..=6).contains(&flag) || !(0..=999).contains(&count) {
        return Err(ErrorKind::Range(format!(
            "epoch flag {flag} or satellite count {count} out of range"
        )));
    }
    let clock_offset_s = if flag <= 1 || flag == 6 {
        real(col(line, 68, 80), "receiver clock offset")?
    } else {
        None
    };
    Ok(EpochHead {
        date: columns(line, [(1, 3), (4, 6), (7, 9), (10, 12), (13, 15), (15, 26)]),
        flag: flag as u8,
        count: count as usize,
        clock_offset_s,
    })
}

/// Four-digit year of a RINEX 2 two-digit one.
pub(crate) fn full_year(yy: i64) -> i64 {
    if yy < CENTURY_PIVOT {
        2000 + yy
    } else {
        1900 + yy
    }
}

fn sat_record(
    sat: SatId,
    record: &[(usize, &str)],
    slots: &Slots,
) -> Result<Option<SatObs>, (usize, ErrorKind)> {
    let Some(idx) = slots.of(sat.system) else {
        return Ok(None);
    };
    let value = |k: Option<usize>, name| -> Result<Option<f64>, (usize, ErrorKind)> {
        let Some(k) = k else { return Ok(None) };
        let Some((m, line)) = record.get(k / OBS_PER_LINE) else {
            return Ok(None);
        };
        let at = 16 * (k % OBS_PER_LINE);
        real(col(line, at, at + 14), name).map_err(|e| (*m, e))
    };
    Ok(Some(SatObs {
        sat,
        c1c_m: value(idx[0], "C1")?,
        d1c_hz: value(idx[1], "D1")?,
        s1c_dbhz: value(idx[2], "S1")?,
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_map_as_rtklib_maps_them() {
        let g = |c| rinex3_code(c, System::Gps);
        let r = |c| rinex3_code(c, System::Glonass);
        assert_eq!(g("C1").as_deref(), Some("C1C"));
        assert_eq!(g("P1").as_deref(), Some("C1W"));
        assert_eq!(g("L2").as_deref(), Some("L2W"));
        assert_eq!(g("C2").as_deref(), Some("C2X"));
        assert_eq!(g("S5").as_deref(), Some("S5X"));
        assert_eq!(r("P2").as_deref(), Some("C2P"));
        assert_eq!(r("C2").as_deref(), Some("C2C"));
        assert_eq!(r("D1").as_deref(), Some("D1C"));
        assert_eq!(g("P5"), None);
        assert_eq!(g("X1"), None);
    }

    #[test]
    fn two_digit_years() {
        assert_eq!(full_year(15), 2015);
        assert_eq!(full_year(95), 1995);
    }
}
