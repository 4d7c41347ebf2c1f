//! A RINEX 2 or 3 observation file read as it is tracked, plain, gzip or
//! Hatanaka-compressed: one epoch's lines and measurements in memory at a
//! time, the same measurements, origins, notes and errors as
//! [`crate::files::load_obs`] over the whole text.

use super::text_error;
use crate::files::{FileError, ObsEpochs};
use crate::input::Measurement;
use ascent_gnss::crinex::{is_compact, Decoder};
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

/// A RINEX 2 or 3 observation file as a source.
pub struct ObsStream {
    lines: RinexLines,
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
    /// that reader: a header it cannot find, no epochs, or bytes that are
    /// not UTF-8 (that reader takes them as `?`). The whole file
    /// is read once here, so that an error in it is found before anything
    /// is tracked.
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
        let Some(mut lines) = RinexLines::open(path, name) else {
            return Ok(None);
        };
        let mut text = String::new();
        loop {
            let Some((n, line)) = lines.next().ok().flatten() else {
                return Ok(None);
            };
            if n > MAX_HEADER_LINES {
                return Ok(None);
            }
            text.push_str(&line);
            text.push('\n');
            if line.get(60..).is_some_and(|l| l.trim() == END_OF_HEADER) {
                break;
            }
        }
        let header = match parse_obs_header(name, &text) {
            Ok(header) => header,
            Err(e) => return Err(lines.first_error(e.into())),
        };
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
        let untracked = convert.untracked_note(untracked);
        Ok(Scan::Notes(untracked.into_iter().chain(notes).collect()))
    }

    /// The next epoch's measurements into `out` (its notes into `notes`);
    /// the count of untracked records, or `None` at the end of the file.
    fn next_epoch(
        &mut self,
        out: &mut Vec<Measurement>,
        notes: &mut Vec<String>,
    ) -> Result<Option<usize>, FileError> {
        while let Some((n, text)) = self.lines.next()? {
            let epoch = match self.reader.line(n, &text) {
                Ok(epoch) => epoch,
                Err(e) => return Err(self.lines.first_error(e.into())),
            };
            if let Some(epoch) = epoch {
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

/// A file's RINEX lines, numbered as the whole-file reader numbers them:
/// as read, or as the Hatanaka decoder rebuilds them (numbered in the
/// rebuilt text: that reader decompresses first).
struct RinexLines {
    name: String,
    lines: Utf8Lines,
    /// The decoder of a Compact RINEX file and its state.
    compact: Option<Compact>,
}

/// A Compact RINEX decoder with the rebuilt lines not yet handed out,
/// where they start, the last input line read and the number of the last
/// rebuilt line handed out.
struct Compact {
    decoder: Decoder,
    rebuilt: String,
    at: usize,
    read: usize,
    line: usize,
}

impl RinexLines {
    /// `None` if the file cannot be opened or its first line read as text
    /// (the whole-file reader reports or takes it).
    fn open(path: &Path, name: &str) -> Option<Self> {
        let mut first = Utf8Lines::open(path).ok()?;
        let compact = match first.next_line()? {
            Ok((_, line)) => is_compact(line),
            Err(_) => return None,
        };
        Some(Self {
            name: name.to_string(),
            lines: Utf8Lines::open(path).ok()?,
            compact: compact.then(|| Compact {
                decoder: Decoder::new(name),
                rebuilt: String::new(),
                at: 0,
                read: 0,
                line: 0,
            }),
        })
    }

    /// The next line, a byte outside ASCII as `?`; `None` at the end (a
    /// compressed file that ends inside a record is the decoder's error).
    fn next(&mut self) -> Result<Option<(usize, Cow<'_, str>)>, FileError> {
        let Some(c) = &mut self.compact else {
            return match self.lines.next_line() {
                None => Ok(None),
                Some(Err(e)) => Err(text_error(&self.name, e)),
                Some(Ok((n, text))) => Ok(Some((n, ascii(text)))),
            };
        };
        while c.at >= c.rebuilt.len() {
            c.rebuilt.clear();
            c.at = 0;
            match self.lines.next_line() {
                None => {
                    c.decoder.finish(c.read)?;
                    return Ok(None);
                }
                Some(Err(e)) => return Err(text_error(&self.name, e)),
                Some(Ok((n, text))) => {
                    c.read = n;
                    c.decoder.line(n, &ascii(text), &mut c.rebuilt)?;
                }
            }
        }
        let rest = c.rebuilt.get(c.at..).unwrap_or("");
        let end = rest.find('\n').unwrap_or(rest.len());
        let line = rest.get(..end).unwrap_or("");
        c.at += end + 1;
        c.line += 1;
        Ok(Some((c.line, Cow::Borrowed(line))))
    }

    /// The error the whole-file reader gives when a line is wrong (`e`,
    /// not a decoding error): in a compressed file a decoding error later
    /// comes first there, as it decompresses the whole file before reading
    /// it.
    fn first_error(&mut self, e: FileError) -> FileError {
        if self.compact.is_none() {
            return e;
        }
        loop {
            match self.next() {
                Ok(Some(_)) => {}
                Ok(None) => return e,
                Err(later) => return later,
            }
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
