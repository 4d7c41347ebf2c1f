//! Errors of the readers and models, each naming the file and line it is about.

use thiserror::Error;

/// What is wrong with an input, without the place (see [`GnssError`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ErrorKind {
    /// The file could not be read as text: unreadable, too large, bad or
    /// bomb-like gzip ([`ascent_io::text`]).
    #[error(transparent)]
    Input(#[from] ascent_io::text::TextError),
    /// The file is of another kind than the reader expects.
    #[error("not a {expected} file ({found})")]
    WrongType {
        /// What the reader wanted, e.g. `RINEX 3 navigation`.
        expected: &'static str,
        /// What was found instead.
        found: String,
    },
    /// A format version this reader does not handle.
    #[error("unsupported version {0}")]
    Version(String),
    /// A header line that cannot be understood.
    #[error("bad header: {0}")]
    Header(String),
    /// A numeric field that is not a finite number.
    #[error("{field}: {text:?} is not a number")]
    Number {
        /// Name of the field.
        field: &'static str,
        /// The text as found.
        text: String,
    },
    /// A required field that is blank.
    #[error("{0} is missing")]
    Missing(&'static str),
    /// A date or time of day that does not exist.
    #[error("bad epoch {0:?}")]
    Epoch(String),
    /// A satellite identifier that is not `Xnn` with a known system letter.
    #[error("bad satellite id {0:?}")]
    Satellite(String),
    /// A file whose header is followed by no data record at all.
    #[error("no {0} after the header")]
    NoRecords(&'static str),
    /// The file ends inside a record or before the header ends.
    #[error("truncated: {0}")]
    Truncated(String),
    /// A Compact RINEX (Hatanaka) text that does not decompress.
    #[error("Compact RINEX: {0}")]
    Compact(String),
    /// A value outside its documented range.
    #[error("{0}")]
    Range(String),
}

/// An input error at a place: `FILE:LINE: what is wrong`.
#[derive(Debug, Clone, PartialEq, Error)]
pub struct GnssError {
    /// The file's name as given to the reader.
    pub file: String,
    /// 1-based line number, when one applies.
    pub line: Option<usize>,
    /// What is wrong.
    pub kind: ErrorKind,
}

impl std::fmt::Display for GnssError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.line {
            Some(line) => write!(f, "{}:{}: {}", self.file, line, self.kind),
            None => write!(f, "{}: {}", self.file, self.kind),
        }
    }
}

impl GnssError {
    /// An error at `file:line`.
    pub fn at(file: &str, line: usize, kind: ErrorKind) -> Self {
        Self {
            file: file.to_string(),
            line: Some(line),
            kind,
        }
    }

    /// An error about a whole file.
    pub fn file(file: &str, kind: ErrorKind) -> Self {
        Self {
            file: file.to_string(),
            line: None,
            kind,
        }
    }
}

/// Why a satellite state cannot be computed at an instant.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum EphemerisError {
    /// No healthy record of that satellite covers the instant.
    /// (Kept as values, formatted only when shown: sources answer this
    /// often, e.g. for every satellite not in view of an ephemeris.)
    #[error("no valid ephemeris for {sat} at {}", ascent_core::time::format_gpst(*epoch))]
    NoEphemeris {
        /// The satellite, e.g. `G05`.
        sat: crate::sat::SatId,
        /// The instant.
        epoch: hifitime::Epoch,
    },
    /// The orbit computation did not converge or gave a non-finite value.
    #[error("orbit computation failed for {0}")]
    Numerical(String),
}
