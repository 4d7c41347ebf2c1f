//! The paper's figure 1 for one mode: the deviation of the estimated
//! trajectory from the nominal along X, Y, Z of NSSK, in km against
//! seconds from lift-off, with its ±1σ band, the true deviation (dashed)
//! and a mark at the right for the reference value, where a truth exists.

pub use crate::canvas::FigureFormat;
use crate::canvas::{
    band, draw_legend, draw_time_mesh, font, legend_corner, metres, padded_range, position_axes,
    render, stacked_panel, Drawing,
};
use crate::error::ReportError;
use ascent_track::records::DeviationRow;
use ascent_track::Mode;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Pixel size of the figures (width, height); the SVG has the same
/// view box.
pub const FIGURE_SIZE: (u32, u32) = (1200, 900);

/// Colour of the estimate and its band.
const EST: RGBColor = RGBColor(31, 90, 180);
/// Colour of the truth and the reference mark.
const TRUTH: RGBColor = RGBColor(200, 40, 30);
/// Colour of the lines at nominal swaps.
const SWAP: RGBColor = RGBColor(90, 90, 90);

/// The title of a mode's figure.
pub(crate) fn deviation_title(scenario: &str, mode: Mode) -> String {
    let what = match mode {
        Mode::Radar => "radar only",
        Mode::Loose => "radar + receiver solutions",
        Mode::Tight => "radar + pseudoranges and rates",
    };
    format!(
        "Figure 1 — {scenario}: deviation from nominal, NSSK — {} mode ({what})",
        mode.as_str()
    )
}

/// One axis of the figure.
struct Panel {
    caption: &'static str,
    y_desc: &'static str,
    t: Vec<f64>,
    /// Estimated deviation, km.
    d: Vec<f64>,
    /// 1σ, km.
    s: Vec<f64>,
    /// True deviation, km (only rows that have it).
    truth: Vec<(f64, f64)>,
    /// Times of the nominal swaps taken, s: the deviation is from the new
    /// table after each, so the curves may jump there.
    swaps_s: Vec<f64>,
}

struct DeviationFigure<'a> {
    title: &'a str,
    panels: [Panel; 3],
}

/// Draws figure 1 for the rows of one mode; `truth` adds the dashed true
/// deviation and the reference mark (the true deviation at the last time);
/// a vertical line marks each nominal swap in `swaps_s`.
///
/// Rows are expected in time order; an empty table gives empty axes.
pub fn deviation_figure(
    title: &str,
    rows: &[DeviationRow],
    truth: bool,
    swaps_s: &[f64],
    format: FigureFormat,
) -> Result<Vec<u8>, ReportError> {
    let [x, y, z] = position_axes();
    let picks = [
        (x.0, "ΔX, km", x.1),
        (y.0, "ΔY, km", y.1),
        (z.0, "ΔZ, km", z.1),
    ];
    let panels = picks.map(|(caption, y_desc, pick)| {
        let mut p = Panel {
            caption,
            y_desc,
            t: Vec::with_capacity(rows.len()),
            d: Vec::with_capacity(rows.len()),
            s: Vec::with_capacity(rows.len()),
            truth: Vec::new(),
            swaps_s: swaps_s.to_vec(),
        };
        for r in rows {
            let (d, s, tr) = pick(r);
            p.t.push(r.t_s);
            p.d.push(d / 1000.0);
            p.s.push(s / 1000.0);
            if let (true, Some(tr)) = (truth, tr) {
                p.truth.push((r.t_s, tr / 1000.0));
            }
        }
        p
    });
    render(&DeviationFigure { title, panels }, FIGURE_SIZE, format)
}

impl Drawing for DeviationFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = titled(root, self.title)?;
        let areas = body.split_evenly((3, 1));
        let (t_lo, t_hi) = time_range(&self.panels[0].t);
        for (i, (panel, area)) in self.panels.iter().zip(areas.iter()).enumerate() {
            draw_panel(area, panel, (t_lo, t_hi), i == 2)?;
        }
        Ok(())
    }
}

