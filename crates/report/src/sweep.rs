//! The figure of a fusion study (`figures/sweep_<param>.svg` / `.png`):
//! accuracy at cutoff and σ(H_max) against the swept parameter, one line
//! per mode.

use crate::canvas::{draw_legend, font, render, Drawing, FigureFormat};
use crate::error::ReportError;
use ascent_track::Mode;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

/// One mode's values at each point of a sweep; `None` where undefined
/// (e.g. no run reached a closed orbit). Same length as the labels.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepLine {
    /// The mode.
    pub mode: Mode,
    /// RMS over runs of the position error at cutoff, m.
    pub position_rms_m: Vec<Option<f64>>,
    /// Standard deviation over runs of the apogee height error, km.
    pub sigma_hmax_km: Vec<Option<f64>>,
    /// √ of the mean posterior Cramér–Rao bound of the position at
    /// cutoff, m, where computed (`[filter] posterior_bound`; drawn dashed
    /// under the RMS).
    pub position_bound_m: Vec<Option<f64>>,
}

/// What a sweep figure shows.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepSeries {
    /// The swept key (the x axis' title), e.g. `gnss.pseudorange_sigma_m`.
    pub param: String,
    /// The values as given, one per point (the x tick labels).
    pub labels: Vec<String>,
    /// The values as numbers, when they all are: a numeric x axis
    /// (logarithmic when all are positive and span a factor of 10 or
    /// more); `None`: one category per value, in the order given.
    pub numeric: Option<Vec<f64>>,
    /// One line per mode.
    pub lines: Vec<SweepLine>,
}

impl SweepSeries {
    fn check(&self) -> Result<(), String> {
        let n = self.labels.len();
        if n == 0 {
            return Err("no value".into());
        }
        if let Some(x) = &self.numeric {
            if x.len() != n || x.iter().any(|v| !v.is_finite()) {
                return Err(format!("{} numeric values for {n} labels", x.len()));
            }
        }
        for l in &self.lines {
            let lens = [&l.position_rms_m, &l.sigma_hmax_km, &l.position_bound_m];
            if lens.iter().any(|v| v.len() != n) {
                return Err(format!("mode {}: not {n} values", l.mode));
            }
        }
        Ok(())
    }

    /// The x of each point, the axis range, and whether the axis is
    /// logarithmic.
    fn positions(&self) -> (Vec<f64>, (f64, f64), bool) {
        let n = self.labels.len();
        match &self.numeric {
            Some(x) => {
                let lo = x.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = x.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                if lo > 0.0 && hi / lo >= 10.0 {
                    let pad = (hi / lo).powf(0.06);
                    (x.clone(), (lo / pad, hi * pad), true)
                } else {
                    let span = if hi > lo { hi - lo } else { lo.abs().max(1.0) };
                    (x.clone(), (lo - 0.06 * span, hi + 0.06 * span), false)
                }
            }
            None => (
                (0..n).map(|i| i as f64).collect(),
                (-0.5, n as f64 - 0.5),
                false,
            ),
        }
    }
}

/// Size of a sweep figure, pixels.
const SWEEP_SIZE: (u32, u32) = (1200, 900);

/// The colour of a mode's line in sweep figures.
fn mode_colour(mode: Mode) -> RGBColor {
    match mode {
        Mode::Radar => RGBColor(200, 40, 30),
        Mode::Loose => RGBColor(230, 140, 20),
        Mode::Tight => RGBColor(31, 90, 180),
    }
}

/// What a mode fuses, for legends.
fn mode_text(mode: Mode) -> &'static str {
    match mode {
        Mode::Radar => "radar only",
        Mode::Loose => "radar + receiver solutions",
        Mode::Tight => "radar + pseudoranges and rates",
    }
}

