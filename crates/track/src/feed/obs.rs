//! A RINEX 3 observation file read as it is tracked: one epoch's lines and
//! measurements in memory at a time, the same measurements, origins and
//! notes as [`crate::files::load_obs`] over the whole text.

use super::text_error;
use crate::files::{FileError, ObsEpochs};
use crate::input::Measurement;
use ascent_gnss::obs::{parse_obs_header, EpochReader, ObsHeader};
use ascent_gnss::{SatelliteSource, System};
use ascent_io::lines::Utf8Lines;
use std::borrow::Cow;
use std::collections::VecDeque;
use std::path::Path;
use std::sync::Arc;

/// The label that ends a RINEX header (columns 61–80).
const END_OF_HEADER: &str = "END OF HEADER";
/// Most header lines gathered before the file is left to the whole-file
/// reader (a real header has tens; this one's error is that reader's).
const MAX_HEADER_LINES: usize = 10_000;

/// A RINEX 3 observation file (plain, gzip or `.Z`) as a source.
pub struct ObsStream {
    lines: Utf8Lines,
    name: String,
    header: ObsHeader,
    reader: EpochReader,
    satellites: Option<Arc<dyn SatelliteSource>>,
    systems: Vec<System>,
    epochs: usize,
    ready: VecDeque<Measurement>,
}

impl std::fmt::Debug for ObsStream {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ObsStream")
            .field("name", &self.name)
            .field("epochs", &self.epochs)
            .finish_non_exhaustive()
    }
}

/// What reading a file once gave: its notes, or that it is not one this
/// stream reads.
enum Scan {
    Notes(Vec<String>),
    NotStreamed,
}

impl ObsStream {
    /// The observation file at `path` (named `name`) as a stream, with the
    /// notes the whole-file reader gives; `None` for a file it leaves to
    /// that reader: Compact RINEX, RINEX 2, a header it cannot find, or
    /// bytes that are not UTF-8 (that reader takes them as `?`). The whole
    /// file is read once here, so that an error in it is found before
    /// anything is tracked.
    pub fn open(
        path: &Path,
        name: &str,
        satellites: Option<Arc<dyn SatelliteSource>>,
        systems: &[System],
    ) -> Result<Option<(Self, Vec<String>)>, FileError> {
        let Some(mut stream) = Self::start(path, name, satellites, systems)? else {
            return Ok(None);
        };
        let notes = match stream.scan()? {
            Scan::Notes(notes) => notes,
            Scan::NotStreamed => return Ok(None),
        };
        let fresh = Self::start(path, name, stream.satellites.clone(), systems)?;
        Ok(fresh.map(|s| (s, notes)))
    }

    /// Opens the file and reads its header; `None` if it is not streamed.
    fn start(
        path: &Path,
        name: &str,
        satellites: Option<Arc<dyn SatelliteSource>>,
        systems: &[System],
    ) -> Result<Option<Self>, FileError> {
        let Ok(mut lines) = Utf8Lines::open(path) else {
            return Ok(None);
        };
        let mut text = String::new();
        loop {
            let Some(Ok((n, line))) = lines.next_line() else {
                return Ok(None);
            };
            if (n == 1 && ascent_gnss::crinex::is_compact(line)) || n > MAX_HEADER_LINES {
                return Ok(None);
            }
            text.push_str(&ascii(line));
            text.push('\n');
            if line.get(60..).is_some_and(|l| l.trim() == END_OF_HEADER) {
                break;
            }
        }
        let header = parse_obs_header(name, &text)?;
        if header.version < 3.0 {
            return Ok(None);
        }
        Ok(Some(Self {
            reader: EpochReader::new(name, &header),
            lines,
            name: name.to_string(),
            header,
            satellites,
            systems: systems.to_vec(),
            epochs: 0,
            ready: VecDeque::new(),
        }))
    }

    /// Reads the rest of the file, keeping only its notes.
    fn scan(&mut self) -> Result<Scan, FileError> {
        let mut notes = Vec::new();
        let mut untracked = 0;
        let mut scratch = Vec::new();
        loop {
            match self.next_epoch(&mut scratch, &mut notes) {
                Ok(Some(count)) => untracked += count,
                Ok(None) => break,
                // Bytes the whole-file reader takes as `?`, or a line longer
                // than a line reader holds: that reader's.
                Err(FileError::Text { .. }) => return Ok(Scan::NotStreamed),
                Err(e) => return Err(e),
            }
            scratch.clear();
        }
        if self.epochs == 0 {
            // The whole-file reader's "no observation epochs", at its line.
            return Ok(Scan::NotStreamed);
        }
        let convert = self.convert();
        Ok(Scan::Notes(
            convert
                .untracked_note(untracked)
                .into_iter()
                .chain(notes)
                .collect(),
        ))
    }

    /// The next epoch's measurements into `out` (its notes into `notes`);
    /// the count of untracked records, or `None` at the end of the file.
    fn next_epoch(
        &mut self,
        out: &mut Vec<Measurement>,
        notes: &mut Vec<String>,
    ) -> Result<Option<usize>, FileError> {
        while let Some(line) = self.lines.next_line() {
            let (n, text) = line.map_err(|e| text_error(&self.name, e))?;
            if let Some(epoch) = self.reader.line(n, &ascii(text))? {
                let k = self.epochs;
                self.epochs += 1;
                return Ok(Some(self.convert().epoch(k, &epoch, out, notes)));
            }
        }
        // The reader saw every line: it knows the last one.
        self.reader.finish(0)?;
        Ok(None)
    }

    fn convert(&self) -> ObsEpochs<'_> {
        ObsEpochs {
            name: &self.name,
            header: &self.header,
            satellites: self.satellites.as_deref(),
            systems: &self.systems,
        }
    }

    pub(super) fn pull(&mut self) -> Result<Option<Measurement>, FileError> {
        loop {
            if let Some(m) = self.ready.pop_front() {
                return Ok(Some(m));
            }
            let mut batch = Vec::new();
            // The notes were given at open.
            if self.next_epoch(&mut batch, &mut Vec::new())?.is_none() {
                return Ok(None);
            }
            self.ready.extend(batch);
        }
    }
}

/// The line as the whole-file reader sees it: a byte outside ASCII is `?`
/// (RINEX is ASCII; columns stay where the bytes are).
fn ascii(line: &str) -> Cow<'_, str> {
    if line.is_ascii() {
        return Cow::Borrowed(line);
    }
    Cow::Owned(
        line.bytes()
            .map(|b| if b.is_ascii() { b as char } else { '?' })
            .collect(),
    )
}