/// From lift-off (or the first row, if earlier) to a little past the last
/// row, leaving room for the reference mark.
fn time_range(t: &[f64]) -> (f64, f64) {
    let first = t.iter().copied().fold(f64::INFINITY, f64::min);
    let last = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !first.is_finite() || !last.is_finite() {
        return (0.0, 600.0);
    }
    let lo = first.min(0.0);
    let hi = last.max(lo + 1.0);
    (lo, hi + 0.05 * (hi - lo))
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
    (t_lo, t_hi): (f64, f64),
    bottom: bool,
) -> Result<(), String> {
    let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    let lower: Vec<f64> = p.d.iter().zip(&p.s).map(|(d, s)| d - s).collect();
    let upper: Vec<f64> = p.d.iter().zip(&p.s).map(|(d, s)| d + s).collect();
    let (y_lo, y_hi) = padded_range(
        lower
            .iter()
            .chain(&upper)
            .copied()
            .chain(p.truth.iter().map(|(_, y)| *y))
            .chain([0.0]),
        0.08,
    );
    let mut chart = stacked_panel(area, p.caption, bottom, t_lo..t_hi, y_lo..y_hi)?;
    let y_fmt = |v: &f64| format_km(*v, y_hi - y_lo);
    draw_time_mesh(&mut chart, &y_fmt, p.y_desc, bottom)?;

    let sigma_end = p.s.last().map_or(f64::NAN, |s| s * 1000.0);
    let sigma_max = p.s.iter().copied().fold(0.0, f64::max);
    let thin = if sigma_max < 0.01 * (y_hi - y_lo) {
        ", thinner than the line"
    } else {
        ""
    };
    let outline = band(&p.t, &lower, &upper);
    chart
        .draw_series(std::iter::once(Polygon::new(
            outline,
            EST.mix(0.28).filled(),
        )))
        .map_err(e)?
        .label(format!("±1σ (at end {}{thin})", metres(sigma_end)))
        .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], EST.mix(0.28).filled()));
    chart
        .draw_series(LineSeries::new(
            p.t.iter().copied().zip(p.d.iter().copied()),
            EST.stroke_width(2),
        ))
        .map_err(e)?
        .label("estimate − nominal")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], EST.stroke_width(2)));
    if !p.truth.is_empty() {
        chart
            .draw_series(DashedLineSeries::new(
                p.truth.iter().copied(),
                9,
                6,
                TRUTH.stroke_width(2),
            ))
            .map_err(e)?
            .label("truth − nominal")
            .legend(|(x, y)| PathElement::new([(x, y), (x + 8, y)], TRUTH.stroke_width(2)));
    }
    for (k, &t) in p.swaps_s.iter().enumerate() {
        let line = chart
            .draw_series(DashedLineSeries::new(
                [(t, y_lo), (t, y_hi)],
                5,
                4,
                SWAP.stroke_width(2),
            ))
            .map_err(e)?;
        if k == 0 {
            line.label("nominal table swapped")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 8, y)], SWAP.stroke_width(2)));
        }
    }
    if let Some(&(_, reference)) = p.truth.last() {
        // A left-pointing triangle at the right edge, tip on the value.
        let at = (t_hi - 0.012 * (t_hi - t_lo), reference);
        chart
            .draw_series(std::iter::once(
                EmptyElement::at(at) + Polygon::new(vec![(-8, 0), (6, -8), (6, 8)], TRUTH.filled()),
            ))
            .map_err(e)?
            .label(format!(
                "reference at end: {} km",
                format_km(reference, 0.0)
            ))
            .legend(|(x, y)| {
                Polygon::new(
                    vec![(x + 4, y), (x + 16, y - 7), (x + 16, y + 7)],
                    TRUTH.filled(),
                )
            });
    }
    draw_legend(
        &mut chart,
        legend_corner(panel_points(p), (t_lo, t_hi), (y_lo, y_hi)),
        16,
    )?;
    Ok(())
}

/// Every point a panel draws: estimate, band edges, truth.
fn panel_points(p: &Panel) -> impl Iterator<Item = (f64, f64)> + '_ {
    p.t.iter()
        .zip(p.d.iter().zip(&p.s))
        .flat_map(|(t, (d, s))| [(*t, *d), (*t, d - s), (*t, d + s)])
        .chain(p.truth.iter().copied())
}

/// Puts `title` on top of `root`, shrinking the font until it fits the
/// width; returns the area below it.
pub(crate) fn titled<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    title: &str,
) -> Result<DrawingArea<DB, Shift>, String> {
    let width = root.dim_in_pixel().0;
    let mut size = 28;
    while size > 14 {
        let (w, _) = root
            .estimate_text_size(title, &font(size))
            .map_err(|e| e.to_string())?;
        if w + 24 <= width {
            break;
        }
        size -= 1;
    }
    root.titled(title, font(size)).map_err(|e| e.to_string())
}

/// A km value with as many decimals as the axis span needs.
fn format_km(v: f64, span: f64) -> String {
    let decimals = if span <= 0.0 {
        3
    } else if span < 0.05 {
        4
    } else if span < 0.5 {
        3
    } else if span < 5.0 {
        2
    } else if span < 50.0 {
        1
    } else {
        0
    };
    let s = format!("{v:.decimals$}");
    // No "-0.00".
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}
