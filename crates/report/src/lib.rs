//! # ascent-report
//!
//! Writes the report set of a tracking run (CONTRACT, "The report set"):
//! `deviations_<mode>.csv`, `trajectory_<mode>.csv`,
//! `measurements_<mode>.csv`, `summary.json`, the paper's figure 1 per mode
//! as `figures/deviation_<mode>.svg` and `.png`, and one self-contained
//! `report.html`. It also draws the Monte Carlo envelope figures
//! (`figures/envelope_<mode>_{x,y,z}.svg`, the paper's figures 2–6,
//! [`envelope_figure`]) and the figure of a fusion study
//! (`figures/sweep_<param>.svg`, [`sweep_figure`]).
//!
//! Everything is drawn with an embedded DejaVu Sans font: no system font
//! or font library is used.
//!
//! ```
//! use ascent_report::{synthetic, write_report_set};
//! let dir = std::env::temp_dir().join(format!("ascent-report-doc-{}", std::process::id()));
//! let written = write_report_set(&dir, &synthetic::report_set(true))?;
//! assert!(written.report_html().is_some());
//! assert!(dir.join("figures/deviation_tight.png").is_file());
//! # std::fs::remove_dir_all(&dir).ok();
//! # Ok::<(), ascent_report::ReportError>(())
//! ```
#![forbid(unsafe_code)]

mod canvas;
mod csv;
mod envelope;
mod error;
mod figure;
mod html;
mod impact;
mod modes;
mod montecarlo;
mod part;
mod rows;
mod smoothed;
mod summary;
mod sweep;
pub mod synthetic;
mod table;

// The crates this one's public types are made of, so that a user of this
// crate needs no version of them of their own (docs/guide.md, "From another
// workspace").
#[doc(no_inline)]
pub use ascent_orbit;
#[doc(no_inline)]
pub use ascent_track;
#[doc(no_inline)]
pub use hifitime;

pub use crate::csv::{
    bank_csv, clock_csv, deviations_csv, impact_csv, measurements_csv, measurements_header,
    trajectory_csv, BOUND_COLUMNS, CLOCK_COLUMNS, DEVIATION_COLUMNS, IMPACT_COLUMNS,
    MAX_COMPONENTS, TRAJECTORY_COLUMNS, TRUTH_COLUMNS,
};
pub use crate::envelope::{envelope_figure, EnvelopeSeries};
pub use crate::error::ReportError;
pub use crate::figure::{deviation_figure, FigureFormat, FIGURE_SIZE};
pub use crate::impact::impact_figure;
pub use crate::modes::{modes_envelope_figure, modes_figure, ModeEnvelope};
pub use crate::montecarlo::{montecarlo_page, ModeStats, PAPER_TABLE6_MEAN, PAPER_TABLE6_STD};
pub use crate::part::ModeReport;
pub use crate::rows::{RowFiles, StreamedRows};
pub use crate::smoothed::smoothed_figure;
pub use crate::summary::summary_json;
pub use crate::sweep::{sweep_figure, SweepLine, SweepSeries};
pub use crate::table::summary_table;

use ascent_track::TrackOutput;
use rayon::prelude::*;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// What to report: one scenario processed in one or more modes.
#[derive(Debug, Clone, PartialEq)]
pub struct ReportSet {
    /// Scenario name, as written into `summary.json` and the page.
    pub scenario: String,
    /// Random seed of the simulation, if the flight was simulated.
    pub seed: Option<u64>,
    /// One output per mode, in report order; no mode twice.
    pub outputs: Vec<TrackOutput>,
    /// Whether a truth exists (simulation): adds the `true_d*_m` columns and
    /// the dashed truth lines in the figures.
    pub truth: bool,
}

/// The files a call wrote, relative paths joined to the report directory.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Written {
    /// Every file written, in the order written.
    pub files: Vec<PathBuf>,
}

