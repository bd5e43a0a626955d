//! The PNG charts of `tracksim ensemble --plots DIR`: per model (quasi, dynamic) the fan chart
//! (fuel against target speed, P5-P95 band, P50 line, the paper's points) and the tornado chart
//! of the sensitivity; the steering delta's fan chart of every model run.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::chart::{render_png, series_color};
use super::font::{self, FAMILY};
use super::{plot_dir, PlotError};
use crate::ensemble::method::Method;
use crate::ensemble::summary::{ranking, BandRow, SensitivityEntry};

/// The quasi-dynamic method's files in the plot folder (fan, tornado).
pub const ENSEMBLE_PLOT_FILES: [&str; 2] = ["fan_fuel.png", "tornado_steer_delta.png"];
/// The dynamic laps' files in the plot folder (fan, tornado).
pub const DYNAMIC_ENSEMBLE_PLOT_FILES: [&str; 2] =
    ["fan_fuel_dynamic.png", "tornado_steer_delta_dynamic.png"];

/// The steering delta's fan chart: every model's band, the paper's points.
pub const DELTA_FAN_FILE: &str = "fan_steer_delta.png";

/// A model's chart files (fan, tornado) and the words its captions start with.
fn files_of(model: Method) -> ([&'static str; 2], &'static str) {
    match model {
        Method::Dynamic => (DYNAMIC_ENSEMBLE_PLOT_FILES, "Dynamic laps"),
        _ => (ENSEMBLE_PLOT_FILES, "Quasi-dynamic method"),
    }
}

/// Image size, pixels.
const SIZE_PX: (u32, u32) = (1024, 640);
/// Bands shown in the tornado chart.
const TORNADO_BARS: usize = 12;
/// Opacity of a P5-P95 band.
const BAND_ALPHA: f64 = 0.25;
/// Font sizes, pixels: title, axis labels, ticks.
const TITLE_PX: u32 = 28;
const LABEL_PX: u32 = 20;
const TICK_PX: u32 = 16;
/// Marker radius and line width, pixels.
const MARKER_PX: u32 = 6;
const LINE_PX: u32 = 2;

fn fan(path: &Path, rows: &[BandRow], model: &str) -> Result<(), PlotError> {
    render_png(path, SIZE_PX, |root| fan_on(root, path, rows, model))
}

fn fan_on(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    path: &Path,
    rows: &[BandRow],
    model: &str,
) -> Result<(), PlotError> {
    let e = PlotError::writing(path);
    let ys = rows.iter().flat_map(|r| {
        let mut v = vec![
            r.no_steer.fuel_l_per_100km.p5,
            r.no_steer.fuel_l_per_100km.p95,
            r.steer.fuel_l_per_100km.p5,
            r.steer.fuel_l_per_100km.p95,
        ];
        if let Some(p) = &r.paper {
            v.push(p.fuel_steer_l_per_100km);
            v.push(p.fuel_no_steer_l_per_100km);
        }
        v
    });
    let (lo, hi) = ys
        .filter(|y| y.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    let (x0, x1) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.target_kph), b.max(r.target_kph))
        });
    if !lo.is_finite() || !x0.is_finite() {
        return Err(PlotError::NoData {
            path: path.to_path_buf(),
        });
    }
    let pad = 0.08 * (hi - lo).max(1.0);
    let xpad = 0.05 * (x1 - x0).max(1.0);
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let mut ctx = ChartBuilder::on(root)
        .caption(
            format!("{model}: fuel against target speed, ensemble P5-P95 and P50"),
            (FAMILY, TITLE_PX),
        )
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(x0 - xpad..x1 + xpad, lo - pad..hi + pad)
        .map_err(|x| e(x.to_string()))?;
    ctx.configure_mesh()
        .x_desc("target speed (km/h)")
        .y_desc("fuel (L/100 km)")
        .axis_desc_style((FAMILY, LABEL_PX))
        .label_style((FAMILY, TICK_PX))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .map_err(|x| e(x.to_string()))?;
    type Pick = fn(&BandRow) -> crate::ensemble::stats::Band3;
    let sides: [(&str, Pick, usize); 2] = [
        ("with steering", |r| r.steer.fuel_l_per_100km, 0),
        ("without steering", |r| r.no_steer.fuel_l_per_100km, 1),
    ];
    for (name, pick, ci) in sides {
        let c = series_color(ci);
        let mut poly: Vec<(f64, f64)> = rows.iter().map(|r| (r.target_kph, pick(r).p95)).collect();
        poly.extend(rows.iter().rev().map(|r| (r.target_kph, pick(r).p5)));
        ctx.draw_series(std::iter::once(Polygon::new(
            poly,
            c.mix(BAND_ALPHA).filled(),
        )))
        .map_err(|x| e(x.to_string()))?
        .label(format!("{name}, P5-P95"))
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 6), (x + 20, y + 6)], c.mix(BAND_ALPHA).filled())
        });
        ctx.draw_series(LineSeries::new(
            rows.iter().map(|r| (r.target_kph, pick(r).p50)),
            c.stroke_width(LINE_PX),
        ))
        .map_err(|x| e(x.to_string()))?
        .label(format!("{name}, P50"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(LINE_PX)));
        let paper: Vec<(f64, f64)> = rows
            .iter()
            .filter_map(|r| {
                r.paper.as_ref().map(|p| {
                    let y = if ci == 0 {
                        p.fuel_steer_l_per_100km
                    } else {
                        p.fuel_no_steer_l_per_100km
                    };
                    (r.target_kph, y)
                })
            })
            .collect();
        ctx.draw_series(
            paper
                .into_iter()
                .map(|p| Circle::new(p, MARKER_PX, c.filled())),
        )
        .map_err(|x| e(x.to_string()))?
        .label(format!("paper Table 1, {name}"))
        .legend(move |(x, y)| Circle::new((x + 10, y), MARKER_PX, c.filled()));
    }
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FAMILY, TICK_PX))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|x| e(x.to_string()))?;
    root.present().map_err(|x| e(x.to_string()))
}

