//! RINEX 3 observation files (RINEX 2 in [`crate::obs2`], Hatanaka in
//! [`crate::crinex`]): C1C (m), D1C (Hz) and S1C (dB-Hz) of GPS and
//! GLONASS satellites; other signals and systems are read past.
//!
//! Format: IGS/RTCM "RINEX 3.05", 2020, section 5 and tables A6–A9.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::error::{ErrorKind, GnssError};
use crate::sat::{SatId, System};
use crate::text::{calendar, col, columns, int, real, Lines};
use hifitime::{Epoch, TimeScale};
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::path::Path;

/// What the header of an observation file says that Ascent uses.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObsHeader {
    /// Format version, e.g. 3.05.
    pub version: f64,
    /// `MARKER NAME`.
    pub marker: String,
    /// `APPROX POSITION XYZ`, m.
    pub approx_pos_m: Option<Vector3<f64>>,
    /// Observation types by system, in file order.
    pub types: BTreeMap<System, Vec<String>>,
    /// GLONASS frequency channel by slot (`GLONASS SLOT / FRQ #`).
    pub glonass_channels: BTreeMap<SatId, i8>,
    /// `INTERVAL`, s.
    pub interval_s: Option<f64>,
    /// Time scale of the epochs (`TIME OF FIRST OBS`; GPS when absent).
    pub time_scale: Option<TimeScale>,
    /// RINEX 2 only: the observation types as written (`C1`, `P2`, …),
    /// in record order; [`ObsHeader::types`] holds their RINEX 3 codes.
    pub rinex2_types: Vec<String>,
}

/// The L1 C/A observables of one satellite at one epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SatObs {
    /// The satellite.
    pub sat: SatId,
    /// C1C pseudorange, m.
    pub c1c_m: Option<f64>,
    /// D1C Doppler, Hz (positive when approaching).
    pub d1c_hz: Option<f64>,
    /// S1C carrier-to-noise density, dB-Hz.
    pub s1c_dbhz: Option<f64>,
}

/// One observation epoch.
#[derive(Debug, Clone, PartialEq)]
pub struct ObsEpoch {
    /// Receiver time tag, as an instant (GPST inside).
    pub epoch: Epoch,
    /// Epoch flag (0 OK, 1 power failure before this epoch).
    pub flag: u8,
    /// Receiver clock offset written with the epoch, s.
    pub clock_offset_s: Option<f64>,
    /// GPS and GLONASS satellites observed.
    pub sats: Vec<SatObs>,
}

/// An observation file.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ObsData {
    /// Header values.
    pub header: ObsHeader,
    /// Epochs with flag 0 or 1, in file order.
    pub epochs: Vec<ObsEpoch>,
}

/// Reads an observation file from disk (`.gz`, `.Z` or plain; RINEX 2
/// or 3, Hatanaka-compressed or not).
pub fn read_obs(path: &Path) -> Result<ObsData, GnssError> {
    let text = crate::text::read_path(path)?;
    parse_obs(&path.display().to_string(), &text)
}

/// Parses the text of a RINEX 2 or 3 observation file, decompressing
/// it first if it is Compact RINEX; `file` names it in errors.
pub fn parse_obs(file: &str, text: &str) -> Result<ObsData, GnssError> {
    if crate::crinex::is_compact(text) {
        return parse_obs(file, &crate::crinex::decompress(file, text)?);
    }
    let mut lines = Lines::new(file, text);
    let header = crate::obs_header::parse_header(&mut lines)?;
    let mut reader = EpochReader::new(file, &header);
    let mut epochs = Vec::new();
    while let Some((n, line)) = lines.next_line() {
        if let Some(epoch) = reader.line(n, line)? {
            epochs.push(epoch);
        }
    }
    reader.finish(lines.line())?;
    finish(&lines, reader.into_header(header), epochs)
}

/// The header of an observation file from its text up to and including
/// `END OF HEADER` (the lines a streaming reader gathers first).
pub fn parse_obs_header(file: &str, header_text: &str) -> Result<ObsHeader, GnssError> {
    crate::obs_header::parse_header(&mut Lines::new(file, header_text))
}

