//! A radar CSV read as it is tracked: in time order by one reader, one
//! station after another by a reader per station.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use super::{open_lines, text_error, Feed, Source};
use crate::files::FileError;
use crate::input::Measurement;
use ascent_io::lines::{SharedFile, Utf8Lines};
use ascent_io::text::TextError;
use ascent_radar::csv::RadarCsvRows;
use hifitime::Epoch;
use std::collections::{HashMap, VecDeque};
use std::path::Path;

/// Most rows of one tag held to be put in station order: the reordering
/// window's own bound ([`crate::stage1::MAX_REORDER_ITEMS`]).
const MAX_TAG_GROUP: usize = crate::stage1::MAX_REORDER_ITEMS;

/// A radar CSV read as it is tracked, in the order
/// [`crate::files::load_radar`] gives: each station's rows in the file's
/// order, merged by time, stations at one tag in the order they first
/// appear. A file in time order is read once; a file whose tags go back
/// (one station after another) by one reader per station, each starting
/// at its station's first row and stopping after its last, all of them
/// through one descriptor ([`SharedFile::text_of`]: a compressed file's
/// text is written once to a temporary file for all of them).
#[derive(Debug)]
pub struct RadarCsvStream(Reading);

#[derive(Debug)]
enum Reading {
    Ordered(Box<Ordered>),
    ByStation(Feed),
}

/// A file in time order: rows gathered by tag and released by station.
#[derive(Debug)]
struct Ordered {
    lines: Utf8Lines,
    rows: RadarCsvRows,
    name: String,
    /// Each station's place in the order of first appearance.
    stations: HashMap<String, usize>,
    /// The rows of the tag being read, and those released in order.
    group: Vec<(usize, Measurement)>,
    ready: VecDeque<Measurement>,
}

/// What reading a radar CSV once tells of it.
struct Scan {
    ordered: bool,
    /// The reader's state after the header.
    header: RadarCsvRows,
    /// Stations in the order they first appear.
    stations: Vec<StationSpan>,
}

/// Where one station's rows are.
struct StationSpan {
    station: String,
    /// The line of its first row, and that line's byte offset in the
    /// text.
    first_line: usize,
    first_offset: u64,
    last_line: usize,
}

impl RadarCsvStream {
    /// The radar file at `path` (named `name` in errors and origins) as a
    /// stream; `None` when it is not a radar CSV (a TDM), or when it is
    /// compressed, its tags go back and its text cannot be written to a
    /// temporary file ([`SharedFile::text_of`]). The whole file is read
    /// once here: an error in it is found before anything is tracked.
    pub fn open(path: &Path, name: &str, epoch: Option<Epoch>) -> Result<Option<Self>, FileError> {
        let Some(scan) = scan(path, name, epoch)? else {
            return Ok(None);
        };
        if scan.ordered {
            return Ok(Some(Self(Reading::Ordered(Box::new(Ordered {
                lines: open_lines(path, name)?,
                rows: RadarCsvRows::new(name, epoch),
                name: name.to_string(),
                stations: HashMap::new(),
                group: Vec::new(),
                ready: VecDeque::new(),
            })))));
        }
        // A compressed file whose text finds no room on disk is read whole.
        let Some(file) = SharedFile::text_of(path).map_err(|e| text_error(name, e))? else {
            return Ok(None);
        };
        let sources = (scan.stations.into_iter())
            .map(|span| {
                Source::RadarStation(Box::new(StationRows {
                    lines: Utf8Lines::at(&file, span.first_offset, span.first_line),
                    rows: scan.header.clone(),
                    name: name.to_string(),
                    station: span.station,
                    last_line: span.last_line,
                }))
            })
            .collect();
        Ok(Some(Self(Reading::ByStation(Feed::new(sources)?))))
    }

    pub(super) fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        match &mut self.0 {
            Reading::Ordered(ordered) => ordered.pull(),
            Reading::ByStation(feed) => feed.next().transpose(),
        }
    }
}

/// Reads the file once: checks every line and finds whether its tags go
/// back and where each station's rows are; `None` for a TDM.
fn scan(path: &Path, name: &str, epoch: Option<Epoch>) -> Result<Option<Scan>, FileError> {
    let mut lines = open_lines(path, name)?;
    let mut rows = RadarCsvRows::new(name, epoch);
    let mut last: Option<Epoch> = None;
    let mut ordered = true;
    let mut first_line = true;
    let mut stations: Vec<StationSpan> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    loop {
        let offset = lines.next_offset();
        let Some(line) = lines.next_line() else { break };
        let (n, text) = match line {
            // A TDM in XML may be one long line: not a radar CSV.
            Err(TextError::LineTooLong { .. }) if first_line => return Ok(None),
            other => other.map_err(|e| text_error(name, e))?,
        };
        if first_line && !text.trim().is_empty() {
            first_line = false;
            let t = text.trim();
            if t.starts_with("CCSDS_TDM_VERS") || t.starts_with('<') {
                return Ok(None);
            }
        }
        if let Some(m) = rows.line(n, text)? {
            ordered &= last.is_none_or(|l| m.epoch >= l);
            last = Some(m.epoch);
            match index.get(&m.station).and_then(|&i| stations.get_mut(i)) {
                Some(span) => span.last_line = n,
                None => {
                    index.insert(m.station.clone(), stations.len());
                    stations.push(StationSpan {
                        station: m.station,
                        first_line: n,
                        first_offset: offset,
                        last_line: n,
                    });
                }
            }
        }
    }
    rows.finish()?;
    Ok(Some(Scan {
        ordered,
        header: rows,
        stations,
    }))
}

impl Ordered {
    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        while self.ready.is_empty() {
            let Some(line) = self.lines.next_line() else {
                self.release();
                break;
            };
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            let Some(m) = self.rows.line(n, text)? else {
                continue;
            };
            // A new tag releases the last; so does a group at its bound (a
            // hostile file of rows at one tag), where the reordering window
            // would release them anyway.
            let full = self.group.len() >= MAX_TAG_GROUP;
            if full || self.group.first().is_some_and(|(_, g)| g.epoch != m.epoch) {
                self.release();
            }
            let count = self.stations.len();
            let station = *self.stations.entry(m.station.clone()).or_insert(count);
            self.group.push((station, Measurement::radar(m)));
        }
        Ok(self.ready.pop_front())
    }

    /// Releases the rows of one tag, by station (a stable sort: a
    /// station's rows keep the file's order).
    fn release(&mut self) {
        self.group.sort_by_key(|(station, _)| *station);
        self.ready.extend(self.group.drain(..).map(|(_, m)| m));
    }
}

/// One station's rows of a radar CSV, in the file's order: reading starts
/// at its first row and ends after its last.
#[derive(Debug)]
pub struct StationRows {
    lines: Utf8Lines,
    /// The reader as it was after the header.
    rows: RadarCsvRows,
    name: String,
    station: String,
    last_line: usize,
}

impl StationRows {
    pub(super) fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        while let Some(line) = self.lines.next_line() {
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            if n > self.last_line {
                break;
            }
            match self.rows.line(n, text)? {
                Some(m) if m.station == self.station => return Ok(Some(Measurement::radar(m))),
                _ => {}
            }
        }
        Ok(None)
    }
}