/// The steering delta against target speed: each model's P5-P95 band and P50 line (`rows` holds
/// the rows of every model run), the paper's points.
fn fan_delta(path: &Path, rows: &[BandRow]) -> Result<(), PlotError> {
    render_png(path, SIZE_PX, |root| fan_delta_on(root, path, rows))
}

fn fan_delta_on(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    path: &Path,
    rows: &[BandRow],
) -> Result<(), PlotError> {
    let e = PlotError::writing(path);
    let ys = rows.iter().flat_map(|r| {
        let mut v = vec![r.steer_delta_pct.p5, r.steer_delta_pct.p95];
        v.extend(r.paper.as_ref().map(|p| p.steer_delta_pct));
        v
    });
    let (lo, hi) = ys
        .filter(|y| y.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| {
            (a.min(y), b.max(y))
        });
    let (x0, x1) = rows
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), r| {
            (a.min(r.target_kph), b.max(r.target_kph))
        });
    if !lo.is_finite() || !x0.is_finite() {
        return Err(PlotError::NoData {
            path: path.to_path_buf(),
        });
    }
    let lo = lo.min(0.0);
    let pad = 0.08 * (hi - lo).max(1.0);
    let xpad = 0.05 * (x1 - x0).max(1.0);
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let mut ctx = ChartBuilder::on(root)
        .caption(
            "Steering delta against target speed: ensemble P5-P95 and P50",
            (FAMILY, TITLE_PX),
        )
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(75)
        .build_cartesian_2d(x0 - xpad..x1 + xpad, lo - pad..hi + pad)
        .map_err(|x| e(x.to_string()))?;
    ctx.configure_mesh()
        .x_desc("target speed (km/h)")
        .y_desc("steering delta (%)")
        .axis_desc_style((FAMILY, LABEL_PX))
        .label_style((FAMILY, TICK_PX))
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .map_err(|x| e(x.to_string()))?;
    for (ci, model) in [Method::Quasi, Method::Dynamic].into_iter().enumerate() {
        let r: Vec<&BandRow> = rows.iter().filter(|r| r.method == model.name()).collect();
        if r.is_empty() {
            continue;
        }
        let name = files_of(model).1;
        let c = series_color(ci);
        let mut poly: Vec<(f64, f64)> = r
            .iter()
            .map(|r| (r.target_kph, r.steer_delta_pct.p95))
            .collect();
        poly.extend(r.iter().rev().map(|r| (r.target_kph, r.steer_delta_pct.p5)));
        ctx.draw_series(std::iter::once(Polygon::new(
            poly,
            c.mix(BAND_ALPHA).filled(),
        )))
        .map_err(|x| e(x.to_string()))?
        .label(format!("{name}, P5-P95"))
        .legend(move |(x, y)| {
            Rectangle::new([(x, y - 6), (x + 20, y + 6)], c.mix(BAND_ALPHA).filled())
        });
        ctx.draw_series(LineSeries::new(
            r.iter().map(|r| (r.target_kph, r.steer_delta_pct.p50)),
            c.stroke_width(LINE_PX),
        ))
        .map_err(|x| e(x.to_string()))?
        .label(format!("{name}, P50"))
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(LINE_PX)));
    }
    let mut paper: Vec<(f64, f64)> = Vec::new();
    for r in rows {
        if let Some(p) = &r.paper {
            if !paper.iter().any(|q| q.0 == r.target_kph) {
                paper.push((r.target_kph, p.steer_delta_pct));
            }
        }
    }
    let c = BLACK;
    ctx.draw_series(
        paper
            .into_iter()
            .map(|p| Circle::new(p, MARKER_PX, c.filled())),
    )
    .map_err(|x| e(x.to_string()))?
    .label("paper Table 1")
    .legend(move |(x, y)| Circle::new((x + 10, y), MARKER_PX, c.filled()));
    ctx.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK.mix(0.4))
        .label_font((FAMILY, TICK_PX))
        .position(SeriesLabelPosition::UpperLeft)
        .draw()
        .map_err(|x| e(x.to_string()))?;
    root.present().map_err(|x| e(x.to_string()))
}