/// The body of an observation file read one line at a time, one epoch
/// out when its last record has come in: what [`parse_obs`] does with the
/// whole text (it uses this), in the memory of one epoch. Lines are
/// numbered as in the file; errors are at their lines.
#[derive(Debug)]
pub struct EpochReader(Body);

#[derive(Debug)]
enum Body {
    Rinex3(Rinex3Body),
    Rinex2(crate::obs2::Rinex2Body),
}

impl EpochReader {
    /// A reader of the body after `header` (RINEX 2 or 3), of the file
    /// named `file`.
    pub fn new(file: &str, header: &ObsHeader) -> Self {
        Self(if header.version < 3.0 {
            Body::Rinex2(crate::obs2::Rinex2Body::new(file, header))
        } else {
            Body::Rinex3(Rinex3Body::new(file, header))
        })
    }

    /// Takes line `n`; returns the epoch it completes.
    pub fn line(&mut self, n: usize, line: &str) -> Result<Option<ObsEpoch>, GnssError> {
        match &mut self.0 {
            Body::Rinex3(b) => b.line(n, line),
            Body::Rinex2(b) => b.line(n, line),
        }
    }

    /// After the last line, `last_line` (0: the last line it was given):
    /// an error if the file ends inside an epoch's records.
    pub fn finish(&self, last_line: usize) -> Result<(), GnssError> {
        match &self.0 {
            Body::Rinex3(b) => b.finish(last_line),
            Body::Rinex2(b) => b.finish(last_line),
        }
    }

    /// The header as the body left it: a RINEX 2 event may set new
    /// observation types; `header` for RINEX 3.
    fn into_header(self, header: ObsHeader) -> ObsHeader {
        match self.0 {
            Body::Rinex3(_) => header,
            Body::Rinex2(b) => b.header().clone(),
        }
    }
}

/// The state of [`EpochReader`] for RINEX 3.
#[derive(Debug)]
struct Rinex3Body {
    file: String,
    scale: TimeScale,
    slots: Slots,
    open: Option<OpenEpoch>,
    last_line: usize,
}

/// An epoch whose satellite records are still coming.
#[derive(Debug)]
struct OpenEpoch {
    epoch: Epoch,
    flag: u8,
    clock_offset_s: Option<f64>,
    left: usize,
    sats: Vec<SatObs>,
}

impl OpenEpoch {
    /// The epoch, once every record is in, if its flag is kept (0 or 1;
    /// event records are read past).
    fn done(self) -> Option<ObsEpoch> {
        (self.flag <= 1).then_some(ObsEpoch {
            epoch: self.epoch,
            flag: self.flag,
            clock_offset_s: self.clock_offset_s,
            sats: self.sats,
        })
    }
}

impl Rinex3Body {
    fn new(file: &str, header: &ObsHeader) -> Self {
        Self {
            file: file.to_string(),
            scale: header.time_scale.unwrap_or(TimeScale::GPST),
            slots: Slots::new(header),
            open: None,
            last_line: 0,
        }
    }

    fn line(&mut self, n: usize, line: &str) -> Result<Option<ObsEpoch>, GnssError> {
        self.last_line = n;
        let error = |kind| GnssError::at(&self.file, n, kind);
        if let Some(mut open) = self.open.take() {
            if open.flag <= 1 {
                if let Some(o) = sat_line(line, &self.slots).map_err(error)? {
                    open.sats.push(o);
                }
            }
            open.left -= 1;
            return Ok(self.close_or_keep(open));
        }
        if line.trim().is_empty() {
            return Ok(None);
        }
        if !line.starts_with('>') {
            return Err(error(ErrorKind::Range(format!(
                "expected an epoch line ('>'), found {:?}",
                col(line, 0, 20)
            ))));
        }
        let (epoch, flag, count, clock_offset_s) = epoch_line(line, self.scale).map_err(error)?;
        let open = OpenEpoch {
            epoch,
            flag,
            clock_offset_s,
            left: count,
            sats: Vec::with_capacity(if flag <= 1 { count } else { 0 }),
        };
        Ok(self.close_or_keep(open))
    }

