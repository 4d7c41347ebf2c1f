//! The range-safety figure of one mode: the instantaneous impact point of
//! each report on a longitude–latitude map (equal scales at the mid
//! latitude), its 3σ ellipse, and the true impact points where known.

use crate::canvas::{
    draw_legend, font, legend_corner, metres, padded_range, render, Drawing, FigureFormat,
};
use crate::error::ReportError;
use crate::figure::{titled, FIGURE_SIZE};
use ascent_track::ascent_core::earth::WGS84;
use ascent_track::impact::ImpactRow;
use ascent_track::Mode;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour of the estimate's impact points and ellipses.
const EST: RGBColor = RGBColor(31, 90, 180);
/// Colour of the true impact points.
const TRUTH: RGBColor = RGBColor(200, 40, 30);
/// The ellipses drawn are this many σ (range safety's usual footprint).
const ELLIPSE_SIGMAS: f64 = 3.0;
/// Points on each ellipse's outline.
const ELLIPSE_POINTS: usize = 48;
/// Floor of the log-scale panel, m.
const MIN_SIZE_M: f64 = 1.0;
/// Reports labelled with their time, every this many seconds.
const LABEL_EVERY_S: f64 = 100.0;

/// The title of a mode's impact-point figure.
pub(crate) fn impact_title(scenario: &str, mode: Mode) -> String {
    format!(
        "{scenario}: instantaneous impact point, {} mode (ballistic, J2, no drag)",
        mode.as_str()
    )
}

struct ImpactFigure<'a> {
    title: &'a str,
    /// (t, lon, lat) of the estimate's IIP, deg, longitudes made continuous.
    estimate: Vec<(f64, f64, f64)>,
    /// 3σ outlines, (lon, lat) deg.
    ellipses: Vec<Vec<(f64, f64)>>,
    /// (lon, lat) of the true IIP, deg.
    truth: Vec<(f64, f64)>,
    /// Reports whose state was in orbit (no impact).
    in_orbit: usize,
    /// (t, 3σ semi-major axis m, distance to the true IIP m) per report.
    sizes: Vec<(f64, f64, Option<f64>)>,
}

/// Draws the impact points of `rows` (one mode's reports).
pub fn impact_figure(
    title: &str,
    rows: &[ImpactRow],
    format: FigureFormat,
) -> Result<Vec<u8>, ReportError> {
    let mut unwrap = Unwrap::default();
    let mut unwrap_truth = Unwrap::default();
    let mut figure = ImpactFigure {
        title,
        estimate: Vec::new(),
        ellipses: Vec::new(),
        truth: Vec::new(),
        in_orbit: 0,
        sizes: Vec::new(),
    };
    for r in rows {
        if let (Some(lat), Some(lon)) = (r.true_lat_deg, r.true_lon_deg) {
            figure.truth.push((unwrap_truth.lon(lon), lat));
        }
        let (Some(lat), Some(lon)) = (r.lat_deg, r.lon_deg) else {
            figure.in_orbit += 1;
            continue;
        };
        let lon = unwrap.lon(lon);
        figure.estimate.push((r.t_s, lon, lat));
        if let (Some(a), Some(b), Some(az)) =
            (r.sigma_major_m, r.sigma_minor_m, r.major_azimuth_deg)
        {
            figure.ellipses.push(outline(lon, lat, a, b, az));
            figure.sizes.push((r.t_s, ELLIPSE_SIGMAS * a, r.miss_m));
        }
    }
    render(&figure, FIGURE_SIZE, format)
}

/// Longitudes made continuous across ±180°.
#[derive(Default)]
struct Unwrap {
    last: Option<f64>,
}

impl Unwrap {
    fn lon(&mut self, lon: f64) -> f64 {
        let lon = match self.last {
            Some(prev) => prev + (lon - prev + 180.0).rem_euclid(360.0) - 180.0,
            None => lon,
        };
        self.last = Some(lon);
        lon
    }
}

