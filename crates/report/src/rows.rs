//! A mode's per-measurement tables written as the run makes them
//! ([`ascent_track::RowSink`]): `measurements_<mode>.csv`,
//! `trajectory_<mode>.csv` and, in tight mode, `clock_<mode>.csv`, each
//! the same bytes [`crate::write_report_set`] writes from a run that kept
//! its rows. Only the OEM's rows (one a second) are held, so a batch of
//! any length is written in bounded memory.

use crate::csv::{
    clock_line, measurement_line, measurements_header, trajectory_line, CLOCK_COLUMNS,
    TRAJECTORY_COLUMNS,
};
use crate::error::ReportError;
use crate::OemThinning;
use ascent_track::records::{MeasurementRecord, TrajectoryRow};
use ascent_track::{Mode, RowSink};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// Write buffer of each table, bytes.
const BUFFER_BYTES: usize = 1 << 16;

/// One open table.
struct Table {
    path: PathBuf,
    file: BufWriter<File>,
}

impl Table {
    fn create(path: PathBuf, header: &str) -> std::io::Result<Self> {
        let mut file = BufWriter::with_capacity(BUFFER_BYTES, File::create_new(&path)?);
        writeln!(file, "{header}")?;
        Ok(Self { path, file })
    }

    fn close(mut self) -> Result<PathBuf, ReportError> {
        let io = |source| ReportError::Io {
            path: self.path.clone(),
            source,
        };
        self.file.flush().map_err(io)?;
        self.file.get_ref().sync_all().map_err(io)?;
        Ok(self.path)
    }
}

/// The row tables of one mode, written as its run goes.
pub struct RowFiles {
    mode: Mode,
    dir: PathBuf,
    measurements: Table,
    trajectory: Table,
    /// Opened at the first row with a clock estimate.
    clock: Option<Table>,
    line: String,
    oem: Vec<TrajectoryRow>,
    thinning: OemThinning,
    /// Forks made for a bank's tables, for their folders' names.
    forks: usize,
    /// The rows of the fork adopted, now this sink's.
    adopted: Option<StreamedRows>,
}

impl std::fmt::Debug for RowFiles {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RowFiles")
            .field("mode", &self.mode)
            .field("dir", &self.dir)
            .finish_non_exhaustive()
    }
}

/// What [`RowFiles::close`] leaves for the rest of the report set.
#[derive(Debug, Clone, PartialEq)]
pub struct StreamedRows {
    /// The mode.
    pub mode: Mode,
    /// The tables written, in the order opened.
    pub files: Vec<PathBuf>,
    /// The trajectory at the OEM's spacing (one row a second).
    pub(crate) oem: Vec<TrajectoryRow>,
}

impl RowFiles {
    /// Creates the tables of `mode` in `dir` (which must exist); a file
    /// already there is an error, never overwritten.
    pub fn create(dir: &Path, mode: Mode) -> Result<Self, ReportError> {
        let open = |name: String, header: &str| {
            let path = dir.join(name);
            Table::create(path.clone(), header).map_err(|source| ReportError::Io { path, source })
        };
        let m = mode.as_str();
        Ok(Self {
            mode,
            dir: dir.to_path_buf(),
            measurements: open(format!("measurements_{m}.csv"), &measurements_header())?,
            trajectory: open(format!("trajectory_{m}.csv"), &TRAJECTORY_COLUMNS.join(","))?,
            clock: None,
            line: String::with_capacity(512),
            oem: Vec::new(),
            thinning: OemThinning::default(),
            forks: 0,
            adopted: None,
        })
    }

    /// Flushes and syncs every table; what the report set still needs.
    pub fn close(self) -> Result<StreamedRows, ReportError> {
        let mut files = vec![self.measurements.close()?, self.trajectory.close()?];
        if let Some(clock) = self.clock {
            files.push(clock.close()?);
        }
        Ok(self.adopted.unwrap_or(StreamedRows {
            mode: self.mode,
            files,
            oem: self.oem,
        }))
    }
}

/// A report error as the I/O error a [`RowSink`] gives.
fn io_error(e: ReportError) -> std::io::Error {
    std::io::Error::other(e.to_string())
}

impl Table {
    /// Writes `line`; an error names the file.
    fn write(&mut self, line: &str) -> std::io::Result<()> {
        let path = &self.path;
        (self.file.write_all(line.as_bytes()))
            .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", path.display())))
    }
}

impl RowSink for RowFiles {
    fn measurement(&mut self, record: &MeasurementRecord) -> std::io::Result<()> {
        self.line.clear();
        measurement_line(&mut self.line, record)
            .map_err(|e| std::io::Error::other(e.at(&self.measurements.path)))?;
        self.measurements.write(&self.line)
    }

    fn trajectory(&mut self, row: &TrajectoryRow) -> std::io::Result<()> {
        self.line.clear();
        trajectory_line(&mut self.line, row);
        self.trajectory.write(&self.line)?;
        self.line.clear();
        if clock_line(&mut self.line, row) {
            if self.clock.is_none() {
                let path = self.dir.join(format!("clock_{}.csv", self.mode.as_str()));
                let opened = Table::create(path.clone(), &CLOCK_COLUMNS.join(","));
                let named = |e: std::io::Error| {
                    std::io::Error::new(e.kind(), format!("{}: {e}", path.display()))
                };
                self.clock = Some(opened.map_err(named)?);
            }
            if let Some(clock) = &mut self.clock {
                clock.write(&self.line)?;
            }
        }
        if self.thinning.keep(row.t_s) {
            self.oem.push(*row);
        }
        Ok(())
    }

    /// The same tables in a folder of their own inside this sink's
    /// (`.table-<mode>-<n>`), so that a bank's tables are written as they run.
    fn fork(&mut self) -> std::io::Result<Option<Self>> {
        let dir = (self.dir).join(format!(".table-{}-{}", self.mode.as_str(), self.forks));
        self.forks += 1;
        std::fs::create_dir(&dir)
            .map_err(|e| std::io::Error::new(e.kind(), format!("{}: {e}", dir.display())))?;
        Self::create(&dir, self.mode).map(Some).map_err(io_error)
    }

    /// Moves the chosen fork's tables over this sink's own (which the bank
    /// left with their header only).
    fn adopt(&mut self, chosen: Self) -> std::io::Result<()> {
        let from = chosen.dir.clone();
        let rows = chosen.close().map_err(io_error)?;
        let mut files = Vec::with_capacity(rows.files.len());
        for file in rows.files {
            let to = self.dir.join(file.file_name().unwrap_or_default());
            std::fs::rename(&file, &to)?;
            files.push(to);
        }
        std::fs::remove_dir(&from)?;
        self.adopted = Some(StreamedRows { files, ..rows });
        Ok(())
    }

    /// Removes a fork's folder and its tables.
    fn discard(self) -> std::io::Result<()> {
        let dir = self.dir.clone();
        self.close().map_err(io_error)?;
        std::fs::remove_dir_all(dir)
    }
}
