//! A TDM (KVN or XML) read as it is tracked, a reader per station.

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use super::{open_lines, text_error, Feed, Source};
use crate::files::{skip_note, FileError};
use crate::input::Measurement;
use ascent_io::lines::{SharedFile, Utf8Lines};
use ascent_io::text::TextError;
use ascent_radar::measurement::ReadError;
use ascent_radar::tdm::{Segment, TdmKvnSegments, TdmXmlSegments};
use std::collections::VecDeque;
use std::path::Path;

/// A TDM read as it is tracked, in the order [`crate::files::load_radar`]
/// gives (each station's measurements in the file's order, merged by
/// time): one reader per station, all through one descriptor
/// ([`SharedFile::text_of`]: a compressed file's text is written once to a
/// temporary file for all of them), each
/// holding one segment at a time and stopping after its station's last
/// segment. A TDM in XML is cut into segments as it is read
/// ([`TdmXmlSegments`]); one that does not read that way (a line longer
/// than the line limit, an error) is left to the whole-file reader, which
/// gives its result or its error.
#[derive(Debug)]
pub struct TdmStream {
    feed: Feed,
    notes: Vec<String>,
}

/// The former name of [`TdmStream`], from when only KVN streamed.
#[deprecated(note = "a TDM in XML streams too: use TdmStream")]
pub type TdmKvnStream = TdmStream;

/// The form of a TDM.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Form {
    Kvn,
    Xml,
}

