//! The figure a study ends with: every mode on the same axes, per NSSK
//! position axis, the 3σ each mode claims and, with a truth, its |error|,
//! in metres on a log scale (radar's hundreds of metres and tight's
//! metres in one picture); over a Monte Carlo, the mean σ and the RMS
//! error.

use crate::canvas::{
    draw_legend, font, position_axes, render, stacked_panel, Drawing, FigureFormat,
};
use crate::error::ReportError;
use crate::figure::{titled, FIGURE_SIZE};
use ascent_track::{Mode, TrackOutput};
use plotters::coord::Shift;
use plotters::prelude::*;

/// The σ multiple drawn: an error beyond it is a 3σ outlier.
const SIGMAS: f64 = 3.0;
/// Floor of the log axis, m: errors below it are drawn on it.
const FLOOR_M: f64 = 0.1;

/// A mode's colour, the same in every panel.
fn colour(mode: Mode) -> RGBColor {
    match mode {
        Mode::Radar => RGBColor(31, 90, 180),
        Mode::Loose => RGBColor(40, 150, 60),
        Mode::Tight => RGBColor(220, 110, 20),
    }
}

/// One mode's curves on one axis: (t, 3σ) and (t, |error|).
struct Curves {
    mode: Mode,
    sigma: Vec<(f64, f64)>,
    error: Vec<(f64, f64)>,
}

struct ModesFigure<'a> {
    title: &'a str,
    panels: [(&'static str, Vec<Curves>); 3],
    /// Legend names of the dashed (σ) and solid (error) curves.
    names: [&'static str; 2],
}

/// One mode over a Monte Carlo, per NSSK position axis: report times,
/// the mean filter σ and the RMS error over the runs, m.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeEnvelope {
    /// The mode.
    pub mode: Mode,
    /// X, Y, Z: (t_s, mean σ m, RMS error m), equal lengths.
    pub axes: [(Vec<f64>, Vec<f64>, Vec<f64>); 3],
}

/// The Monte Carlo's figure of every mode: per axis the mean σ (dashed)
/// and the RMS error (solid) over the runs, on the same log axes.
pub fn modes_envelope_figure(
    title: &str,
    modes: &[ModeEnvelope],
    format: FigureFormat,
) -> Result<Vec<u8>, ReportError> {
    let floor = |t: &[f64], v: &[f64]| -> Vec<(f64, f64)> {
        t.iter().zip(v).map(|(t, v)| (*t, v.max(FLOOR_M))).collect()
    };
    let panel = |k: usize, caption: &'static str| {
        let curves = modes
            .iter()
            .filter_map(|m| {
                let (t, sigma, rms) = m.axes.get(k)?;
                Some(Curves {
                    mode: m.mode,
                    sigma: floor(t, sigma),
                    error: floor(t, rms),
                })
            })
            .collect();
        (caption, curves)
    };
    let [x, y, z] = position_axes().map(|(caption, _)| caption);
    let panels = [panel(0, x), panel(1, y), panel(2, z)];
    let names = ["mean σ", "RMS error"];
    render(
        &ModesFigure {
            title,
            panels,
            names,
        },
        FIGURE_SIZE,
        format,
    )
}

/// The title of the modes-compared figure.
pub(crate) fn modes_title(scenario: &str, truth: bool) -> String {
    let what = if truth { "|error| and 3σ" } else { "3σ" };
    format!("{scenario}: {what} of the position, every mode, NSSK")
}

/// Draws the modes of `outputs` on one figure; `truth` adds the errors.
pub fn modes_figure(
    title: &str,
    outputs: &[TrackOutput],
    truth: bool,
    format: FigureFormat,
) -> Result<Vec<u8>, ReportError> {
    let panels = position_axes().map(|(caption, pick)| {
        let curves = outputs
            .iter()
            .map(|o| {
                let rows = o.deviations.iter().map(|r| (r.t_s, pick(r)));
                Curves {
                    mode: o.mode,
                    sigma: rows
                        .clone()
                        .map(|(t, (_, s, _))| (t, (SIGMAS * s).max(FLOOR_M)))
                        .collect(),
                    error: rows
                        .filter_map(|(t, (d, _, tr))| {
                            let tr = tr.filter(|_| truth)?;
                            Some((t, (d - tr).abs().max(FLOOR_M)))
                        })
                        .collect(),
                }
            })
            .collect();
        (caption, curves)
    });
    let names = ["3σ", "|error|"];
    render(
        &ModesFigure {
            title,
            panels,
            names,
        },
        FIGURE_SIZE,
        format,
    )
}

impl Drawing for ModesFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = titled(root, self.title)?;
        let areas = body.split_evenly((3, 1));
        let all = || self.panels.iter().flat_map(|(_, c)| c);
        let points = || all().flat_map(|c| c.sigma.iter().chain(&c.error));
        let t_hi = points().map(|p| p.0).fold(1.0, f64::max);
        let y_hi = points().map(|p| p.1).fold(FLOOR_M * 10.0, f64::max) * 3.0;
        for (i, ((caption, curves), area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            let (legend, bottom) = (i == 0, i == 2);
            draw_panel(
                area,
                caption,
                curves,
                self.names,
                (t_hi, y_hi),
                (legend, bottom),
            )?;
        }
        Ok(())
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    curves: &[Curves],
    [sigma_name, error_name]: [&str; 2],
    (t_hi, y_hi): (f64, f64),
    (legend, bottom): (bool, bool),
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let mut chart = stacked_panel(
        area,
        caption,
        bottom,
        0.0..t_hi,
        (FLOOR_M..y_hi).log_scale(),
    )?;
    let x_fmt = |v: &f64| format!("{v:.0}");
    let y_fmt = |v: &f64| crate::canvas::metres(*v);
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(240, 240, 240))
        .max_light_lines(1)
        .bold_line_style(RGBColor(200, 200, 200))
        .x_labels(12)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font(17))
        .axis_desc_style(font(19))
        .y_desc("m, log scale");
    if bottom {
        mesh.x_desc("t, s from lift-off");
    }
    mesh.draw().map_err(e)?;
    for c in curves {
        let colour = colour(c.mode);
        let mode = c.mode.as_str();
        chart
            .draw_series(DashedLineSeries::new(
                c.sigma.iter().copied(),
                9,
                6,
                colour.stroke_width(2),
            ))
            .map_err(e)?
            .label(format!("{mode}: {sigma_name}"))
            .legend(move |(x, y)| PathElement::new([(x, y), (x + 8, y)], colour.stroke_width(2)));
        if !c.error.is_empty() {
            chart
                .draw_series(LineSeries::new(
                    c.error.iter().copied(),
                    colour.mix(0.8).stroke_width(1),
                ))
                .map_err(e)?
                .label(format!("{mode}: {error_name}"))
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(1))
                });
        }
    }
    if !legend {
        return Ok(());
    }
    // One legend, on the top panel, for all three.
    draw_legend(&mut chart, SeriesLabelPosition::LowerRight, 15)?;
    Ok(())
}