    fn close_or_keep(&mut self, open: OpenEpoch) -> Option<ObsEpoch> {
        if open.left == 0 {
            return open.done();
        }
        self.open = Some(open);
        None
    }

    fn finish(&self, last_line: usize) -> Result<(), GnssError> {
        match self.open {
            Some(_) => Err(GnssError::at(
                &self.file,
                last_line.max(self.last_line),
                ErrorKind::Truncated("file ends inside an epoch's records".into()),
            )),
            None => Ok(()),
        }
    }
}

fn finish(
    lines: &Lines<'_>,
    header: ObsHeader,
    epochs: Vec<ObsEpoch>,
) -> Result<ObsData, GnssError> {
    if epochs.is_empty() {
        return Err(lines.error(lines.line(), ErrorKind::NoRecords("observation epochs")));
    }
    Ok(ObsData { header, epochs })
}

/// Where C1C, D1C and S1C sit in the record of each system (Galileo:
/// E1 C, the pilot channel, as RINEX 3 names it).
#[derive(Debug)]
pub(crate) struct Slots {
    gps: [Option<usize>; 3],
    glonass: [Option<usize>; 3],
    galileo: [Option<usize>; 3],
}

impl Slots {
    /// The slots of C1C, D1C and S1C of GPS, GLONASS and Galileo.
    pub(crate) fn of(&self, system: System) -> Option<[Option<usize>; 3]> {
        match system {
            System::Gps => Some(self.gps),
            System::Glonass => Some(self.glonass),
            System::Galileo => Some(self.galileo),
            _ => None,
        }
    }

    pub(crate) fn new(h: &ObsHeader) -> Self {
        let find = |sys| {
            let types = h.types.get(&sys);
            ["C1C", "D1C", "S1C"].map(|t| types.and_then(|v| v.iter().position(|x| x == t)))
        };
        Self {
            gps: find(System::Gps),
            glonass: find(System::Glonass),
            galileo: find(System::Galileo),
        }
    }
}

fn epoch_line(line: &str, scale: TimeScale) -> Result<(Epoch, u8, usize, Option<f64>), ErrorKind> {
    let f = columns(
        line,
        [(2, 6), (7, 9), (10, 12), (13, 15), (16, 18), (18, 29)],
    );
    let epoch = calendar(f, scale).map(ascent_core::time::to_gpst);
    let flag = int(col(line, 29, 32), "epoch flag")?;
    let count = int(col(line, 32, 35), "number of satellites")?;
    let clock = real(col(line, 41, 56), "receiver clock offset")?;
    if !(0..=6).contains(&flag) || !(0..=999).contains(&count) {
        return Err(ErrorKind::Range(format!(
            "epoch flag {flag} or satellite count {count} out of range"
        )));
    }
    // Event records (flag > 1) may have no date; only flags 0, 1 and 6 need one.
    let epoch = match (epoch, flag) {
        (Ok(e), _) => e,
        (Err(_), 2..=5) => Epoch::from_gpst_seconds(0.0),
        (Err(k), _) => return Err(k),
    };
    Ok((epoch, flag as u8, count as usize, clock))
}

fn sat_line(line: &str, slots: &Slots) -> Result<Option<SatObs>, ErrorKind> {
    let id = col(line, 0, 3);
    let sat = SatId::parse(id).ok_or_else(|| ErrorKind::Satellite(id.to_string()))?;
    // A system this reader takes no values of (QZSS, BeiDou, SBAS) is
    // still a record of the file: kept without values, so that its user
    // counts it (it had vanished without a note).
    let Some(idx) = slots.of(sat.system) else {
        return Ok(Some(SatObs {
            sat,
            c1c_m: None,
            d1c_hz: None,
            s1c_dbhz: None,
        }));
    };
    let value = |k: Option<usize>, name| -> Result<Option<f64>, ErrorKind> {
        match k {
            Some(k) => real(col(line, 3 + 16 * k, 17 + 16 * k), name),
            None => Ok(None),
        }
    };
    Ok(Some(SatObs {
        sat,
        c1c_m: value(idx[0], "C1C")?,
        d1c_hz: value(idx[1], "D1C")?,
        s1c_dbhz: value(idx[2], "S1C")?,
    }))
}