/// The 3σ ellipse (semi-axes `a`, `b` m, major axis at azimuth `az` deg)
/// around (lon, lat), in degrees (local spherical scale).
fn outline(lon: f64, lat: f64, a: f64, b: f64, az_deg: f64) -> Vec<(f64, f64)> {
    let radius = WGS84.a_m;
    let (s_az, c_az) = az_deg.to_radians().sin_cos();
    let cos_lat = lat.to_radians().cos().max(1e-6);
    (0..=ELLIPSE_POINTS)
        .map(|k| {
            let u = std::f64::consts::TAU * k as f64 / ELLIPSE_POINTS as f64;
            let (major, minor) = (ELLIPSE_SIGMAS * a * u.cos(), ELLIPSE_SIGMAS * b * u.sin());
            // Major along the azimuth (north c, east s), minor across it.
            let north = major * c_az - minor * s_az;
            let east = major * s_az + minor * c_az;
            (
                lon + (east / (radius * cos_lat)).to_degrees(),
                lat + (north / radius).to_degrees(),
            )
        })
        .collect()
}

impl ImpactFigure<'_> {
    /// Every point drawn, (lon, lat).
    fn points(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.estimate
            .iter()
            .map(|(_, x, y)| (*x, *y))
            .chain(self.ellipses.iter().flatten().copied())
            .chain(self.truth.iter().copied())
    }

    /// Axis ranges with equal ground scales at the mid latitude, filling
    /// a plot area `width` × `height` pixels.
    fn ranges(&self, width: f64, height: f64) -> ((f64, f64), (f64, f64)) {
        let (x_lo, x_hi) = padded_range(self.points().map(|p| p.0), 0.06);
        let (y_lo, y_hi) = padded_range(self.points().map(|p| p.1), 0.06);
        let cos_lat = (0.5 * (y_lo + y_hi)).to_radians().cos().max(0.05);
        // Degrees per pixel on each axis, ground-equal: Δlon·cosφ = Δlat.
        let per_px = ((x_hi - x_lo) * cos_lat / width).max((y_hi - y_lo) / height);
        let (xc, yc) = (0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi));
        let (half_x, half_y) = (0.5 * per_px * width / cos_lat, 0.5 * per_px * height);
        ((xc - half_x, xc + half_x), (yc - half_y, yc + half_y))
    }
}

impl Drawing for ImpactFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let body = titled(root, self.title)?;
        let height = body.dim_in_pixel().1;
        let (map, sizes) = body.split_vertically(height * 7 / 10);
        self.draw_map(&map)?;
        self.draw_sizes(&sizes)
    }
}

