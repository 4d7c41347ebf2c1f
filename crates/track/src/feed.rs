//! Measurements of several sources merged into one stream by time tag, one
//! at a time: a batch's inputs can be tracked without holding them.
//!
//! A source is either measurements in memory (a TDM, a RINEX file, a
//! simulation) or a CSV read as it is tracked ([`RadarCsvStream`], with
//! one reader per station when its tags go back; [`PvtCsvStream`]).
//! Each item is merged at the earlier of its tag and its successor's
//! ([`crate::run::merge_by_time`], which is this feed collected).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

use crate::files::skip_note;
use crate::files::FileError;
use crate::input::Measurement;
use crate::process::ProcessError;
use crate::pvt_csv::PvtCsvRows;
use ascent_io::lines::Utf8Lines;
use ascent_io::text::TextError;
use ascent_radar::csv::RadarCsvRows;
use ascent_radar::tdm::TdmKvnSegments;
use hifitime::Epoch;
use std::collections::{HashMap, VecDeque};
use std::path::{Path, PathBuf};

/// One source of a [`Feed`].
#[derive(Debug)]
pub enum Source {
    /// Measurements in memory, in their source's order.
    Memory(std::vec::IntoIter<Measurement>),
    /// A radar CSV read as the feed goes.
    RadarCsv(Box<RadarCsvStream>),
    /// Receiver solutions (CSV) read as the feed goes.
    PvtCsv(Box<PvtCsvStream>),
    /// The rows of one station of a radar CSV whose tags go back (inside
    /// a [`RadarCsvStream`]).
    RadarStation(Box<StationRows>),
    /// A TDM in KVN read as the feed goes.
    TdmKvn(Box<TdmKvnStream>),
    /// One station's measurements of a TDM (inside a [`TdmKvnStream`]).
    TdmStation(Box<TdmStationRows>),
}

impl Source {
    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        match self {
            Self::Memory(items) => Ok(items.next()),
            Self::RadarCsv(stream) => stream.pull(),
            Self::PvtCsv(stream) => stream.pull(),
            Self::RadarStation(rows) => rows.pull(),
            Self::TdmKvn(stream) => stream.feed.next().transpose(),
            Self::TdmStation(rows) => rows.pull(),
        }
    }
}

impl From<Vec<Measurement>> for Source {
    fn from(items: Vec<Measurement>) -> Self {
        Self::Memory(items.into_iter())
    }
}

/// Several sources merged by time tag, each in its own order: an iterator
/// of measurements (or of the first error a source gave, after which it
/// ends).
#[derive(Debug)]
pub struct Feed {
    heads: Vec<Head>,
    failed: bool,
}

/// A source with its next two items: the merge key of the first is the
/// earlier of the two tags.
#[derive(Debug)]
struct Head {
    source: Source,
    now: Option<Measurement>,
    next: Option<Measurement>,
}

impl Head {
    fn key(&self) -> Option<Epoch> {
        let now = self.now.as_ref()?.epoch;
        Some(self.next.as_ref().map_or(now, |n| n.epoch.min(now)))
    }
}

impl Feed {
    /// A feed of `sources`; reads the first two items of each.
    pub fn new(sources: Vec<Source>) -> Result<Self, FileError> {
        let heads = sources
            .into_iter()
            .map(|mut source| {
                let now = source.pull()?;
                let next = source.pull()?;
                Ok(Head { source, now, next })
            })
            .collect::<Result<_, FileError>>()?;
        Ok(Self {
            heads,
            failed: false,
        })
    }
}

impl Iterator for Feed {
    type Item = Result<Measurement, FileError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.failed {
            return None;
        }
        // Earliest key; on a tie the earlier source.
        let head = self
            .heads
            .iter_mut()
            .filter_map(|h| h.key().map(|k| (k, h)))
            .min_by(|a, b| a.0.cmp(&b.0))
            .map(|(_, h)| h)?;
        let item = head.now.take();
        head.now = head.next.take();
        match head.source.pull() {
            Ok(next) => head.next = next,
            Err(e) => {
                self.failed = true;
                return Some(Err(e));
            }
        }
        item.map(Ok)
    }
}

/// Most rows of one tag held to be put in station order: the reordering
/// window's own bound ([`crate::stage1::MAX_REORDER_ITEMS`]).
const MAX_TAG_GROUP: usize = crate::stage1::MAX_REORDER_ITEMS;

/// Most readers of one radar CSV whose tags go back: one per station, each
/// reading the file up to its station's last row.
pub const MAX_STATION_READERS: usize = 16;

/// A radar CSV read as it is tracked, in the order
/// [`crate::files::load_radar`] gives: each station's rows in the file's
/// order, merged by time, stations at one tag in the order they first
/// appear. A file in time order is read once; a file whose tags go back
/// (one station after another) by one reader per station, each skipping
/// to its station's first row and stopping after its last; a file of more
/// than [`MAX_STATION_READERS`] stations out of order is read whole.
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
    /// Stations in the order they first appear, with their first and last
    /// row's line.
    stations: Vec<(String, usize, usize)>,
}

