//! The drawing surface shared by every figure: the embedded font, one
//! drawing code rendered to SVG or PNG, and small plotting helpers.

use crate::error::ReportError;
use ascent_track::records::DeviationRow;
use plotters::coord::ranged1d::AsRangedCoord;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::PathBuf;
use std::sync::OnceLock;

/// DejaVu Sans (Bitstream Vera licence, see `assets/DejaVuSans-LICENSE.txt`).
static DEJAVU_SANS: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");

/// The family name every figure uses; registered from [`DEJAVU_SANS`].
pub(crate) const FAMILY: &str = "sans-serif";

/// Registers the embedded font once; later calls return the first result.
fn ensure_font() -> Result<(), ReportError> {
    static DONE: OnceLock<bool> = OnceLock::new();
    let ok = *DONE.get_or_init(|| {
        plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(plot_error("the embedded font does not load"))
    }
}

/// A plotting error not yet tied to a file.
pub(crate) fn plot_error(message: impl Into<String>) -> ReportError {
    ReportError::Plot {
        path: PathBuf::new(),
        message: message.into(),
    }
}

/// Output format of a figure.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FigureFormat {
    /// SVG text (text as `<text>` elements in `sans-serif`).
    Svg,
    /// PNG, RGB, 8 bits a channel, text rasterised with the embedded font.
    Png,
}

/// A figure that can be drawn on any plotters backend.
pub(crate) trait Drawing {
    /// Draws the figure on `root`, filling it.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String>;
}

/// Renders `drawing` at `size` pixels into the bytes of an SVG or PNG file.
pub(crate) fn render(
    drawing: &impl Drawing,
    size: (u32, u32),
    format: FigureFormat,
) -> Result<Vec<u8>, ReportError> {
    ensure_font()?;
    match format {
        FigureFormat::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
                drawing.draw(&root).map_err(plot_error)?;
                root.present().map_err(|e| plot_error(e.to_string()))?;
            }
            Ok(text.into_bytes())
        }
        FigureFormat::Png => {
            let mut rgb = vec![0u8; size.0 as usize * size.1 as usize * 3];
            {
                let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
                drawing.draw(&root).map_err(plot_error)?;
                root.present().map_err(|e| plot_error(e.to_string()))?;
            }
            encode_png(&rgb, size)
        }
    }
}

/// zlib level of the figures' image data: 1 of 9, miniz's greedy fast
/// path. On the report set of one radar run (3 PNGs, `callgrind`), against
/// the png crate's own `Default` (level 6, fed a row at a time): 58 M
/// instructions instead of 639 M, files 300 kB instead of 217 kB (level 3:
/// 350 M, 221 kB). The pixels are the same (docs/performance.md).
const PNG_DEFLATE_LEVEL: u32 = 1;

/// Encodes an RGB buffer as PNG: the png crate writes the header and the
/// end, the image data is filtered here (PNG's Sub filter, the crate's
/// default) and deflated in one call. The crate's own path feeds zlib a
/// row at a time, and flate2 zeroes its 32 KiB output buffer on every
/// write: 28 % of the instructions of `ascent process` went there.
fn encode_png(rgb: &[u8], size: (u32, u32)) -> Result<Vec<u8>, ReportError> {
    let row_bytes = size.0 as usize * 3;
    let mut filtered = Vec::with_capacity(rgb.len() + size.1 as usize);
    for row in rgb.chunks_exact(row_bytes.max(1)) {
        filtered.push(png::FilterType::Sub as u8);
        // Sub: each byte less the byte one pixel (3 bytes) to its left.
        filtered.extend(row.iter().take(3));
        filtered.extend(
            row.iter()
                .zip(row.iter().skip(3))
                .map(|(left, b)| b.wrapping_sub(*left)),
        );
    }
    let zlib = {
        use std::io::Write as _;
        let level = flate2::Compression::new(PNG_DEFLATE_LEVEL);
        let mut z = flate2::write::ZlibEncoder::new(Vec::with_capacity(rgb.len() / 8), level);
        z.write_all(&filtered)
            .and_then(|()| z.finish())
            .map_err(|e| plot_error(format!("PNG data: {e}")))?
    };
    let mut out = Vec::with_capacity(zlib.len() + 64);
    {
        let mut enc = png::Encoder::new(&mut out, size.0, size.1);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc
            .write_header()
            .map_err(|e| plot_error(format!("PNG header: {e}")))?;
        writer
            .write_chunk(png::chunk::IDAT, &zlib)
            .map_err(|e| plot_error(format!("PNG data: {e}")))?;
        writer
            .finish()
            .map_err(|e| plot_error(format!("PNG end: {e}")))?;
    }
    Ok(out)
}