impl ImpactFigure<'_> {
    /// The lower panel: the 3σ major axis and, with a truth, the distance
    /// to the true IIP, against time, log scale.
    fn draw_sizes<DB: DrawingBackend>(&self, area: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let sizes: Vec<(f64, f64)> = self.sizes.iter().map(|(t, a, _)| (*t, *a)).collect();
        let misses: Vec<(f64, f64)> = self
            .sizes
            .iter()
            .filter_map(|(t, _, m)| m.map(|m| (*t, m.max(MIN_SIZE_M))))
            .collect();
        let values = sizes.iter().chain(&misses).map(|p| p.1);
        let hi = values.clone().fold(MIN_SIZE_M * 10.0, f64::max) * 2.0;
        let t_hi = self.sizes.last().map_or(600.0, |p| p.0.max(1.0));
        let mut chart = ChartBuilder::on(area)
            .caption("size of the uncertainty and error of the IIP", font(19))
            .margin_left(16)
            .margin_right(24)
            .margin_bottom(6)
            .x_label_area_size(50)
            .y_label_area_size(90)
            .build_cartesian_2d(0.0..t_hi, (MIN_SIZE_M..hi).log_scale())
            .map_err(e)?;
        let x_fmt = |v: &f64| format!("{v:.0}");
        let y_fmt = |v: &f64| metres(*v);
        chart
            .configure_mesh()
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(1)
            .bold_line_style(RGBColor(210, 210, 210))
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .label_style(font(16))
            .axis_desc_style(font(18))
            .x_desc("t, s from lift-off")
            .draw()
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(sizes, EST.stroke_width(2)))
            .map_err(e)?
            .label(format!("{ELLIPSE_SIGMAS:.0}σ semi-major axis"))
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], EST.stroke_width(2)));
        if !misses.is_empty() {
            chart
                .draw_series(LineSeries::new(misses, TRUTH.stroke_width(2)))
                .map_err(e)?
                .label("distance to the true IIP")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], TRUTH.stroke_width(2)));
        }
        draw_legend(&mut chart, SeriesLabelPosition::UpperLeft, 15)?;
        Ok(())
    }

    /// The map: IIP track, ellipses, truth.
    fn draw_map<DB: DrawingBackend>(&self, body: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let e = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
        let (w, h) = body.dim_in_pixel();
        let (label_x, label_y) = (60u32, 90u32);
        let plot = (
            f64::from(w.saturating_sub(label_y + 40)),
            f64::from(h.saturating_sub(label_x + 20)),
        );
        let ((x_lo, x_hi), (y_lo, y_hi)) = self.ranges(plot.0.max(1.0), plot.1.max(1.0));
        let mut chart = ChartBuilder::on(body)
            .margin(16)
            .x_label_area_size(label_x)
            .y_label_area_size(label_y)
            .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)
            .map_err(e)?;
        let decimals = if y_hi - y_lo > 10.0 { 0 } else { 2 };
        let deg = move |v: &f64| format!("{v:.decimals$}°");
        chart
            .configure_mesh()
            .light_line_style(RGBColor(240, 240, 240))
            .max_light_lines(1)
            .bold_line_style(RGBColor(210, 210, 210))
            .x_label_formatter(&deg)
            .y_label_formatter(&deg)
            .label_style(font(17))
            .axis_desc_style(font(19))
            .x_desc("longitude, east")
            .y_desc("geodetic latitude")
            .draw()
            .map_err(e)?;
        chart
            .draw_series(
                self.ellipses
                    .iter()
                    .map(|o| Polygon::new(o.clone(), EST.mix(0.12).filled())),
            )
            .map_err(e)?
            .label(format!(
                "{ELLIPSE_SIGMAS:.0}σ ellipse of the estimate's IIP"
            ))
            .legend(|(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], EST.mix(0.25).filled()));
        if !self.truth.is_empty() {
            chart
                .draw_series(DashedLineSeries::new(
                    self.truth.iter().copied(),
                    9,
                    6,
                    TRUTH.stroke_width(2),
                ))
                .map_err(e)?
                .label("IIP of the true state")
                .legend(|(x, y)| PathElement::new([(x, y), (x + 8, y)], TRUTH.stroke_width(2)));
        }
        chart
            .draw_series(LineSeries::new(
                self.estimate.iter().map(|(_, x, y)| (*x, *y)),
                EST.stroke_width(2),
            ))
            .map_err(e)?
            .label(match self.in_orbit {
                0 => "IIP of the estimate, every report".to_string(),
                n => format!("IIP of the estimate, every report ({n} in orbit: none)"),
            })
            .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], EST.stroke_width(2)));
        chart
            .draw_series(
                self.estimate
                    .iter()
                    .map(|(_, x, y)| Circle::new((*x, *y), 3, EST.filled())),
            )
            .map_err(e)?;
        let mut next_label = 0.0;
        let labels: Vec<(f64, f64, f64)> = self
            .estimate
            .iter()
            .filter(|(t, _, _)| {
                let due = *t + 1e-6 >= next_label;
                if due {
                    next_label = (t / LABEL_EVERY_S).floor() * LABEL_EVERY_S + LABEL_EVERY_S;
                }
                due
            })
            .copied()
            .collect();
        chart
            .draw_series(labels.iter().map(|(t, x, y)| {
                EmptyElement::at((*x, *y)) + Text::new(format!("{t:.0} s"), (6, -18), font(15))
            }))
            .map_err(e)?;
        draw_legend(
            &mut chart,
            legend_corner(self.points(), (x_lo, x_hi), (y_lo, y_hi)),
            16,
        )?;
        Ok(())
    }
}