impl Written {
    /// The path of `report.html` (the last file written).
    pub fn report_html(&self) -> Option<&Path> {
        self.files
            .iter()
            .find(|p| p.file_name().is_some_and(|n| n == "report.html"))
            .map(PathBuf::as_path)
    }
}

/// Writes the whole report set of `set` into `dir` (created if missing).
///
/// Files are overwritten. An error names the file it was writing.
pub fn write_report_set(dir: &Path, set: &ReportSet) -> Result<Written, ReportError> {
    write_report_set_streamed(dir, set, &[])
}

/// As [`write_report_set`], for modes whose row tables were written as
/// they ran ([`RowFiles`]): those tables are not written again, and the
/// OEM is written from the rows `streamed` kept.
pub fn write_report_set_streamed(
    dir: &Path,
    set: &ReportSet,
    streamed: &[StreamedRows],
) -> Result<Written, ReportError> {
    check_modes(set)?;
    // Each mode's tables and each figure in each format are independent:
    // made side by side (the PNGs' rasterising and the per-measurement
    // tables are most of the report's time), then listed in the order of
    // the serial report (each mode's tables, its figures; then the modes').
    let (parts, modes) = rayon::join(
        || {
            set.outputs
                .par_iter()
                .map(|out| {
                    let rows = streamed.iter().find(|s| s.mode == out.mode);
                    ModeReport::make(dir, &set.scenario, set.truth, out, rows)
                })
                .collect::<Vec<_>>()
        },
        || modes_figures(set),
    );
    finish(dir, set, parts, modes)
}

/// As [`write_report_set`], with each mode's part made ahead by
/// [`ModeReport::make`] (one per output of `set`, in its order; e.g. each
/// as soon as its mode's run ended): what is left is the figure of every
/// mode, `summary.json` and the page.
pub fn write_report_set_from(
    dir: &Path,
    set: &ReportSet,
    parts: Vec<ModeReport>,
) -> Result<Written, ReportError> {
    check_modes(set)?;
    let of_parts = || parts.iter().map(|p| p.mode);
    let of_set = || set.outputs.iter().map(|o| o.mode);
    if !of_parts().eq(of_set()) {
        let names = |modes: &mut dyn Iterator<Item = ascent_track::Mode>| {
            modes.map(|m| m.as_str()).collect::<Vec<_>>().join(", ")
        };
        return Err(ReportError::PartsMismatch {
            parts: names(&mut of_parts()),
            set: names(&mut of_set()),
        });
    }
    let modes = modes_figures(set);
    finish(dir, set, parts, modes)
}

/// No mode twice: two outputs of one mode would write the same files.
fn check_modes(set: &ReportSet) -> Result<(), ReportError> {
    let mut seen = BTreeSet::new();
    for out in &set.outputs {
        if !seen.insert(out.mode) {
            return Err(ReportError::DuplicateMode {
                mode: out.mode.as_str().to_string(),
            });
        }
    }
    Ok(())
}

/// The figure of every mode as (SVG, PNG), when the set has a mode.
type ModesFigures = (
    Option<Result<Vec<u8>, ReportError>>,
    Option<Result<Vec<u8>, ReportError>>,
);

fn modes_figures(set: &ReportSet) -> ModesFigures {
    let title = modes::modes_title(&set.scenario, set.truth);
    let compared = |format| {
        (!set.outputs.is_empty()).then(|| modes_figure(&title, &set.outputs, set.truth, format))
    };
    rayon::join(
        || compared(FigureFormat::Svg),
        || compared(FigureFormat::Png),
    )
}