/// A padded axis range covering every finite value of `values`; a unit
/// range around the value (or around 0) when they span nothing.
pub(crate) fn padded_range(values: impl Iterator<Item = f64>, pad: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(1.0) {
        let half = (0.1 * lo.abs()).max(1e-3);
        return (lo - half, hi + half);
    }
    (lo - pad * span, hi + pad * span)
}

/// The closed outline of a band between `lower` and `upper` over `t`.
pub(crate) fn band(t: &[f64], lower: &[f64], upper: &[f64]) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = t.iter().copied().zip(upper.iter().copied()).collect();
    pts.extend(t.iter().copied().zip(lower.iter().copied()).rev());
    pts.retain(|(x, y)| x.is_finite() && y.is_finite());
    pts
}

/// A chart over the coordinates `X` × `Y` are made into.
pub(crate) type PanelChart<'a, DB, X, Y> = ChartContext<
    'a,
    DB,
    Cartesian2d<<X as AsRangedCoord>::CoordDescType, <Y as AsRangedCoord>::CoordDescType>,
>;

/// The chart of one of a figure's stacked panels: `caption` above, the
/// figures' margins, room for the time axis' labels on the `bottom` panel.
pub(crate) fn stacked_panel<'a, DB, X, Y>(
    area: &'a DrawingArea<DB, Shift>,
    caption: &str,
    bottom: bool,
    x: X,
    y: Y,
) -> Result<PanelChart<'a, DB, X, Y>, String>
where
    DB: DrawingBackend,
    X: AsRangedCoord,
    Y: AsRangedCoord,
{
    ChartBuilder::on(area)
        .caption(caption, font(21))
        .margin_left(12)
        .margin_right(24)
        .margin_top(4)
        .margin_bottom(if bottom { 4 } else { 10 })
        .x_label_area_size(if bottom { 58 } else { 30 })
        .y_label_area_size(96)
        .build_cartesian_2d(x, y)
        .map_err(|e| e.to_string())
}

/// Draws the grid and labels of a stacked panel over time (s) and a
/// linear axis: `y_fmt` labels it, `y_desc` names it, the `bottom` panel
/// names the time axis.
pub(crate) fn draw_time_mesh<'a, DB>(
    chart: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>,
    y_fmt: &dyn Fn(&f64) -> String,
    y_desc: &str,
    bottom: bool,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
{
    let x_fmt = |v: &f64| format!("{v:.0}");
    let mut mesh = chart.configure_mesh();
    mesh.light_line_style(RGBColor(240, 240, 240))
        .max_light_lines(1)
        .bold_line_style(RGBColor(200, 200, 200))
        .x_labels(12)
        .y_labels(6)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .label_style(font(17))
        .axis_desc_style(font(19))
        .y_desc(y_desc);
    if bottom {
        mesh.x_desc("t, s from lift-off");
    }
    mesh.draw().map_err(|e| e.to_string())
}

/// Draws the chart's series labels at `position`, in the figures' style
/// (`size` px text on a translucent white box).
pub(crate) fn draw_legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    position: SeriesLabelPosition,
    size: u32,
) -> Result<(), String>
where
    DB: DrawingBackend + 'a,
    CT: CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(150, 150, 150))
        .label_font(font(size))
        .draw()
        .map_err(|e| e.to_string())
}

