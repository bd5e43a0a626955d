//! The PNG plots of `tracksim performance --plots DIR`.

use std::path::{Path, PathBuf};

use super::{line_chart, plot_dir, Chart, LegendCorner, PlotError, Series};
use crate::analysis::performance::{PerformanceReport, ACCEL_TARGET_KPH};

/// Published level-road top speed of the M2A2 ODS, km/h [@m2a2-top-speed] (the calibration
/// target of [@cal-range3-end]).
pub const PUBLISHED_TOP_SPEED_KPH: f64 = 61.0;
/// The source paper's figure 5 reading: fuel rate at the minimum radius is about this multiple of
/// the straight-ahead rate at the same speed [@paper-fig5].
pub const PAPER_FIG5_MIN_RADIUS_RATIO: f64 = 2.0;

/// File names written into the plot folder, in the order [`write_performance_plots`] returns them.
pub const PERFORMANCE_PLOT_FILES: [&str; 3] =
    ["speed_on_grade.png", "radius_sweep.png", "acceleration.png"];

/// Writes the three performance plots into `dir` (created if needed) and returns their paths:
/// speed on grade (0-60 %), fuel rate versus turn radius (the figure 5 analogue, log radius axis,
/// the straight-ahead rate as a dashed reference line and the paper's "about 2x at the minimum
/// radius" as a marker), and speed versus time at full throttle from rest.
pub fn write_performance_plots(
    dir: &Path,
    r: &PerformanceReport,
) -> Result<Vec<PathBuf>, PlotError> {
    let dir = plot_dir(dir)?;
    let paths: Vec<PathBuf> = PERFORMANCE_PLOT_FILES.iter().map(|f| dir.join(f)).collect();

    let grade: Vec<(f64, f64)> = r
        .speed_on_grade
        .iter()
        .map(|g| (g.grade_pct, g.speed_kph))
        .collect();
    line_chart(
        &paths[0],
        &Chart::new(
            format!("Highest steady speed on grade ({})", r.surface),
            "grade (%)",
            "speed (km/h)",
        ),
        &[
            Series::line("model", grade),
            Series::markers(
                "FM 3-22.1 level top speed",
                vec![(0.0, PUBLISHED_TOP_SPEED_KPH)],
            ),
        ],
    )?;

    let straight = r
        .radius_sweep
        .iter()
        .find(|p| p.radius_m.is_infinite())
        .map(|p| p.fuel_rate_lph)
        .unwrap_or(f64::NAN);
    let sweep: Vec<(f64, f64)> = r
        .radius_sweep
        .iter()
        .map(|p| (p.radius_m, p.fuel_rate_lph))
        .collect();
    let finite_r = sweep.iter().map(|p| p.0).filter(|x| x.is_finite());
    let r_lo = finite_r.clone().fold(f64::INFINITY, f64::min);
    let r_hi = finite_r.fold(f64::NEG_INFINITY, f64::max);
    line_chart(
        &paths[1],
        &Chart::new(
            format!(
                "Fuel rate in steady turns at {:.0} km/h ({}), cf. paper figure 5",
                r.radius_sweep_speed_kph, r.surface
            ),
            "turn radius (m)",
            "fuel rate (L/h)",
        )
        .log_x(),
        &[
            Series::line("model", sweep),
            Series::dashed("straight ahead", vec![(r_lo, straight), (r_hi, straight)]),
            Series::markers(
                "paper: about 2x straight at the minimum radius",
                vec![(r.min_radius_m, PAPER_FIG5_MIN_RADIUS_RATIO * straight)],
            ),
        ],
    )?;

    let t48 = r.accel_0_48_s;
    line_chart(
        &paths[2],
        &Chart::new(
            format!("Full-throttle acceleration from rest ({})", r.surface),
            "time (s)",
            "speed (km/h)",
        )
        .legend_at(LegendCorner::LowerRight),
        &[
            Series::line("model", r.accel_trace.clone()),
            Series::markers(
                format!("{ACCEL_TARGET_KPH:.0} km/h reached ({t48:.1} s)"),
                vec![(t48, ACCEL_TARGET_KPH)],
            ),
        ],
    )?;
    Ok(paths)
}