fn tornado(path: &Path, sens: &[SensitivityEntry], model: &str) -> Result<(), PlotError> {
    render_png(path, SIZE_PX, |root| tornado_on(root, path, sens, model))
}

fn tornado_on(
    root: &DrawingArea<BitMapBackend<'_>, Shift>,
    path: &Path,
    sens: &[SensitivityEntry],
    model: &str,
) -> Result<(), PlotError> {
    let e = PlotError::writing(path);
    let rank: Vec<(String, f64)> = ranking(sens, "steer_delta_pct", &[])
        .into_iter()
        .take(TORNADO_BARS)
        .collect();
    if rank.is_empty() {
        return Err(PlotError::NoData {
            path: path.to_path_buf(),
        });
    }
    let n = rank.len();
    let xmax = rank.iter().map(|r| r.1).fold(0.0_f64, f64::max).max(0.05) * 1.1;
    let xmin = rank.iter().map(|r| r.1).fold(0.0_f64, f64::min).min(0.0);
    root.fill(&WHITE).map_err(|x| e(x.to_string()))?;
    let label = |y: &f64| -> String {
        let i = (n as f64 - 0.5 - y).round();
        if (y.fract() - 0.5).abs() < 1e-6 && i >= 0.0 && (i as usize) < n {
            rank[i as usize].0.clone()
        } else {
            String::new()
        }
    };
    let mut ctx = ChartBuilder::on(root)
        .caption(
            format!("{model}: steering delta, first-order index (target mean)"),
            (FAMILY, TITLE_PX),
        )
        .margin(15)
        .x_label_area_size(55)
        .y_label_area_size(330)
        .build_cartesian_2d(xmin..xmax, 0.0..n as f64)
        .map_err(|x| e(x.to_string()))?;
    ctx.configure_mesh()
        .x_desc("first-order index (share of the variance)")
        .axis_desc_style((FAMILY, LABEL_PX))
        .label_style((FAMILY, TICK_PX))
        .y_labels(2 * n + 1)
        .y_label_formatter(&label)
        .light_line_style(WHITE.mix(0.0))
        .bold_line_style(BLACK.mix(0.12))
        .draw()
        .map_err(|x| e(x.to_string()))?;
    let c = series_color(0);
    ctx.draw_series(rank.iter().enumerate().map(|(i, (_, s))| {
        let y = (n - 1 - i) as f64;
        Rectangle::new([(0.0, y + 0.15), (*s, y + 0.85)], c.filled())
    }))
    .map_err(|x| e(x.to_string()))?;
    root.present().map_err(|x| e(x.to_string()))
}

/// Writes the fan chart and the tornado chart of each model with rows in `rows` (quasi:
/// [`ENSEMBLE_PLOT_FILES`], dynamic: [`DYNAMIC_ENSEMBLE_PLOT_FILES`]) and the steering delta's
/// fan chart of all of them ([`DELTA_FAN_FILE`]) into `dir` (created if needed).
pub fn write_ensemble_plots(
    dir: &Path,
    rows: &[BandRow],
    sens: &[SensitivityEntry],
) -> Result<Vec<PathBuf>, PlotError> {
    font::ensure_registered()?;
    let dir = plot_dir(dir)?;
    let mut written = Vec::new();
    for model in [Method::Quasi, Method::Dynamic] {
        let name = model.name();
        let r: Vec<BandRow> = rows.iter().filter(|r| r.method == name).cloned().collect();
        if r.is_empty() {
            continue;
        }
        let s: Vec<SensitivityEntry> = sens.iter().filter(|s| s.method == name).cloned().collect();
        let (files, caption) = files_of(model);
        let paths: Vec<PathBuf> = files.iter().map(|f| dir.join(f)).collect();
        fan(&paths[0], &r, caption)?;
        tornado(&paths[1], &s, caption)?;
        written.extend(paths);
    }
    let delta = dir.join(DELTA_FAN_FILE);
    fan_delta(&delta, rows)?;
    written.push(delta);
    Ok(written)
}