/// Draws a sweep figure into `path`: SVG, or PNG when the path ends in
/// `.png`. The parent directory is created if missing.
pub fn sweep_figure(path: &Path, title: &str, series: &SweepSeries) -> Result<(), ReportError> {
    series.check().map_err(|message| ReportError::BadSeries {
        path: path.to_path_buf(),
        message,
    })?;
    let format = match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("png") => FigureFormat::Png,
        _ => FigureFormat::Svg,
    };
    let bytes =
        render(&SweepFigure { title, s: series }, SWEEP_SIZE, format).map_err(|e| e.at(path))?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        crate::create_dir(dir)?;
    }
    crate::write_file(path, &bytes)
}

struct SweepFigure<'a> {
    title: &'a str,
    s: &'a SweepSeries,
}

/// One panel: a quantity per mode on a logarithmic y axis.
struct Panel<'a> {
    caption: &'a str,
    y_desc: &'a str,
    values: Vec<(Mode, &'a [Option<f64>])>,
    /// Bounds under `values`, drawn dashed in the mode's colour.
    bounds: Vec<(Mode, &'a [Option<f64>])>,
}

impl Drawing for SweepFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = crate::figure::titled(root, self.title)?;
        let (top, bottom) = body.split_vertically(body.dim_in_pixel().1 / 2);
        let s = self.s;
        let pos = Panel {
            caption: "Position error at cutoff, RMS over runs",
            y_desc: "position RMS, m",
            values: s
                .lines
                .iter()
                .map(|l| (l.mode, l.position_rms_m.as_slice()))
                .collect(),
            bounds: s
                .lines
                .iter()
                .map(|l| (l.mode, l.position_bound_m.as_slice()))
                .collect(),
        };
        let hmax = Panel {
            caption: "Apogee height error, σ over runs (table 6's σ(H_max))",
            y_desc: "σ(H_max), km",
            values: s
                .lines
                .iter()
                .map(|l| (l.mode, l.sigma_hmax_km.as_slice()))
                .collect(),
            bounds: Vec::new(),
        };
        draw_panel(&top, s, &pos, false)?;
        draw_panel(&bottom, s, &hmax, true)
    }
}

/// A value for a log-axis tick: as few digits as it needs.
fn tick(v: f64) -> String {
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 1.0 {
        trim(format!("{v:.1}"))
    } else if a >= 0.01 {
        trim(format!("{v:.3}"))
    } else {
        format!("{v:.1e}")
    }
}