impl RadarCsvStream {
    /// The radar file at `path` (named `name` in errors and origins) as a
    /// stream; `None` when it is not a radar CSV (a TDM), or when its tags
    /// go back and it has more than [`MAX_STATION_READERS`] stations. The
    /// whole file is read once here: an error in it is found before
    /// anything is tracked.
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
        if scan.stations.len() > MAX_STATION_READERS {
            return Ok(None);
        }
        let sources = (scan.stations.into_iter())
            .map(|(station, first_line, last_line)| {
                Ok(Source::RadarStation(Box::new(StationRows {
                    lines: open_lines(path, name)?,
                    rows: scan.header.clone(),
                    name: name.to_string(),
                    station,
                    first_line,
                    last_line,
                })))
            })
            .collect::<Result<_, FileError>>()?;
        Ok(Some(Self(Reading::ByStation(Feed::new(sources)?))))
    }

    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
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
    let mut stations: Vec<(String, usize, usize)> = Vec::new();
    let mut index: HashMap<String, usize> = HashMap::new();
    while let Some(line) = lines.next_line() {
        let (n, text) = match line {
            // A TDM in XML may be one long line: read whole.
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
                Some(station) => station.2 = n,
                None => {
                    index.insert(m.station.clone(), stations.len());
                    stations.push((m.station, n, n));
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

/// One station's rows of a radar CSV, in the file's order: the lines
/// before its first row are skipped unparsed, reading ends after its last.
#[derive(Debug)]
pub struct StationRows {
    lines: Utf8Lines,
    /// The reader as it was after the header.
    rows: RadarCsvRows,
    name: String,
    station: String,
    first_line: usize,
    last_line: usize,
}

impl StationRows {
    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        while let Some(line) = self.lines.next_line() {
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            if n < self.first_line {
                continue;
            }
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
    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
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

/// Receiver solutions (the contract's CSV) read as they are tracked, in
/// the file's order ([`crate::files::load_pvt`] over the whole text gives
/// the same fixes).
#[derive(Debug)]
pub struct PvtCsvStream {
    lines: Utf8Lines,
    rows: PvtCsvRows,
    name: String,
}

impl PvtCsvStream {
    /// The receiver-solution file at `path` (named `name` in errors and
    /// origins) as a stream. The whole file is read once here: an error in
    /// it is found before anything is tracked.
    pub fn open(path: &Path, name: &str, epoch: Option<Epoch>) -> Result<Self, FileError> {
        let mut lines = open_lines(path, name)?;
        let mut rows = PvtCsvRows::new(name, epoch);
        while let Some(line) = lines.next_line() {
            let (n, text) = line.map_err(|e| text_error(name, e))?;
            rows.line(n, text)?;
        }
        rows.finish()?;
        Ok(Self {
            lines: open_lines(path, name)?,
            rows: PvtCsvRows::new(name, epoch),
            name: name.to_string(),
        })
    }

    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        while let Some(line) = self.lines.next_line() {
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            if let Some(m) = self.rows.line(n, text)? {
                return Ok(Some(m));
            }
        }
        Ok(None)
    }
}

fn open_lines(path: &Path, name: &str) -> Result<Utf8Lines, FileError> {
    Utf8Lines::open(path).map_err(|e| text_error(name, e))
}

fn text_error(file: &str, source: TextError) -> FileError {
    FileError::Text {
        file: file.to_string(),
        source,
    }
}

/// The radar files of a run as sources: each a stream where it can be
/// ([`RadarCsvStream::open`]), else read whole by `load` (which gives its
/// notes too).
pub fn radar_sources(
    paths: &[PathBuf],
    epoch: Option<Epoch>,
    mut load: impl FnMut(&Path) -> Result<crate::files::Loaded, ProcessError>,
    notes: &mut Vec<String>,
) -> Result<Vec<Source>, ProcessError> {
    let mut sources = Vec::with_capacity(paths.len());
    for path in paths {
        let name = path.display().to_string();
        let opened = RadarCsvStream::open(path, &name, epoch).map_err(|e| typed(path, e))?;
        if let Some(stream) = opened {
            sources.push(Source::RadarCsv(Box::new(stream)));
            continue;
        }
        match TdmKvnStream::open(path, &name).map_err(|e| typed(path, e))? {
            Some(mut stream) => {
                notes.extend(stream.take_notes());
                sources.push(Source::TdmKvn(Box::new(stream)));
            }
            None => {
                let loaded = load(path)?;
                notes.extend(loaded.notes);
                sources.push(loaded.measurements.into());
            }
        }
    }
    Ok(sources)
}

/// Receiver solutions as a source read as it is tracked.
pub fn pvt_source(path: &Path, epoch: Option<Epoch>) -> Result<Source, ProcessError> {
    let stream = PvtCsvStream::open(path, &path.display().to_string(), epoch);
    Ok(Source::PvtCsv(Box::new(
        stream.map_err(|e| typed(path, e))?,
    )))
}

/// The typed error the whole-file readers give for the same bytes.
fn typed(path: &Path, e: FileError) -> ProcessError {
    match e {
        FileError::Text {
            source: TextError::NotUtf8 { line, byte },
            ..
        } => ProcessError::NotUtf8 {
            path: path.to_path_buf(),
            line,
            byte,
        },
        FileError::Text {
            source: source @ TextError::LineTooLong { .. },
            file,
        } => ProcessError::File(FileError::Text { file, source }),
        FileError::Text { source, .. } => ProcessError::Unreadable {
            path: path.to_path_buf(),
            source,
        },
        other => other.into(),
    }
}
