//! A line chart of several named series, written as a PNG.

use std::ops::Range;
use std::path::{Path, PathBuf};

use plotters::coord::ranged1d::{AsRangedCoord, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;

use super::font::{self, FAMILY};
use super::PlotError;

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeriesStyle {
    /// A solid line through the points in order.
    Line,
    /// A dashed line through the points in order (reference lines, model variants).
    Dashed,
    /// A marker at each point and no line (published or measured reference values).
    Markers,
}

/// One named series of `(x, y)` points. Non-finite points (NaN, infinite) are skipped when drawing.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points in drawing order.
    pub points: Vec<(f64, f64)>,
    /// How it is drawn.
    pub style: SeriesStyle,
    /// Palette index of its colour; `None`: its position in the chart's series.
    pub color_index: Option<usize>,
}

impl Series {
    /// A solid line.
    pub fn line(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle::Line,
            color_index: None,
        }
    }

    /// A dashed line.
    pub fn dashed(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle::Dashed,
            color_index: None,
        }
    }

    /// Markers only.
    pub fn markers(name: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Self {
            name: name.into(),
            points,
            style: SeriesStyle::Markers,
            color_index: None,
        }
    }

    /// The same series drawn in palette colour `i` (so related series can share a colour).
    pub fn with_color(mut self, i: usize) -> Self {
        self.color_index = Some(i);
        self
    }

    fn finite(&self) -> impl Iterator<Item = (f64, f64)> + Clone + '_ {
        self.points
            .iter()
            .copied()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    }
}

/// Corner of the plot the legend sits in (pick the one the curves leave free).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LegendCorner {
    /// Top right (the default).
    UpperRight,
    /// Top left.
    UpperLeft,
    /// Bottom right.
    LowerRight,
    /// Bottom left.
    LowerLeft,
}

/// Title, axis labels and layout of a chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Chart {
    /// Title above the plot.
    pub title: String,
    /// Horizontal axis label, with its unit, e.g. `speed (km/h)`.
    pub x_label: String,
    /// Vertical axis label, with its unit.
    pub y_label: String,
    /// Logarithmic horizontal axis (e.g. turn radius from 8 to 500 m).
    pub x_log: bool,
    /// Start the vertical axis at zero when every value is positive (fuel rates, speeds).
    pub y_from_zero: bool,
    /// Where the legend goes.
    pub legend: LegendCorner,
    /// Image size, pixels (width, height).
    pub size_px: (u32, u32),
}

/// Default image size, pixels: readable on a screen and in a README at full width.
pub const DEFAULT_SIZE_PX: (u32, u32) = (1024, 640);
/// Fraction of the data span added on each side so no point sits on the frame.
const RANGE_PAD: f64 = 0.05;
/// Half-width of the axis range when every value is the same (relative to the value, or absolute
/// when the value is zero), so a flat series still gets a drawable axis.
const FLAT_RANGE_HALF_WIDTH: f64 = 0.1;
/// Font sizes, pixels: title, axis labels, tick labels and legend.
const TITLE_PX: u32 = 28;
const LABEL_PX: u32 = 20;
const TICK_PX: u32 = 16;
/// Marker radius and line width, pixels.
const MARKER_PX: u32 = 5;
const LINE_PX: u32 = 2;
/// Dash length and gap of a dashed series, pixels.
const DASH_PX: u32 = 10;
const DASH_GAP_PX: u32 = 6;
/// Series colours in order (colour-blind-safe Okabe-Ito palette, without its yellow, which is
/// hard to see on white, plus a mid grey so Table 1's eight targets get eight colours).
const PALETTE: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
    RGBColor(0, 0, 0),
    RGBColor(128, 128, 128),
];

impl Chart {
    /// A chart with linear axes, the vertical one from zero, at [`DEFAULT_SIZE_PX`].
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_log: false,
            y_from_zero: true,
            legend: LegendCorner::UpperRight,
            size_px: DEFAULT_SIZE_PX,
        }
    }

    /// The same chart with a logarithmic horizontal axis.
    pub fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }

    /// The same chart with its legend in `corner`.
    pub fn legend_at(mut self, corner: LegendCorner) -> Self {
        self.legend = corner;
        self
    }
}

