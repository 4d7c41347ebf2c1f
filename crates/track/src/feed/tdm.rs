//! A TDM in KVN read as it is tracked, a reader per station.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use super::{open_lines, text_error, Feed, Source, MAX_STATION_READERS};
use crate::files::{skip_note, FileError};
use crate::input::Measurement;
use ascent_io::lines::Utf8Lines;
use ascent_io::text::TextError;
use ascent_radar::tdm::TdmKvnSegments;
use std::collections::VecDeque;
use std::path::Path;

/// A TDM in KVN read as it is tracked, in the order
/// [`crate::files::load_radar`] gives (each station's measurements in the
/// file's order, merged by time): one reader per station (up to
/// [`MAX_STATION_READERS`]), each holding one segment at a time and
/// stopping after its station's last segment. A TDM in XML is read whole.
#[derive(Debug)]
pub struct TdmKvnStream {
    feed: Feed,
    notes: Vec<String>,
}

impl TdmKvnStream {
    /// The TDM at `path` (named `name` in errors, origins and notes) as a
    /// stream; `None` when it is not a TDM in KVN or has more than
    /// [`MAX_STATION_READERS`] stations. The whole file is read once here:
    /// an error in it is found before anything is tracked, and the data
    /// lines not used are noted ([`TdmKvnStream::take_notes`]).
    pub fn open(path: &Path, name: &str) -> Result<Option<Self>, FileError> {
        let Some(scan) = scan_tdm(path, name)? else {
            return Ok(None);
        };
        if scan.stations.len() > MAX_STATION_READERS {
            return Ok(None);
        }
        let sources = (scan.stations.into_iter())
            .map(|(station, ranges)| {
                Ok(Source::TdmStation(Box::new(TdmStationRows {
                    lines: open_lines(path, name)?,
                    segments: TdmKvnSegments::new(name),
                    name: name.to_string(),
                    station,
                    header_end: scan.header_end,
                    ranges: ranges.into(),
                    ready: VecDeque::new(),
                })))
            })
            .collect::<Result<_, FileError>>()?;
        Ok(Some(Self {
            feed: Feed::new(sources)?,
            notes: scan.notes,
        }))
    }

    pub(super) fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        self.feed.next().transpose()
    }

    /// The notes of the data lines not used (as the whole-file read gives
    /// them), once.
    pub fn take_notes(&mut self) -> Vec<String> {
        std::mem::take(&mut self.notes)
    }
}

/// What reading a TDM in KVN once tells of it.
struct TdmScan {
    /// The first `META_START`: the lines before it are the header.
    header_end: usize,
    /// Stations in the order their measurements first appear, each with
    /// the line ranges (`META_START` to `DATA_STOP`) of its segments.
    stations: Vec<(String, Vec<(usize, usize)>)>,
    /// The notes of the data lines not used.
    notes: Vec<String>,
}

/// Reads a TDM in KVN once (`None` when the file is not one).
fn scan_tdm(path: &Path, name: &str) -> Result<Option<TdmScan>, FileError> {
    let mut lines = open_lines(path, name)?;
    let mut segments = TdmKvnSegments::new(name);
    let mut scan = TdmScan {
        header_end: usize::MAX,
        stations: Vec::new(),
        notes: Vec::new(),
    };
    let (mut first_line, mut meta_start) = (true, 0);
    while let Some(line) = lines.next_line() {
        let (n, text) = match line {
            Err(TextError::LineTooLong { .. }) if first_line => return Ok(None),
            other => other.map_err(|e| text_error(name, e))?,
        };
        let t = text.trim();
        if first_line && !t.is_empty() {
            first_line = false;
            if !t.starts_with("CCSDS_TDM_VERS") {
                return Ok(None);
            }
        }
        if t == "META_START" {
            meta_start = n;
            scan.header_end = scan.header_end.min(n);
        }
        let Some(segment) = segments.line(n, text)? else {
            continue;
        };
        let data = segment.radar_measurements(name);
        (scan.notes).extend(data.skipped.iter().map(|s| skip_note(name, s)));
        // Every measurement of a segment is of its one station.
        if let Some(m) = data.measurements.into_iter().next() {
            let range = (meta_start, n);
            match scan.stations.iter_mut().find(|(s, _)| *s == m.station) {
                Some((_, ranges)) => ranges.push(range),
                None => scan.stations.push((m.station, vec![range])),
            }
        }
    }
    segments.finish()?;
    Ok(Some(scan))
}

/// One station's measurements of a TDM in KVN, in the file's order: the
/// header and the station's own segments are parsed, the other lines
/// skipped, one segment held at a time.
#[derive(Debug)]
pub struct TdmStationRows {
    lines: Utf8Lines,
    segments: TdmKvnSegments,
    name: String,
    station: String,
    header_end: usize,
    /// The line ranges of the station's segments still to read.
    ranges: VecDeque<(usize, usize)>,
    ready: VecDeque<Measurement>,
}

impl TdmStationRows {
    pub(super) fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        while self.ready.is_empty() {
            let Some(&(start, end)) = self.ranges.front() else {
                break;
            };
            let Some(line) = self.lines.next_line() else {
                break;
            };
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            if n >= self.header_end && n < start {
                continue;
            }
            if n == end {
                self.ranges.pop_front();
            }
            if let Some(segment) = self.segments.line(n, text)? {
                let data = segment.radar_measurements(&self.name);
                let mine = data.measurements.into_iter();
                let mine = mine.filter(|m| m.station == self.station);
                self.ready.extend(mine.map(Measurement::radar));
            }
        }
        Ok(self.ready.pop_front())
    }
}