/// What a figure reads of a report on one NSSK position axis: the
/// estimated deviation, its σ and the true deviation, m.
pub(crate) type AxisPick = fn(&DeviationRow) -> (f64, f64, Option<f64>);

/// The three NSSK position axes: caption and what to read of a report.
pub(crate) fn position_axes() -> [(&'static str, AxisPick); 3] {
    [
        ("X — along the aiming line", |r| {
            (r.dx_m, r.sx_m, r.true_dx_m)
        }),
        ("Y — height", |r| (r.dy_m, r.sy_m, r.true_dy_m)),
        ("Z — out of plane", |r| (r.dz_m, r.sz_m, r.true_dz_m)),
    ]
}

/// The plot corner with the fewest of `points` where a legend would sit
/// (the outer 40 % of each axis), upper left when several are as empty.
pub(crate) fn legend_corner(
    points: impl Iterator<Item = (f64, f64)>,
    (x_lo, x_hi): (f64, f64),
    (y_lo, y_hi): (f64, f64),
) -> SeriesLabelPosition {
    let mut count = [0usize; 4];
    for (x, y) in points {
        let fx = (x - x_lo) / (x_hi - x_lo);
        let fy = (y - y_lo) / (y_hi - y_lo);
        let (left, right) = (fx < 0.4, fx > 0.6);
        let (top, low) = (fy > 0.6, fy < 0.4);
        for (i, hit) in [left && top, right && top, left && low, right && low]
            .iter()
            .enumerate()
        {
            count[i] += *hit as usize;
        }
    }
    let corners = [
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::LowerLeft,
        SeriesLabelPosition::LowerRight,
    ];
    let best = (0..4).min_by_key(|&i| count[i]).unwrap_or(0);
    corners[best].clone()
}

/// A length in metres as people read it: `850 m`, `12.3 m`, `2.41 km`.
pub(crate) fn metres(x: f64) -> String {
    let a = x.abs();
    if !x.is_finite() {
        "n/a".into()
    } else if a >= 1000.0 {
        format!("{:.2} km", x / 1000.0)
    } else if a >= 100.0 {
        format!("{x:.0} m")
    } else if a >= 1.0 {
        format!("{x:.1} m")
    } else {
        format!("{x:.2} m")
    }
}

/// The text style of `size` pixels in the embedded family.
pub(crate) fn font(size: u32) -> TextStyle<'static> {
    TextStyle::from((FAMILY, size).into_font()).color(&BLACK)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_pad_and_survive_degenerate_input() {
        assert_eq!(padded_range([0.0, 10.0].into_iter(), 0.1), (-1.0, 11.0));
        let (lo, hi) = padded_range([5.0, 5.0].into_iter(), 0.1);
        assert!(lo < 5.0 && hi > 5.0);
        assert_eq!(padded_range([f64::NAN].into_iter(), 0.1), (-1.0, 1.0));
    }

    #[test]
    fn png_decodes_to_the_pixels_encoded() {
        // An odd size and every byte value, so that the Sub filter wraps.
        let size = (37, 11);
        let rgb: Vec<u8> = (0..37 * 11 * 3).map(|i| (i * 7 % 256) as u8).collect();
        let png_bytes = encode_png(&rgb, size).unwrap();
        let decoder = png::Decoder::new(std::io::Cursor::new(png_bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut out = vec![0; reader.output_buffer_size()];
        let info = reader.next_frame(&mut out).unwrap();
        assert_eq!((info.width, info.height), size);
        assert_eq!(info.color_type, png::ColorType::Rgb);
        assert_eq!(&out[..info.buffer_size()], &rgb[..]);
    }

    #[test]
    fn metres_reads_well() {
        assert_eq!(metres(850.4), "850 m");
        assert_eq!(metres(2414.0), "2.41 km");
        assert_eq!(metres(3.21), "3.2 m");
    }
}
