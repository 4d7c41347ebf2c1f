//! The post-flight figure of one mode: the filtered and the smoothed
//! position on each NSSK axis, in metres, each with its ±1σ band. With a
//! truth both errors (estimate − truth) are drawn; without one, the
//! filtered estimate's departure from the smoothed one, the smoothed
//! estimate being the better reference the flight gives.

use crate::canvas::{
    band, draw_legend, draw_time_mesh, legend_corner, metres, padded_range, position_axes, render,
    stacked_panel, Drawing, FigureFormat,
};
use crate::error::ReportError;
use crate::figure::{titled, FIGURE_SIZE};
use ascent_track::records::DeviationRow;
use ascent_track::Mode;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour of the filtered estimate.
const FILTERED: RGBColor = RGBColor(31, 90, 180);
/// Colour of the smoothed estimate.
const SMOOTHED: RGBColor = RGBColor(220, 110, 20);

/// The title of a mode's smoothing figure.
pub(crate) fn smoothed_title(scenario: &str, mode: Mode, truth: bool) -> String {
    let what = if truth {
        "error of the filtered and the smoothed position"
    } else {
        "filtered − smoothed position"
    };
    format!("{scenario}: {what}, NSSK, {} mode", mode.as_str())
}

/// One axis: per report time the filtered and smoothed curves (m) and σ.
#[derive(Default)]
struct Panel {
    caption: String,
    t: Vec<f64>,
    filtered: Vec<f64>,
    filtered_sigma: Vec<f64>,
    /// Empty without a truth (the smoothed curve is then the zero line).
    smoothed: Vec<f64>,
    smoothed_sigma: Vec<f64>,
}

struct SmoothedFigure<'a> {
    title: &'a str,
    truth: bool,
    panels: [Panel; 3],
}

/// Draws the figure from the filtered reports and the smoothed ones at
/// the same times (rows of `filtered` with no smoothed row are skipped).
/// `truth` says the rows carry one: the curves are then errors.
pub fn smoothed_figure(
    title: &str,
    filtered: &[DeviationRow],
    smoothed: &[DeviationRow],
    truth: bool,
    format: FigureFormat,
) -> Result<Vec<u8>, ReportError> {
    let panels = position_axes().map(|(caption, pick)| {
        let mut p = Panel {
            caption: format!("{caption}, m"),
            ..Panel::default()
        };
        let mut f = filtered.iter().peekable();
        for s in smoothed {
            while f.next_if(|r| r.t_s < s.t_s).is_some() {}
            let Some(fr) = f.next_if(|r| r.t_s == s.t_s) else {
                continue;
            };
            let ((df, sf, tf), (ds, ss, ts)) = (pick(fr), pick(s));
            let reference = if truth { tf.zip(ts) } else { Some((ds, ds)) };
            let Some((tf, ts)) = reference else {
                continue;
            };
            p.t.push(s.t_s);
            p.filtered.push(df - tf);
            p.filtered_sigma.push(sf);
            p.smoothed_sigma.push(ss);
            if truth {
                p.smoothed.push(ds - ts);
            }
        }
        p
    });
    let figure = SmoothedFigure {
        title,
        truth,
        panels,
    };
    render(&figure, FIGURE_SIZE, format)
}

impl Drawing for SmoothedFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = titled(root, self.title)?;
        let areas = body.split_evenly((3, 1));
        let t = &self.panels[0].t;
        let t_lo = t.first().copied().unwrap_or(0.0).min(0.0);
        let t_hi = t.last().copied().unwrap_or(600.0).max(t_lo + 1.0);
        for (i, (panel, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            self.draw_panel(area, panel, (t_lo, t_hi), i == 2)?;
        }
        Ok(())
    }
}

impl SmoothedFigure<'_> {
    fn draw_panel<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        p: &Panel,
        (t_lo, t_hi): (f64, f64),
        bottom: bool,
    ) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let neg = |v: &[f64]| v.iter().map(|s| -s).collect::<Vec<f64>>();
        let (y_lo, y_hi) = padded_range(
            p.filtered
                .iter()
                .chain(&p.smoothed)
                .chain(&p.filtered_sigma)
                .copied()
                .chain(neg(&p.filtered_sigma))
                .chain([0.0]),
            0.08,
        );
        let mut chart = stacked_panel(area, &p.caption, bottom, t_lo..t_hi, y_lo..y_hi)?;
        let decimals = if y_hi - y_lo >= 20.0 { 0 } else { 1 };
        let y_fmt = move |v: &f64| format!("{v:.decimals$}");
        let y_desc = if self.truth { "error, m" } else { "m" };
        draw_time_mesh(&mut chart, &y_fmt, y_desc, bottom)?;
        for (sigma, colour, name) in [
            (&p.filtered_sigma, FILTERED, "filtered"),
            (&p.smoothed_sigma, SMOOTHED, "smoothed"),
        ] {
            let rms = rms(sigma);
            chart
                .draw_series(std::iter::once(Polygon::new(
                    band(&p.t, &neg(sigma), sigma),
                    colour.mix(0.22).filled(),
                )))
                .map_err(e)?
                .label(format!("±1σ {name} (RMS {})", metres(rms)))
                .legend(move |(x, y)| {
                    Rectangle::new([(x, y - 6), (x + 20, y + 6)], colour.mix(0.22).filled())
                });
        }
        let curves = [
            (&p.filtered, FILTERED, "filtered"),
            (&p.smoothed, SMOOTHED, "smoothed"),
        ];
        for (values, colour, name) in curves.into_iter().filter(|c| !c.0.is_empty()) {
            let label = if self.truth {
                format!("{name} − truth (RMS {})", metres(rms(values)))
            } else {
                format!("filtered − smoothed (RMS {})", metres(rms(values)))
            };
            chart
                .draw_series(LineSeries::new(
                    p.t.iter().copied().zip(values.iter().copied()),
                    colour.stroke_width(2),
                ))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new([(x, y), (x + 20, y)], colour.stroke_width(2))
                });
        }
        draw_legend(
            &mut chart,
            legend_corner(points(p), (t_lo, t_hi), (y_lo, y_hi)),
            16,
        )?;
        Ok(())
    }
}

/// Every point a panel draws: both curves and the band edges.
fn points(p: &Panel) -> impl Iterator<Item = (f64, f64)> + '_ {
    let sigmas = p.filtered_sigma.iter().zip(&p.smoothed_sigma);
    let edges =
        p.t.iter()
            .zip(sigmas)
            .flat_map(|(&t, (&f, &s))| [(t, f), (t, -f), (t, s), (t, -s)]);
    curve(&p.t, &p.filtered)
        .chain(curve(&p.t, &p.smoothed))
        .chain(edges)
}

/// The points (t, v) of a curve.
fn curve<'a>(t: &'a [f64], v: &'a [f64]) -> impl Iterator<Item = (f64, f64)> + 'a {
    t.iter().copied().zip(v.iter().copied())
}

/// Root mean square; NaN for no values.
fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}
