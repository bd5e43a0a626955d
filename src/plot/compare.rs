//! The PNG plots of `tracksim compare --plots DIR`.

use std::path::{Path, PathBuf};

use super::{line_chart, plot_dir, Chart, LegendCorner, PlotError, Series};

/// File names written into the plot folder, in the order [`write_compare_plots`] returns them.
pub const COMPARE_PLOT_FILES: [&str; 3] = [
    "fuel_economy.png",
    "steering_delta.png",
    "speed_along_course.png",
];

/// One target's speed along the course: name, quasi profile and dynamic profile, each
/// (distance m, km/h).
pub type SpeedProfile = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

/// What the comparison plots show, per target speed (km/h) and along the course.
pub struct ComparePlotData {
    /// (target, L/100 km) of the quasi method without steering.
    pub quasi_no_steer: Vec<(f64, f64)>,
    /// (target, L/100 km) of the quasi method with steering.
    pub quasi_steer: Vec<(f64, f64)>,
    /// (target, L/100 km) of the dynamic laps.
    pub dynamic: Vec<(f64, f64)>,
    /// (target, L/100 km) of the paper without steering.
    pub paper_no_steer: Vec<(f64, f64)>,
    /// (target, L/100 km) of the paper with steering.
    pub paper_steer: Vec<(f64, f64)>,
    /// (target, %) steering delta of the quasi method.
    pub quasi_delta: Vec<(f64, f64)>,
    /// (target, %) steering delta of the paper.
    pub paper_delta: Vec<(f64, f64)>,
    /// Per target: (name, quasi profile (station m, km/h), dynamic profile (distance m, km/h)).
    pub speed_profiles: Vec<SpeedProfile>,
}

/// Writes the three comparison plots into `dir` (created if needed): fuel economy versus target
/// speed against the paper (its figure 7 analogue), the steering delta versus target speed, and
/// the speed along the course (quasi-dynamic profile dashed, dynamic lap solid).
pub fn write_compare_plots(dir: &Path, d: &ComparePlotData) -> Result<Vec<PathBuf>, PlotError> {
    let dir = plot_dir(dir)?;
    let paths: Vec<PathBuf> = COMPARE_PLOT_FILES.iter().map(|f| dir.join(f)).collect();
    line_chart(
        &paths[0],
        &Chart::new(
            "Munson fuel economy versus target speed",
            "target speed (km/h)",
            "fuel (L/100 km)",
        )
        .legend_at(LegendCorner::LowerRight),
        &[
            Series::line("quasi-dynamic, with steering", d.quasi_steer.clone()),
            Series::dashed("quasi-dynamic, without steering", d.quasi_no_steer.clone()),
            Series::line("dynamic laps (PID driver)", d.dynamic.clone()),
            // each paper column in the colour of the quasi line it is compared with
            Series::markers("paper Table 1, with steering", d.paper_steer.clone()).with_color(0),
            Series::markers("paper Table 1, without steering", d.paper_no_steer.clone())
                .with_color(1),
        ],
    )?;
    line_chart(
        &paths[1],
        &Chart::new(
            "Extra fuel for steering",
            "target speed (km/h)",
            "steering delta (%)",
        ),
        &[
            Series::line("quasi-dynamic", d.quasi_delta.clone()),
            Series::markers("paper Table 1", d.paper_delta.clone()),
        ],
    )?;
    let mut series = Vec::new();
    // one colour per target: its quasi profile dashed, its dynamic lap solid
    for (i, (name, q, dy)) in d.speed_profiles.iter().enumerate() {
        series.push(Series::dashed(format!("{name} quasi"), q.clone()).with_color(i));
        series.push(Series::line(format!("{name} dynamic"), dy.clone()).with_color(i));
    }
    line_chart(
        &paths[2],
        &Chart::new(
            "Speed along the course",
            "course distance (m)",
            "speed (km/h)",
        )
        .legend_at(LegendCorner::LowerRight),
        &series,
    )?;
    Ok(paths)
}