fn trim(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &SweepSeries,
    p: &Panel<'_>,
    bottom: bool,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let (x, (x_lo, x_hi), log_x) = s.positions();
    let positive = p
        .values
        .iter()
        .chain(&p.bounds)
        .flat_map(|(_, v)| v.iter().flatten().copied())
        .filter(|v| v.is_finite() && *v > 0.0);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in positive {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        (lo, hi) = (1.0, 10.0);
    }
    // At least a factor of 4 shown, a margin below, and room above the
    // data for the legend.
    let mid = (lo * hi).sqrt();
    let half = (hi / lo).sqrt().max(2.0) * 1.25;
    let (y_lo, y_hi) = (mid / half, mid * half * half.powf(0.8));
    let y_keys = log_ticks(y_lo, y_hi);

    // Ticks at the swept values (at most about a dozen labels).
    let step = x.len().div_ceil(12).max(1);
    let keys: Vec<f64> = x.iter().copied().step_by(step).collect();
    let label_at = |v: &f64| -> String {
        x.iter()
            .position(|p| (p - v).abs() <= 1e-9 * (1.0 + p.abs()))
            .map_or(String::new(), |i| s.labels[i].clone())
    };
    let mut chart = ChartBuilder::on(area)
        .caption(p.caption, font(21))
        .margin_left(12)
        .margin_right(24)
        .margin_top(6)
        .margin_bottom(if bottom { 4 } else { 10 })
        .x_label_area_size(if bottom { 64 } else { 34 })
        .y_label_area_size(96)
        .build_cartesian_2d(
            Ticked {
                lo: x_lo,
                hi: x_hi,
                log: log_x,
                keys,
            },
            Ticked {
                lo: y_lo,
                hi: y_hi,
                log: true,
                keys: y_keys,
            },
        )
        .map_err(e)?;
    let y_fmt = |v: &f64| tick(*v);
    let x_desc = format!(
        "{}{}",
        s.param,
        match (&s.numeric, log_x) {
            (None, _) => "",
            (Some(_), true) => " (log scale)",
            (Some(_), false) => "",
        }
    );
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(240, 240, 240))
        .bold_line_style(RGBColor(200, 200, 200))
        .y_labels(8)
        .x_label_formatter(&label_at)
        .y_label_formatter(&y_fmt)
        .label_style(font(17))
        .axis_desc_style(font(19))
        .y_desc(p.y_desc);
    if bottom {
        mesh.x_desc(x_desc);
    }
    mesh.draw().map_err(e)?;

    let points = |values: &[Option<f64>]| -> Vec<Option<(f64, f64)>> {
        x.iter()
            .zip(values.iter())
            .map(|(x, v)| v.filter(|v| v.is_finite() && *v > 0.0).map(|v| (*x, v)))
            .collect()
    };
    let mut dashed = false;
    for (mode, values) in &p.bounds {
        let colour = mode_colour(*mode);
        for run in points(values).split(Option::is_none) {
            let run: Vec<(f64, f64)> = run.iter().flatten().copied().collect();
            if run.len() > 1 {
                dashed = true;
                chart
                    .draw_series(DashedLineSeries::new(run, 8, 6, colour.stroke_width(2)))
                    .map_err(e)?;
            }
        }
    }
    if dashed {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())
            .map_err(e)?
            .label("dashed: √ posterior Cramér–Rao bound")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 8, y)], BLACK.stroke_width(2)));
    }
    for (mode, values) in &p.values {
        let colour = mode_colour(*mode);
        let pts = points(values);
        // A line through each run of consecutive defined points.
        for run in pts.split(Option::is_none) {
            let run: Vec<(f64, f64)> = run.iter().flatten().copied().collect();
            if run.len() > 1 {
                chart
                    .draw_series(LineSeries::new(run, colour.stroke_width(3)))
                    .map_err(e)?;
            }
        }
        chart
            .draw_series(
                pts.iter()
                    .flatten()
                    .map(|&(x, y)| Circle::new((x, y), 6, colour.filled())),
            )
            .map_err(e)?
            .label(format!("{mode} — {}", mode_text(*mode)))
            .legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new([(0, 0), (24, 0)], colour.stroke_width(3))
                    + Circle::new((12, 0), 5, colour.filled())
            });
    }
    draw_legend(&mut chart, SeriesLabelPosition::UpperRight, 16)?;
    Ok(())
}

/// An axis, linear or logarithmic, with ticks exactly at given values
/// (the swept ones, or a 1-2-5 sequence).
struct Ticked {
    lo: f64,
    hi: f64,
    log: bool,
    keys: Vec<f64>,
}

/// Ticks of a logarithmic axis from `lo` to `hi` (both > 0): 1-2-5 in
/// each decade; 1-3, or only the decades, when that is too many; 1 to 9
/// when too few.
fn log_ticks(lo: f64, hi: f64) -> Vec<f64> {
    let pick = |mantissas: &[u32]| -> Vec<f64> {
        let mut out = Vec::new();
        let first = lo.log10().floor() as i32;
        let last = hi.log10().ceil() as i32;
        for k in first..=last {
            for m in mantissas {
                // Through the decimal text: exactly the nearest double.
                let v: f64 = format!("{m}e{k}").parse().unwrap_or(f64::NAN);
                if v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9) {
                    out.push(v);
                }
            }
        }
        out
    };
    let ticks = pick(&[1, 2, 5]);
    let thirds = pick(&[1, 3]);
    if ticks.len() > 10 && thirds.len() <= 10 {
        thirds
    } else if ticks.len() > 10 {
        pick(&[1])
    } else if ticks.len() < 4 {
        pick(&[1, 2, 3, 4, 5, 6, 7, 8, 9])
    } else {
        ticks
    }
}

