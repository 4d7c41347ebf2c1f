//! Monte Carlo envelope figures (the paper's figures 2–6): over many
//! launches of one nominal, the mean deviation along one axis, its min/max
//! envelope and mean ± σ envelope, and the estimation accuracy below.

use crate::canvas::{band, font, padded_range, render, Drawing, FigureFormat};
use crate::error::ReportError;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// Per-time statistics of one axis over Monte Carlo runs; all vectors the
/// same length as `t_s`. Deviations in metres (drawn in km), σ in metres.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnvelopeSeries {
    /// Name of the axis for the labels, e.g. `X` (aiming line).
    pub axis: String,
    /// Seconds from lift-off.
    pub t_s: Vec<f64>,
    /// Mean over runs of the estimated deviation from the nominal, m.
    pub mean_m: Vec<f64>,
    /// Smallest deviation over runs, m.
    pub min_m: Vec<f64>,
    /// Largest deviation over runs, m.
    pub max_m: Vec<f64>,
    /// Standard deviation over runs of the deviation, m.
    pub std_m: Vec<f64>,
    /// Mean over runs of the filter's 1σ, m (the estimation accuracy).
    pub sigma_mean_m: Vec<f64>,
    /// RMS over runs of estimate − truth, m, if known (drawn dashed beside
    /// the filter σ).
    pub error_rms_m: Option<Vec<f64>>,
    /// Mean over runs of √ of the posterior Cramér–Rao bound, m, if
    /// computed (drawn dotted beside the mean filter σ; a NaN is a time
    /// without it).
    pub bound_m: Option<Vec<f64>>,
}

impl EnvelopeSeries {
    /// Checks that every vector has the length of `t_s`.
    fn check(&self) -> Result<(), String> {
        let n = self.t_s.len();
        if n == 0 {
            return Err("no time point".into());
        }
        let mut lens = vec![
            ("mean_m", self.mean_m.len()),
            ("min_m", self.min_m.len()),
            ("max_m", self.max_m.len()),
            ("std_m", self.std_m.len()),
            ("sigma_mean_m", self.sigma_mean_m.len()),
        ];
        if let Some(r) = &self.error_rms_m {
            lens.push(("error_rms_m", r.len()));
        }
        if let Some(b) = &self.bound_m {
            lens.push(("bound_m", b.len()));
        }
        for (name, len) in lens {
            if len != n {
                return Err(format!("{name} has {len} points, t_s has {n}"));
            }
        }
        Ok(())
    }
}

/// Size of an envelope figure, pixels.
const ENVELOPE_SIZE: (u32, u32) = (1200, 800);

const MEAN: RGBColor = RGBColor(31, 90, 180);
const ACC: RGBColor = RGBColor(20, 120, 60);
const ERR: RGBColor = RGBColor(200, 40, 30);
const GREY_C: RGBColor = RGBColor(150, 150, 150);
const BOUND: RGBColor = RGBColor(110, 60, 160);

/// Draws one axis's envelope figure into `path`: SVG, or PNG when the
/// path ends in `.png`. The parent directory is created if missing.
pub fn envelope_figure(
    path: &Path,
    title: &str,
    series: &EnvelopeSeries,
) -> Result<(), ReportError> {
    series.check().map_err(|message| ReportError::BadSeries {
        path: path.to_path_buf(),
        message,
    })?;
    let format = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => FigureFormat::Png,
        _ => FigureFormat::Svg,
    };
    let bytes =
        render(&Envelope { title, s: series }, ENVELOPE_SIZE, format).map_err(|e| e.at(path))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::create_dir(dir)?;
    }
    crate::write_file(path, &bytes)
}

struct Envelope<'a> {
    title: &'a str,
    s: &'a EnvelopeSeries,
}