impl TdmStream {
    /// The TDM at `path` (named `name` in errors, origins and notes) as a
    /// stream; `None` when it is not a TDM, is XML that does not read a
    /// segment at a time, or is compressed and its text cannot be written
    /// to a temporary file ([`SharedFile::text_of`]). The whole file is read once here: an error in it
    /// is found before anything is tracked, and the data lines not used
    /// are noted ([`TdmStream::take_notes`]).
    pub fn open(path: &Path, name: &str) -> Result<Option<Self>, FileError> {
        let Some(scan) = scan_tdm(path, name)? else {
            return Ok(None);
        };
        // A compressed file whose text finds no room on disk is read whole.
        let Some(file) = SharedFile::text_of(path).map_err(|e| text_error(name, e))? else {
            return Ok(None);
        };
        let sources = (scan.stations.into_iter())
            .map(|(station, spans)| {
                let segments = match scan.form {
                    Form::Kvn => Segments::Kvn(Box::new(TdmKvnSegments::new(name))),
                    Form::Xml => Segments::Xml(Box::new(
                        TdmXmlSegments::new(name).only(spans.iter().map(|s| s.index)),
                    )),
                };
                Source::TdmStation(Box::new(TdmStationRows {
                    lines: Utf8Lines::at(&file, 0, 1),
                    segments,
                    name: name.to_string(),
                    station,
                    header_end: scan.header_end,
                    spans: spans.into(),
                    ready: VecDeque::new(),
                }))
            })
            .collect();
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

/// Where one segment of a station is.
#[derive(Debug, Clone, Copy)]
struct Span {
    /// The segment's number in the file (0-based).
    index: usize,
    /// Its first line (KVN: `META_START`) and its last (`DATA_STOP`, or
    /// the line of `</segment>`).
    first_line: usize,
    last_line: usize,
}

/// What reading a TDM once tells of it.
struct TdmScan {
    form: Form,
    /// The first `META_START`: the lines before it are the header (KVN).
    header_end: usize,
    /// Stations in the order their measurements first appear, each with
    /// its segments.
    stations: Vec<(String, Vec<Span>)>,
    /// The notes of the data lines not used.
    notes: Vec<String>,
}

impl TdmScan {
    /// Notes `segment`'s unused lines and files it under its station.
    fn add(&mut self, name: &str, segment: &Segment, span: Span) {
        let data = segment.radar_measurements(name);
        (self.notes).extend(data.skipped.iter().map(|s| skip_note(name, s)));
        // Every measurement of a segment is of its one station.
        if let Some(m) = data.measurements.into_iter().next() {
            match self.stations.iter_mut().find(|(s, _)| *s == m.station) {
                Some((_, spans)) => spans.push(span),
                None => self.stations.push((m.station, vec![span])),
            }
        }
    }
}

/// Reads a TDM once (`None` when the file is not one, or is XML that the
/// whole-file reader must read).
fn scan_tdm(path: &Path, name: &str) -> Result<Option<TdmScan>, FileError> {
    let mut lines = open_lines(path, name)?;
    while let Some(line) = lines.next_line() {
        let t = match line {
            Err(TextError::LineTooLong { .. }) => return Ok(None),
            other => other.map_err(|e| text_error(name, e))?.1.trim(),
        };
        if t.starts_with("CCSDS_TDM_VERS") {
            return scan_kvn(path, name).map(Some);
        }
        if t.starts_with('<') {
            return Ok(scan_xml(path, name));
        }
        if !t.is_empty() {
            return Ok(None);
        }
    }
    Ok(None)
}

fn scan_kvn(path: &Path, name: &str) -> Result<TdmScan, FileError> {
    let mut lines = open_lines(path, name)?;
    let mut segments = TdmKvnSegments::new(name);
    let mut scan = TdmScan {
        form: Form::Kvn,
        header_end: usize::MAX,
        stations: Vec::new(),
        notes: Vec::new(),
    };
    let (mut meta_start, mut index) = (0, 0);
    while let Some(line) = lines.next_line() {
        let (n, text) = line.map_err(|e| text_error(name, e))?;
        if text.trim() == "META_START" {
            meta_start = n;
            scan.header_end = scan.header_end.min(n);
        }
        if let Some(segment) = segments.line(n, text)? {
            let span = Span {
                index,
                first_line: meta_start,
                last_line: n,
            };
            scan.add(name, &segment, span);
            index += 1;
        }
    }
    segments.finish()?;
    Ok(scan)
}

/// Reads a TDM in XML once, a segment at a time; `None` at anything the
/// whole-file reader should judge (an error, a line too long).
fn scan_xml(path: &Path, name: &str) -> Option<TdmScan> {
    let mut lines = open_lines(path, name).ok()?;
    let mut segments = TdmXmlSegments::new(name);
    let mut scan = TdmScan {
        form: Form::Xml,
        header_end: 0,
        stations: Vec::new(),
        notes: Vec::new(),
    };
    let mut first_line = 1;
    while let Some(line) = lines.next_line() {
        let (n, text) = line.ok()?;
        for (index, segment) in segments.line(n, text).ok()? {
            let span = Span {
                index,
                first_line,
                last_line: n,
            };
            scan.add(name, &segment, span);
            first_line = n;
        }
    }
    // A segment the scan did not cut out (found only in what follows the
    // last cut) would be missed by the readers of some segments only.
    segments.finish().ok()?.is_empty().then_some(scan)
}

/// A TDM's segment reader, of either form.
#[derive(Debug)]
enum Segments {
    Kvn(Box<TdmKvnSegments>),
    Xml(Box<TdmXmlSegments>),
}

/// One station's measurements of a TDM, in the file's order: the header
/// and the station's own segments are parsed (XML: the first too, which
/// holds the header), the others skipped (KVN) or scanned only (XML), one
/// segment held at a time.
#[derive(Debug)]
pub struct TdmStationRows {
    lines: Utf8Lines,
    segments: Segments,
    name: String,
    station: String,
    header_end: usize,
    /// The station's segments still to read.
    spans: VecDeque<Span>,
    ready: VecDeque<Measurement>,
}

impl TdmStationRows {
    pub(super) fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        while self.ready.is_empty() {
            let Some(span) = self.spans.front().copied() else {
                break;
            };
            let Some(line) = self.lines.next_line() else {
                break;
            };
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            while self.spans.front().is_some_and(|s| s.last_line <= n) {
                self.spans.pop_front();
            }
            for segment in segments_of(&mut self.segments, self.header_end, n, text, span)? {
                let data = segment.radar_measurements(&self.name);
                let mine = data.measurements.into_iter();
                let mine = mine.filter(|m| m.station == self.station);
                self.ready.extend(mine.map(Measurement::radar));
            }
        }
        Ok(self.ready.pop_front())
    }
}

/// The segments line `n` closes; KVN lines between the header (ending at
/// `header_end`) and the station's `next` segment are skipped unparsed.
fn segments_of(
    segments: &mut Segments,
    header_end: usize,
    n: usize,
    text: &str,
    next: Span,
) -> Result<Vec<Segment>, ReadError> {
    match segments {
        Segments::Kvn(_) if n >= header_end && n < next.first_line => Ok(Vec::new()),
        Segments::Kvn(kvn) => Ok(kvn.line(n, text)?.into_iter().collect()),
        Segments::Xml(xml) => Ok(xml.line(n, text)?.into_iter().map(|(_, s)| s).collect()),
    }
}