/// Colour of the `i`-th series.
pub fn series_color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// Creates `dir` (and its parents) if needed and checks it is a folder, so a bad `--plots DIR`
/// fails before any sweep runs, with the folder named.
pub fn plot_dir(dir: &Path) -> Result<PathBuf, PlotError> {
    let err = |message: String| PlotError::Dir {
        path: dir.to_path_buf(),
        message,
    };
    if dir.exists() && !dir.is_dir() {
        return Err(err("it exists and is not a folder".into()));
    }
    std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))?;
    let meta = std::fs::metadata(dir).map_err(|e| err(e.to_string()))?;
    if meta.permissions().readonly() {
        return Err(err("read-only".into()));
    }
    Ok(dir.to_path_buf())
}

/// Span of the finite values `vals`, padded by [`RANGE_PAD`] (multiplicatively when `log`).
fn axis_range(vals: impl Iterator<Item = f64>, log: bool, from_zero: bool) -> Option<Range<f64>> {
    let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    });
    if !lo.is_finite() {
        return None;
    }
    let (lo, hi) = if hi > lo {
        (lo, hi)
    } else {
        let half = if lo == 0.0 {
            FLAT_RANGE_HALF_WIDTH
        } else {
            lo.abs() * FLAT_RANGE_HALF_WIDTH
        };
        (lo - half, hi + half)
    };
    if log {
        let f = (hi / lo).powf(RANGE_PAD);
        return Some(lo / f..hi * f);
    }
    let pad = (hi - lo) * RANGE_PAD;
    let lo = if from_zero && lo >= 0.0 {
        0.0
    } else {
        lo - pad
    };
    Some(lo..hi + pad)
}

/// Draws `series` on `chart` into the PNG at `path` (its folder must exist: see [`plot_dir`]).
///
/// Non-finite points are skipped, so a series may carry e.g. an infinite radius for straight
/// running. Fails with the path named when nothing finite is left, a log axis meets a value at or
/// below zero, or the file cannot be written.
pub fn line_chart(path: &Path, chart: &Chart, series: &[Series]) -> Result<(), PlotError> {
    font::ensure_registered()?;
    let no_data = || PlotError::NoData {
        path: path.to_path_buf(),
    };
    if chart.x_log {
        for s in series {
            if let Some((x, _)) = s.finite().find(|(x, _)| *x <= 0.0) {
                return Err(PlotError::NonPositiveLog {
                    path: path.to_path_buf(),
                    axis: "x",
                    series: s.name.clone(),
                    value: x,
                });
            }
        }
    }
    let xs = series.iter().flat_map(|s| s.finite().map(|p| p.0));
    let ys = series.iter().flat_map(|s| s.finite().map(|p| p.1));
    let x_range = axis_range(xs, chart.x_log, false).ok_or_else(no_data)?;
    let y_range = axis_range(ys, false, chart.y_from_zero).ok_or_else(no_data)?;
    let write_err = PlotError::writing(path);
    render_png(path, chart.size_px, |root| {
        root.fill(&WHITE).map_err(|e| write_err(e.to_string()))?;
        if chart.x_log {
            draw(root, chart, series, x_range.log_scale(), y_range)
        } else {
            draw(root, chart, series, x_range, y_range)
        }
        .map_err(&write_err)?;
        root.present().map_err(|e| write_err(e.to_string()))
    })
}

/// Draws a `size_px` picture with `draw` into an 8-bit RGB buffer and writes it to `path` as a
/// PNG (beside and renamed, so a failure never leaves half a picture or replaces a good one).
/// Nothing is written when `draw` fails.
pub(crate) fn render_png(
    path: &Path,
    size_px: (u32, u32),
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), PlotError>,
) -> Result<(), PlotError> {
    let write_err = PlotError::writing(path);
    let (w, h) = size_px;
    let mut rgb = vec![0u8; w as usize * h as usize * RGB_BYTES];
    draw(&BitMapBackend::with_buffer(&mut rgb, size_px).into_drawing_area())?;
    let png = encode_png(&rgb, w, h).map_err(|e| write_err(e.to_string()))?;
    crate::files::write_replacing(path, &png).map_err(|e| write_err(e.to_string()))
}

/// Bytes per pixel of the drawing buffer (8-bit RGB).
const RGB_BYTES: usize = 3;