impl Ranged for Ticked {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, v: &f64, limit: (i32, i32)) -> i32 {
        let f = if self.log {
            (v.max(f64::MIN_POSITIVE) / self.lo).ln() / (self.hi / self.lo).ln()
        } else {
            (v - self.lo) / (self.hi - self.lo)
        };
        limit.0 + (f * (limit.1 - limit.0) as f64).round() as i32
    }

    fn key_points<H: plotters::coord::ranged1d::KeyPointHint>(&self, _hint: H) -> Vec<f64> {
        self.keys.clone()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(numeric: bool) -> SweepSeries {
        SweepSeries {
            param: "gnss.pseudorange_sigma_m".into(),
            labels: vec!["0.5".into(), "2".into(), "10".into()],
            numeric: numeric.then(|| vec![0.5, 2.0, 10.0]),
            lines: vec![
                SweepLine {
                    mode: Mode::Radar,
                    position_rms_m: vec![Some(300.0); 3],
                    sigma_hmax_km: vec![Some(9.0), None, Some(9.5)],
                    position_bound_m: vec![None; 3],
                },
                SweepLine {
                    mode: Mode::Tight,
                    position_rms_m: vec![Some(2.0), Some(5.0), Some(20.0)],
                    sigma_hmax_km: vec![Some(0.01), Some(0.03), Some(0.1)],
                    position_bound_m: vec![Some(1.5), Some(4.0), Some(15.0)],
                },
            ],
        }
    }

    #[test]
    fn draws_numeric_and_categorical_axes_in_both_formats() {
        let dir = std::env::temp_dir().join(format!("ascent-sweep-fig-{}", std::process::id()));
        for numeric in [true, false] {
            for ext in ["svg", "png"] {
                let path = dir.join(format!("sweep_{numeric}.{ext}"));
                sweep_figure(&path, "a sweep", &series(numeric)).unwrap();
                assert!(std::fs::metadata(&path).unwrap().len() > 1000);
            }
        }
        let svg = std::fs::read_to_string(dir.join("sweep_true.svg")).unwrap();
        assert!(svg.contains("position RMS, m") && svg.contains("σ(H_max), km"));
        assert!(svg.contains("tight — radar + pseudoranges and rates"));
        assert!(svg.contains("dashed: √ posterior Cramér–Rao bound"));
        assert!(
            svg.contains(">\n10\n<") && svg.contains(">\n0.5\n<"),
            "ticks at the values"
        );
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn mismatched_lengths_are_refused() {
        let mut s = series(true);
        s.lines[0].position_rms_m.pop();
        let e = sweep_figure(Path::new("x.svg"), "t", &s).unwrap_err();
        assert!(e.to_string().contains("radar"), "{e}");
        let mut s = series(true);
        s.lines[1].position_bound_m.pop();
        let e = sweep_figure(Path::new("x.svg"), "t", &s).unwrap_err();
        assert!(e.to_string().contains("tight"), "{e}");
    }

    #[test]
    fn ticks_read_well() {
        assert_eq!(tick(2.0), "2");
        assert_eq!(tick(0.5), "0.5");
        assert_eq!(tick(250.0), "250");
        assert_eq!(tick(0.02), "0.02");
        assert_eq!(
            log_ticks(1.5, 300.0),
            [2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0]
        );
        assert_eq!(log_ticks(0.001, 1e4).len(), 8);
        assert_eq!(
            log_ticks(0.02, 200.0),
            [0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 30.0, 100.0]
        );
        assert_eq!(log_ticks(20.0, 45.0), [20.0, 30.0, 40.0]);
    }
}
