//! Measurements of several sources merged into one stream by time tag, one
//! at a time: a batch's inputs can be tracked without holding them.
//!
//! A source is either measurements in memory (a file the whole-file readers
//! must read, a simulation) or a file read as it is tracked: a radar CSV
//! ([`RadarCsvStream`], with one reader per station when its tags go
//! back), a TDM in KVN or XML ([`TdmStream`], a reader per station),
//! receiver solutions ([`PvtCsvStream`]) or a RINEX observation file
//! ([`ObsStream`]).
//! Each item is merged at the earlier of its tag and its successor's
//! ([`crate::run::merge_by_time`], which is this feed collected).

// Input path (issue #10): no indexing or string slicing that can panic.
#![deny(clippy::indexing_slicing, clippy::string_slice)]

mod obs;
mod radar_csv;
mod tdm;

pub use obs::ObsStream;
pub use radar_csv::{RadarCsvStream, StationRows};
#[allow(deprecated)]
pub use tdm::TdmKvnStream;
pub use tdm::{TdmStationRows, TdmStream};

use crate::files::FileError;
use crate::input::Measurement;
use crate::process::ProcessError;
use crate::pvt_csv::PvtCsvRows;
use ascent_io::lines::Utf8Lines;
use ascent_io::text::TextError;
use hifitime::{Duration, Epoch};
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
    /// A TDM (KVN or XML) read as the feed goes.
    Tdm(Box<TdmStream>),
    /// One station's measurements of a TDM (inside a [`TdmStream`]).
    TdmStation(Box<TdmStationRows>),
    /// A RINEX observation file read as the feed goes.
    Obs(Box<ObsStream>),
}

impl Source {
    fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        match self {
            Self::Memory(items) => Ok(items.next()),
            Self::RadarCsv(stream) => stream.pull(),
            Self::PvtCsv(stream) => stream.pull(),
            Self::RadarStation(rows) => rows.pull(),
            Self::Tdm(stream) => stream.pull(),
            Self::TdmStation(rows) => rows.pull(),
            Self::Obs(stream) => stream.pull(),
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
    now: Option<Tagged>,
    next: Option<Tagged>,
}

/// A measurement with its tag as a TAI duration: comparing those is
/// comparing the epochs, without converting a time scale at each
/// comparison (as `Epoch`'s ordering does).
#[derive(Debug)]
struct Tagged {
    tai: Duration,
    item: Measurement,
}

impl Tagged {
    fn of(item: Option<Measurement>) -> Option<Self> {
        item.map(|item| Self {
            tai: item.epoch.to_tai_duration(),
            item,
        })
    }
}

impl Head {
    fn key(&self) -> Option<Duration> {
        let now = self.now.as_ref()?.tai;
        Some(self.next.as_ref().map_or(now, |n| n.tai.min(now)))
    }
}

impl Feed {
    /// A feed of `sources`; reads the first two items of each.
    pub fn new(sources: Vec<Source>) -> Result<Self, FileError> {
        let heads = sources
            .into_iter()
            .map(|mut source| {
                let now = Tagged::of(source.pull()?);
                let next = Tagged::of(source.pull()?);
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
        let item = head.now.take().map(|t| t.item);
        head.now = head.next.take();
        match head.source.pull() {
            Ok(next) => head.next = Tagged::of(next),
            Err(e) => {
                self.failed = true;
                return Some(Err(e));
            }
        }
        item.map(Ok)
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

/// The lines of `path`, errors naming the file `name`.
fn open_lines(path: &Path, name: &str) -> Result<Utf8Lines, FileError> {
    Utf8Lines::open(path).map_err(|e| text_error(name, e))
}

/// A text error of the file `file`.
fn text_error(file: &str, source: TextError) -> FileError {
    FileError::Text {
        file: file.to_string(),
        source,
    }
}

/// The radar files of a run as sources: each a stream where it can be
/// ([`RadarCsvStream::open`], [`TdmStream::open`]), else read whole by
/// `load` (which gives its notes too).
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
        match TdmStream::open(path, &name).map_err(|e| typed(path, e))? {
            Some(mut stream) => {
                notes.extend(stream.take_notes());
                sources.push(Source::Tdm(Box::new(stream)));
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

/// A receiver's observation file as a source: read as it is tracked where
/// it can be ([`ObsStream::open`]), else whole by `load` (which gives its
/// notes too).
pub fn obs_source(
    path: &Path,
    satellites: Option<std::sync::Arc<dyn ascent_gnss::SatelliteSource>>,
    systems: &[ascent_gnss::System],
    load: impl FnOnce(&Path) -> Result<crate::files::Loaded, ProcessError>,
    notes: &mut Vec<String>,
) -> Result<Source, ProcessError> {
    let name = path.display().to_string();
    match ObsStream::open(path, &name, satellites, systems).map_err(|e| typed(path, e))? {
        Some((stream, found)) => {
            notes.extend(found);
            Ok(Source::Obs(Box::new(stream)))
        }
        None => {
            let loaded = load(path)?;
            notes.extend(loaded.notes);
            Ok(loaded.measurements.into())
        }
    }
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