/// `rgb` (8-bit RGB rows, `w` x `h`) as a PNG file's bytes.
fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, png::EncodingError> {
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header()?;
        writer.write_image_data(rgb)?;
    }
    Ok(out)
}

/// Significant digits of a tick label: enough to tell neighbouring ticks apart on any axis the
/// charts draw (five to ten ticks).
const TICK_DIGITS: usize = 4;

/// A tick label without trailing zeros (`10`, `2.5`, `0.125`).
fn tick(v: &f64) -> String {
    if *v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (TICK_DIGITS as i32 - 1 - v.abs().log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Tick label on a log axis: only mantissas 1, 2 and 5 are labelled, so the ticks crowding each
/// decade's top end stay unlabelled.
fn log_tick(v: &f64) -> String {
    let mantissa = v / 10f64.powf(v.log10().floor());
    let labelled = [1.0, 2.0, 5.0]
        .iter()
        .any(|m| (mantissa - m).abs() < LOG_TICK_TOLERANCE);
    if labelled {
        tick(v)
    } else {
        String::new()
    }
}

/// Relative tolerance for recognising a 1, 2 or 5 mantissa (ticks come from floating-point powers).
const LOG_TICK_TOLERANCE: f64 = 1e-6;

/// Draws axes, series and legend on `root` with horizontal coordinate `x`.
fn draw<X>(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    chart: &Chart,
    series: &[Series],
    x: X,
    y: Range<f64>,
) -> Result<(), String>
where
    X: AsRangedCoord<Value = f64>,
    X::CoordDescType: ValueFormatter<f64>,
{
    let e = |e: DrawingAreaErrorKind<_>| e.to_string();
    let mut ctx = ChartBuilder::on(root)
        .caption(&chart.title, (FAMILY, TITLE_PX))
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(x, y)
        .map_err(e)?;
    ctx.configure_mesh()
        .x_desc(&chart.x_label)
        .y_desc(&chart.y_label)
        .axis_desc_style((FAMILY, LABEL_PX))
        .label_style((FAMILY, TICK_PX))
        .x_label_formatter(if chart.x_log { &log_tick } else { &tick })
        .y_label_formatter(&tick)
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .map_err(e)?;
    for (i, s) in series.iter().enumerate() {
        let color = series_color(s.color_index.unwrap_or(i));
        let line = color.stroke_width(LINE_PX);
        let ann = match s.style {
            SeriesStyle::Line => ctx.draw_series(LineSeries::new(s.finite(), line)),
            SeriesStyle::Dashed => ctx.draw_series(DashedLineSeries::new(
                s.finite(),
                DASH_PX,
                DASH_GAP_PX,
                line,
            )),
            SeriesStyle::Markers => ctx.draw_series(
                s.finite()
                    .map(|p| Circle::new(p, MARKER_PX, color.filled())),
            ),
        }
        .map_err(e)?
        .label(s.name.clone());
        match s.style {
            SeriesStyle::Markers => ann.legend(move |(x, y)| {
                EmptyElement::at((x + DASH_PX as i32, y))
                    + Circle::new((0, 0), MARKER_PX, color.filled())
            }),
            SeriesStyle::Line | SeriesStyle::Dashed => ann.legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 2 * DASH_PX as i32, y)], line)
            }),
        };
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FAMILY, TICK_PX))
        .position(match chart.legend {
            LegendCorner::UpperRight => SeriesLabelPosition::UpperRight,
            LegendCorner::UpperLeft => SeriesLabelPosition::UpperLeft,
            LegendCorner::LowerRight => SeriesLabelPosition::LowerRight,
            LegendCorner::LowerLeft => SeriesLabelPosition::LowerLeft,
        })
        .draw()
        .map_err(e)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// First eight bytes of every PNG file (PNG specification, section 5.2).
    pub(crate) const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

    /// Decodes an RGB(A) PNG into (width, height, bytes per pixel, pixels).
    fn decode(path: &Path) -> (u32, u32, usize, Vec<u8>) {
        let dec = png::Decoder::new(std::io::BufReader::new(std::fs::File::open(path).unwrap()));
        let mut reader = dec.read_info().unwrap();
        let mut buf = vec![
            0;
            reader
                .output_buffer_size()
                .expect("frame size fits in memory")
        ];
        let info = reader.next_frame(&mut buf).unwrap();
        buf.truncate(info.buffer_size());
        (info.width, info.height, info.color_type.samples(), buf)
    }

    fn count_color(px: &[u8], bpp: usize, c: RGBColor) -> usize {
        px.chunks(bpp)
            .filter(|p| p[0] == c.0 && p[1] == c.1 && p[2] == c.2)
            .count()
    }

    #[test]
    fn chart_is_a_png_with_each_series_colour_and_text() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.png");
        let series = [
            Series::line("model", vec![(0.0, 1.0), (10.0, 3.0), (20.0, 2.0)]),
            Series::markers("paper", vec![(5.0, 2.0), (15.0, 2.5)]),
            Series::dashed("straight", vec![(0.0, 1.5), (20.0, 1.5)]),
        ];
        let chart = Chart::new("test chart", "speed (km/h)", "fuel (L/h)");
        line_chart(&path, &chart, &series).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert_eq!(bytes[..8], PNG_SIGNATURE);
        let (w, h, bpp, px) = decode(&path);
        assert_eq!((w, h), DEFAULT_SIZE_PX);
        for i in 0..series.len() {
            let n = count_color(&px, bpp, series_color(i));
            assert!(n > 50, "series {i} colour drawn on only {n} pixels");
        }
        // text is anti-aliased dark grey/black: the title, labels, ticks and legend need many
        let dark = px
            .chunks(bpp)
            .filter(|p| p[0] < 80 && p[1] < 80 && p[2] < 80)
            .count();
        assert!(dark > 2000, "only {dark} dark pixels: text missing?");
    }

    #[test]
    fn log_axis_and_non_finite_points() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("log.png");
        let s = [Series::line(
            "fuel",
            vec![
                (f64::INFINITY, 20.0),
                (500.0, 21.0),
                (50.0, 25.0),
                (8.0, 60.0),
            ],
        )];
        line_chart(&path, &Chart::new("r", "radius (m)", "L/h").log_x(), &s).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 5_000);
        let bad = [Series::line("zero", vec![(0.0, 1.0), (1.0, 2.0)])];
        let err = line_chart(&path, &Chart::new("r", "x", "y").log_x(), &bad).unwrap_err();
        assert!(matches!(err, PlotError::NonPositiveLog { .. }), "{err}");
    }

    #[test]
    fn empty_or_nan_only_is_an_error_naming_the_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("none.png");
        let s = [
            Series::line("nan", vec![(f64::NAN, 1.0)]),
            Series::line("empty", vec![]),
        ];
        let err = line_chart(&path, &Chart::new("t", "x", "y"), &s).unwrap_err();
        assert!(err.to_string().contains("none.png"), "{err}");
        assert!(!path.exists());
    }

    #[test]
    fn tick_labels() {
        assert_eq!(tick(&10.0), "10");
        assert_eq!(tick(&2.5), "2.5");
        assert_eq!(tick(&0.125), "0.125");
        assert_eq!(tick(&1500.0), "1500");
        assert_eq!(log_tick(&200.0), "200");
        assert_eq!(log_tick(&5.0), "5");
        assert_eq!(log_tick(&70.0), "");
    }

    #[test]
    fn flat_series_still_draws() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("flat.png");
        let s = [Series::line("flat", vec![(1.0, 0.0), (1.0, 0.0)])];
        line_chart(&path, &Chart::new("t", "x", "y"), &s).unwrap();
        assert!(path.exists());
    }

    #[test]
    fn unwritable_directory_names_the_path() {
        let dir = tempfile::tempdir().unwrap();
        // a plain file where a folder is expected fails even for root
        let file = dir.path().join("not-a-dir");
        std::fs::write(&file, b"x").unwrap();
        let target = file.join("plots");
        let err = plot_dir(&target).unwrap_err();
        assert!(err.to_string().contains("not-a-dir"), "{err}");
        let err = plot_dir(&file).unwrap_err();
        assert!(err.to_string().contains("not a folder"), "{err}");
        // writing straight into such a path fails with the file named, no panic
        let png = target.join("x.png");
        let err = line_chart(
            &png,
            &Chart::new("t", "x", "y"),
            &[Series::line("a", vec![(0.0, 1.0), (1.0, 2.0)])],
        )
        .unwrap_err();
        assert!(err.to_string().contains("x.png"), "{err}");
    }
}