/// Writes the parts' figures, the modes' figure, `summary.json` and the
/// page; lists every file in the order of the serial report.
fn finish(
    dir: &Path,
    set: &ReportSet,
    parts: Vec<ModeReport>,
    (modes_svg, modes_png): ModesFigures,
) -> Result<Written, ReportError> {
    let figures = dir.join("figures");
    create_dir(&figures)?;
    let mut written = Written::default();
    let mut svgs = Svgs::default();
    for part in parts {
        written.files.extend(part.tables?.files);
        let mode = part.mode.as_str();
        let (pngs, vectors) = (part.pngs, part.vectors);
        let mut figure = |name: &str, svg, png| -> Result<String, ReportError> {
            write_figure(&figures, &format!("{name}_{mode}"), svg, png, &mut written)
        };
        let svg = figure("deviation", vectors.deviation, pngs.deviation)?;
        svgs.deviation.push((mode.to_string(), svg));
        if let (Some(svg), Some(png)) = (vectors.smoothed, pngs.smoothed) {
            svgs.smoothed
                .push((mode.to_string(), figure("smoothed", svg, png)?));
        }
        if let (Some(svg), Some(png)) = (vectors.impact, pngs.impact) {
            svgs.impact
                .push((mode.to_string(), figure("impact", svg, png)?));
        }
    }
    if let (Some(svg), Some(png)) = (modes_svg, modes_png) {
        svgs.modes = Some(write_figure(&figures, "modes", svg, png, &mut written)?);
    }
    let path = dir.join("summary.json");
    let json = summary_json(set);
    let text = serde_json::to_string_pretty(&json).map_err(|source| ReportError::Json {
        path: path.clone(),
        source,
    })?;
    write_file(&path, text.as_bytes())?;
    written.files.push(path);

    let path = dir.join("report.html");
    write_file(&path, html::page(set, &svgs).as_bytes())?;
    written.files.push(path);
    Ok(written)
}

/// The SVG text of each mode's figures, for the page: `(mode, svg)`.
#[derive(Default)]
pub(crate) struct Svgs {
    pub(crate) deviation: Vec<(String, String)>,
    pub(crate) smoothed: Vec<(String, String)>,
    pub(crate) impact: Vec<(String, String)>,
    /// Every mode on one figure (`figures/modes.svg`).
    pub(crate) modes: Option<String>,
}

/// Writes `figures/<stem>.svg` and `.png`; returns the SVG text.
fn write_figure(
    figures: &Path,
    stem: &str,
    svg: Result<Vec<u8>, ReportError>,
    png: Result<Vec<u8>, ReportError>,
    written: &mut Written,
) -> Result<String, ReportError> {
    let path = figures.join(format!("{stem}.svg"));
    let svg = svg.map_err(|e| e.at(&path))?;
    write_file(&path, &svg)?;
    written.files.push(path);
    let path = figures.join(format!("{stem}.png"));
    write_file(&path, &png.map_err(|e| e.at(&path))?)?;
    written.files.push(path);
    Ok(String::from_utf8_lossy(&svg).into_owned())
}

/// Spacing of the OEM's lines, s: the trajectory rows follow every
/// measurement epoch; an ephemeris at 1 Hz keeps its file small.
const OEM_STEP_S: f64 = 1.0;
const OEM_SLACK_S: f64 = 1e-3;

/// Which trajectory rows the OEM keeps: the first, then each at least
/// [`OEM_STEP_S`] after the last kept (keeping a kept set keeps it all).
#[derive(Debug, Clone, Copy)]
pub(crate) struct OemThinning {
    next_s: f64,
}

impl Default for OemThinning {
    fn default() -> Self {
        Self {
            next_s: f64::NEG_INFINITY,
        }
    }
}

impl OemThinning {
    pub(crate) fn keep(&mut self, t_s: f64) -> bool {
        // A millisecond of slack: receiver epochs drift by ns per second.
        let keep = t_s >= self.next_s - OEM_SLACK_S;
        if keep {
            self.next_s = t_s + OEM_STEP_S;
        }
        keep
    }
}

/// Creates a directory and its parents.
pub(crate) fn create_dir(dir: &Path) -> Result<(), ReportError> {
    std::fs::create_dir_all(dir).map_err(|source| ReportError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// Writes a whole file.
pub(crate) fn write_file(path: &Path, bytes: &[u8]) -> Result<(), ReportError> {
    std::fs::write(path, bytes).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })
}