impl Drawing for Envelope<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let s = self.s;
        root.fill(&WHITE).map_err(e)?;
        let body = crate::figure::titled(root, self.title)?;
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 * 62 / 100);
        let km = |v: &[f64]| v.iter().map(|x| x / 1000.0).collect::<Vec<_>>();
        let (mean, min, max, std) = (km(&s.mean_m), km(&s.min_m), km(&s.max_m), km(&s.std_m));
        let lo_s: Vec<f64> = mean.iter().zip(&std).map(|(m, s)| m - s).collect();
        let hi_s: Vec<f64> = mean.iter().zip(&std).map(|(m, s)| m + s).collect();
        let t = &s.t_s;
        let t_lo = t.iter().copied().fold(0.0, f64::min);
        let t_hi = t.iter().copied().fold(t_lo + 1.0, f64::max);
        let (y_lo, y_hi) = padded_range(
            min.iter().chain(&max).chain(&lo_s).chain(&hi_s).copied(),
            0.08,
        );
        let mut chart = ChartBuilder::on(&top)
            .caption(format!("Deviation along {} over runs", s.axis), font(21))
            .margin(12)
            .margin_right(24)
            .x_label_area_size(34)
            .y_label_area_size(96)
            .build_cartesian_2d(t_lo..t_hi, y_lo..y_hi)
            .map_err(e)?;
        chart
            .configure_mesh()
            .light_line_style(RGBColor(238, 238, 238))
            .max_light_lines(1)
            .bold_line_style(RGBColor(200, 200, 200))
            .y_labels(6)
            .label_style(font(17))
            .axis_desc_style(font(19))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_desc(format!("Δ{}, km", s.axis))
            .draw()
            .map_err(e)?;
        chart
            .draw_series(std::iter::once(Polygon::new(
                band(t, &min, &max),
                GREY_C.mix(0.25).filled(),
            )))
            .map_err(e)?
            .label("min / max")
            .legend(|(x, y)| {
                Rectangle::new([(x, y - 6), (x + 20, y + 6)], GREY_C.mix(0.25).filled())
            });
        chart
            .draw_series(std::iter::once(Polygon::new(
                band(t, &lo_s, &hi_s),
                MEAN.mix(0.3).filled(),
            )))
            .map_err(e)?
            .label("mean ± σ")
            .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], MEAN.mix(0.3).filled()));
        chart
            .draw_series(LineSeries::new(
                t.iter().copied().zip(mean.iter().copied()),
                MEAN.stroke_width(2),
            ))
            .map_err(e)?
            .label("mean")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], MEAN.stroke_width(2)));
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.85))
            .border_style(GREY_C)
            .label_font(font(16))
            .draw()
            .map_err(e)?;

        let rms = s.error_rms_m.as_deref().unwrap_or(&[]);
        // The bound's points, None at a time without it (the line breaks).
        let bound: Vec<Option<(f64, f64)>> = t
            .iter()
            .zip(s.bound_m.as_deref().unwrap_or(&[]))
            .map(|(t, b)| b.is_finite().then_some((*t, *b)))
            .collect();
        let values = s.sigma_mean_m.iter().chain(rms).copied();
        let bound_values = bound.iter().flatten().map(|p| p.1);
        let (_, a_hi) = padded_range(values.chain(bound_values).chain([0.0]), 0.08);
        let mut acc = ChartBuilder::on(&bottom)
            .caption(format!("Estimation accuracy along {}", s.axis), font(21))
            .margin(12)
            .margin_right(24)
            .x_label_area_size(58)
            .y_label_area_size(96)
            .build_cartesian_2d(t_lo..t_hi, 0.0..a_hi)
            .map_err(e)?;
        acc.configure_mesh()
            .light_line_style(RGBColor(238, 238, 238))
            .max_light_lines(1)
            .bold_line_style(RGBColor(200, 200, 200))
            .y_labels(6)
            .label_style(font(17))
            .axis_desc_style(font(19))
            .x_label_formatter(&|v| format!("{v:.0}"))
            .y_label_formatter(&|v| format!("{v:.0}"))
            .y_desc("σ, m")
            .x_desc("t, s from lift-off")
            .draw()
            .map_err(e)?;
        acc.draw_series(LineSeries::new(
            t.iter().copied().zip(s.sigma_mean_m.iter().copied()),
            ACC.stroke_width(2),
        ))
        .map_err(e)?
        .label("mean filter σ")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], ACC.stroke_width(2)));
        if !rms.is_empty() {
            acc.draw_series(DashedLineSeries::new(
                t.iter().copied().zip(rms.iter().copied()),
                9,
                6,
                ERR.stroke_width(2),
            ))
            .map_err(e)?
            .label("RMS of estimate − truth")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 8, y)], ERR.stroke_width(2)));
        }
        let mut labelled = false;
        for run in bound.split(Option::is_none).filter(|r| !r.is_empty()) {
            let drawn = acc
                .draw_series(DashedLineSeries::new(
                    run.iter().flatten().copied(),
                    2,
                    5,
                    BOUND.stroke_width(3),
                ))
                .map_err(e)?;
            if !labelled {
                labelled = true;
                drawn
                    .label("mean √ posterior Cramér–Rao bound")
                    .legend(|(x, y)| PathElement::new([(x, y), (x + 3, y)], BOUND.stroke_width(3)));
            }
        }
        acc.configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.85))
            .border_style(GREY_C)
            .label_font(font(16))
            .draw()
            .map_err(e)?;
        Ok(())
    }
}
