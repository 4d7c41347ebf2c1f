//! The one error type of the crate.

use std::path::{Path, PathBuf};

/// Why a report file could not be written.
#[derive(Debug, thiserror::Error)]
pub enum ReportError {
    /// Creating a directory or writing a file failed.
    #[error("{path}: {source}")]
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// Serialising `summary.json` failed.
    #[error("{path}: {source}")]
    Json {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: serde_json::Error,
    },
    /// Drawing or encoding a figure failed.
    #[error("{path}: cannot draw the figure: {message}")]
    Plot {
        /// The figure file (empty when drawn in memory).
        path: PathBuf,
        /// What went wrong.
        message: String,
    },
    /// A measurement has more innovation components than the CSV holds.
    #[error("{path}: measurement at t = {t_s} s on {channel} has {count} innovation components, at most {max} fit")]
    TooManyComponents {
        /// The file (empty when written in memory).
        path: PathBuf,
        /// Time tag of the measurement, s.
        t_s: f64,
        /// Its channel.
        channel: String,
        /// How many components it has.
        count: usize,
        /// How many the file holds.
        max: usize,
    },
    /// Two outputs of the same mode would write the same files.
    #[error("mode {mode} appears twice in the report set")]
    DuplicateMode {
        /// The mode's name.
        mode: String,
    },
    /// The parts made ahead ([`crate::ModeReport`]) are not of the set's
    /// modes, in its order.
    #[error("report parts of modes {parts} for a set of modes {set}")]
    PartsMismatch {
        /// The parts' modes, in order.
        parts: String,
        /// The set's modes, in order.
        set: String,
    },
    /// Envelope series of unequal lengths or with no point.
    #[error("{path}: envelope series: {message}")]
    BadSeries {
        /// The figure file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

impl ReportError {
    /// The same error, naming `path` as the file it concerns.
    pub fn at(self, path: &Path) -> Self {
        let path = path.to_path_buf();
        match self {
            Self::Plot { message, .. } => Self::Plot { path, message },
            Self::BadSeries { message, .. } => Self::BadSeries { path, message },
            Self::TooManyComponents {
                t_s,
                channel,
                count,
                max,
                ..
            } => Self::TooManyComponents {
                path,
                t_s,
                channel,
                count,
                max,
            },
            other => other,
        }
    }
}
