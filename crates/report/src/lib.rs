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
    let mut seen = BTreeSet::new();
    for out in &set.outputs {
        if !seen.insert(out.mode) {
            return Err(ReportError::DuplicateMode {
                mode: out.mode.as_str().to_string(),
            });
        }
    }
    let figures = dir.join("figures");
    create_dir(&figures)?;
    let mut written = Written::default();
    let mut svgs = Svgs::default();
    // Each mode's tables and each figure in each format are independent:
    // made side by side (the PNGs' rasterising and the per-measurement
    // tables are most of the report's time), then listed in the order of
    // the serial report (each mode's tables, its figures; then the modes').
    let title = modes::modes_title(&set.scenario, set.truth);
    let compared = |format| {
        (!set.outputs.is_empty()).then(|| modes_figure(&title, &set.outputs, set.truth, format))
    };
    let (per_mode, (modes_svg, modes_png)) = rayon::join(
        || {
            set.outputs
                .par_iter()
                .map(|out| {
                    let rows = streamed.iter().find(|s| s.mode == out.mode);
                    let of = |format| Figures::of(set, out, format);
                    let (tables, (pngs, vectors)) = rayon::join(
                        || {
                            let mut written = Written::default();
                            write_tables(dir, out, set.truth, rows, &mut written).map(|()| written)
                        },
                        || rayon::join(|| of(FigureFormat::Png), || of(FigureFormat::Svg)),
                    );
                    (tables, pngs, vectors)
                })
                .collect::<Vec<_>>()
        },
        || {
            rayon::join(
                || compared(FigureFormat::Svg),
                || compared(FigureFormat::Png),
            )
        },
    );
    for (out, (tables, pngs, vectors)) in set.outputs.iter().zip(per_mode) {
        written.files.extend(tables?.files);
        let mode = out.mode.as_str();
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

/// The estimate at the orbit epoch with its covariance, as a CCSDS OPM.
/// The figures of one mode in one format; the smoothed and impact-point
/// ones only when the run has them.
struct Figures {
    deviation: Result<Vec<u8>, ReportError>,
    smoothed: Option<Result<Vec<u8>, ReportError>>,
    impact: Option<Result<Vec<u8>, ReportError>>,
}

impl Figures {
    fn of(set: &ReportSet, out: &TrackOutput, format: FigureFormat) -> Self {
        let title = figure::deviation_title(&set.scenario, out.mode);
        let smoothed = out.smoothed.as_ref().map(|smoothing| {
            let title = smoothed::smoothed_title(&set.scenario, out.mode, set.truth);
            let (rows, truth) = (&smoothing.deviations, set.truth);
            smoothed_figure(&title, &out.deviations, rows, truth, format)
        });
        let swaps_s: Vec<f64> = out
            .swaps
            .iter()
            .filter(|w| w.applied)
            .map(|w| w.t_s)
            .collect();
        let impact = (!out.impacts.is_empty()).then(|| {
            let title = impact::impact_title(&set.scenario, out.mode);
            impact_figure(&title, &out.impacts, format)
        });
        Self {
            deviation: deviation_figure(&title, &out.deviations, set.truth, &swaps_s, format),
            smoothed,
            impact,
        }
    }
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

/// Writes a mode's tables and CCSDS products.
fn write_tables(
    dir: &Path,
    out: &TrackOutput,
    truth: bool,
    streamed: Option<&StreamedRows>,
    written: &mut Written,
) -> Result<(), ReportError> {
    let mode = out.mode.as_str();
    let text = deviations_csv(&out.deviations, truth);
    write_table(dir, format!("deviations_{mode}.csv"), &text, written)?;
    if let Some(smoothing) = &out.smoothed {
        let text = deviations_csv(&smoothing.deviations, truth);
        write_table(
            dir,
            format!("deviations_smoothed_{mode}.csv"),
            &text,
            written,
        )?;
    }
    if let Some(text) = impact_csv(&out.impacts) {
        write_table(dir, format!("impact_{mode}.csv"), &text, written)?;
    }
    if let Some(bank) = &out.bank {
        write_table(dir, format!("bank_{mode}.csv"), &bank_csv(bank), written)?;
    }
    let trajectory = match streamed {
        Some(rows) => {
            written.files.extend(rows.files.iter().cloned());
            &rows.oem
        }
        None => {
            write_row_tables(dir, out, written)?;
            &out.trajectory
        }
    };
    if let Some(state) = &out.cutoff.state {
        write_table(
            dir,
            format!("cutoff_{mode}.opm"),
            &cutoff_opm(state),
            written,
        )?;
        let liftoff = hifitime::Epoch::from_tai_seconds(state.epoch_tai_s - out.cutoff.t_s);
        if let Some(text) = trajectory_oem(trajectory, liftoff) {
            write_table(dir, format!("trajectory_{mode}.oem"), &text, written)?;
        }
    }
    Ok(())
}

/// Writes a mode's per-measurement tables from the rows its run kept.
fn write_row_tables(
    dir: &Path,
    out: &TrackOutput,
    written: &mut Written,
) -> Result<(), ReportError> {
    let mode = out.mode.as_str();
    let text = trajectory_csv(&out.trajectory);
    write_table(dir, format!("trajectory_{mode}.csv"), &text, written)?;
    if let Some(text) = clock_csv(&out.trajectory) {
        write_table(dir, format!("clock_{mode}.csv"), &text, written)?;
    }
    let name = format!("measurements_{mode}.csv");
    let text = measurements_csv(&out.measurements).map_err(|e| e.at(&dir.join(&name)))?;
    write_table(dir, name, &text, written)
}

/// Writes `text` as `dir/name` and lists the file in `written`.
fn write_table(
    dir: &Path,
    name: String,
    text: &str,
    written: &mut Written,
) -> Result<(), ReportError> {
    let path = dir.join(name);
    write_file(&path, text.as_bytes())?;
    written.files.push(path);
    Ok(())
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

/// The estimated trajectory as a CCSDS OEM with its covariance, a line
/// per second (`liftoff` turns seconds from lift-off into epochs; it is
/// also the creation date, so the file does not change from run to run).
fn trajectory_oem(
    rows: &[ascent_track::records::TrajectoryRow],
    liftoff: hifitime::Epoch,
) -> Option<String> {
    let mut thinning = OemThinning::default();
    let lines: Vec<ascent_orbit::oem::OemLine> = rows
        .iter()
        .filter(|r| thinning.keep(r.t_s))
        .map(|r| ascent_orbit::oem::OemLine {
            epoch: liftoff + hifitime::Duration::from_seconds(r.t_s),
            r_m: [r.x_m, r.y_m, r.z_m].into(),
            v_mps: [r.vx_mps, r.vy_mps, r.vz_mps].into(),
            covariance: r.covariance_ecef,
        })
        .collect();
    ascent_orbit::oem::write_oem("LAUNCHER", liftoff, &lines)
}

fn cutoff_opm(s: &ascent_track::records::CutoffState) -> String {
    let epoch = hifitime::Epoch::from_tai_seconds(s.epoch_tai_s);
    ascent_orbit::opm::write_opm_with_covariance(
        "LAUNCHER",
        epoch,
        &s.r_ecef_m.into(),
        &s.v_ecef_mps.into(),
        Some(&s.covariance),
    )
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
