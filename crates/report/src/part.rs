//! One mode's part of a report set: its tables and CCSDS products
//! written, its figures drawn in both formats.

use crate::csv::{
    bank_csv, clock_csv, deviations_csv, impact_csv, measurements_csv, trajectory_csv,
};
use crate::figure::{self, deviation_figure, FigureFormat};
use crate::{
    create_dir, impact, impact_figure, smoothed, smoothed_figure, write_file, OemThinning,
    ReportError, StreamedRows, Written,
};
use ascent_track::TrackOutput;
use std::path::Path;

/// One mode's part of a report set, made once its run ended: its tables
/// written, its figures drawn (written with the rest of the set by
/// [`crate::write_report_set_from`]).
pub struct ModeReport {
    pub(crate) mode: ascent_track::Mode,
    pub(crate) tables: Result<Written, ReportError>,
    pub(crate) pngs: Figures,
    pub(crate) vectors: Figures,
}

impl ModeReport {
    /// Writes `out`'s tables into `dir` (created if missing) and draws its
    /// figures, for the set of `scenario` (`truth`: whether a truth exists,
    /// as [`crate::ReportSet::truth`]); `streamed`, when its row tables were
    /// written as it ran. The tables and each figure's formats side by side.
    pub fn make(
        dir: &Path,
        scenario: &str,
        truth: bool,
        out: &TrackOutput,
        streamed: Option<&StreamedRows>,
    ) -> Self {
        let of = |format| Figures::of(scenario, truth, out, format);
        let (tables, (pngs, vectors)) = rayon::join(
            || {
                let mut written = Written::default();
                create_dir(dir)?;
                write_tables(dir, out, truth, streamed, &mut written).map(|()| written)
            },
            || rayon::join(|| of(FigureFormat::Png), || of(FigureFormat::Svg)),
        );
        Self {
            mode: out.mode,
            tables,
            pngs,
            vectors,
        }
    }
}

/// The figures of one mode in one format; the smoothed and impact-point
/// ones only when the run has them.
pub(crate) struct Figures {
    pub(crate) deviation: Result<Vec<u8>, ReportError>,
    pub(crate) smoothed: Option<Result<Vec<u8>, ReportError>>,
    pub(crate) impact: Option<Result<Vec<u8>, ReportError>>,
}

impl Figures {
    fn of(scenario: &str, truth: bool, out: &TrackOutput, format: FigureFormat) -> Self {
        let title = figure::deviation_title(scenario, out.mode);
        let smoothed = out.smoothed.as_ref().map(|smoothing| {
            let title = smoothed::smoothed_title(scenario, out.mode, truth);
            let rows = &smoothing.deviations;
            smoothed_figure(&title, &out.deviations, rows, truth, format)
        });
        let swaps_s: Vec<f64> = out
            .swaps
            .iter()
            .filter(|w| w.applied)
            .map(|w| w.t_s)
            .collect();
        let impact = (!out.impacts.is_empty()).then(|| {
            let title = impact::impact_title(scenario, out.mode);
            impact_figure(&title, &out.impacts, format)
        });
        Self {
            deviation: deviation_figure(&title, &out.deviations, truth, &swaps_s, format),
            smoothed,
            impact,
        }
    }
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

/// The estimate at the orbit epoch with its covariance, as a CCSDS OPM.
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
