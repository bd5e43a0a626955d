//! The source paper's quasi-dynamic method: steady-state tables, full-throttle recovery, and the
//! per-metre course calculation that gave its Table 1.
//!
//! | file | what it holds |
//! |---|---|
//! | `axis.rs` | uniform table axes and multilinear interpolation |
//! | `tables.rs` | fuel rate over speed x grade x curvature, speed on grade, speed in turn |
//! | `recovery.rs` | full-throttle acceleration and fuel rate versus speed on each grade |
//! | `lap.rs` | the course speed at each metre, time and fuel, with and without steering |
//! | `table1.rs` | Table 1's layout: both laps per target and the steering delta |
//! | `paper.rs` | the paper's Table 1 numbers (data/paper-table1.toml) |

pub mod axis;
pub mod lap;
pub mod paper;
pub mod recovery;
pub mod table1;
pub mod tables;

pub use lap::{Limit, MetreLimits, ProfilePoint, QuasiError, QuasiLap, QuasiModel, Start};
pub use recovery::Recovery;
pub use table1::{quasi_table, QuasiRow, QuasiTable};
pub use tables::{SteadyTables, TableAxes, TableResolution};

use crate::course::Course;
use crate::sim::run::SimError;
use crate::vehicle::hull::surface::Surface;
use crate::vehicle::model::Vehicle;

/// Margin on the highest target of the table axes, m/s (so interpolation never clamps at it).
const SPEED_AXIS_MARGIN_MPS: f64 = 1.0;

impl<'v> QuasiModel<'v> {
    /// Builds the tables for `course` (its grade and curvature extents) up to `v_max_mps` on
    /// `surface`, on `threads` threads.
    pub fn build(
        vehicle: &'v Vehicle,
        surface: &Surface,
        course: &Course,
        v_max_mps: f64,
        res: &TableResolution,
        threads: usize,
    ) -> Result<Self, SimError> {
        Self::from_axes(
            vehicle,
            surface,
            Self::axes_for(course, v_max_mps, res),
            v_max_mps,
            threads,
        )
    }

    /// The table axes [`QuasiModel::build`] uses for `course` up to `v_max_mps`.
    pub fn axes_for(course: &Course, v_max_mps: f64, res: &TableResolution) -> TableAxes {
        let (g_min, g_max, k_max) = extents(course);
        TableAxes::covering(v_max_mps + SPEED_AXIS_MARGIN_MPS, g_min, g_max, k_max, res)
    }

    /// Builds the tables on `axes` and the full-throttle recovery up to `v_max_mps` (plus one
    /// speed node) on `surface`, on `threads` threads. [`QuasiModel::build`] with axes of the
    /// caller's choice (for example one set covering several courses, [`TableAxes::extended`]).
    pub fn from_axes(
        vehicle: &'v Vehicle,
        surface: &Surface,
        axes: TableAxes,
        v_max_mps: f64,
        threads: usize,
    ) -> Result<Self, SimError> {
        let tables = SteadyTables::build(vehicle, surface, axes, threads);
        // A lap reads the recovery table below its target (the mean speed of a recovering
        // metre, and half a metre's gain above the speed it enters at): one speed node above
        // the highest target covers every read, and the runs stop once they pass it.
        let recovery = Recovery::build(
            vehicle,
            surface,
            axes.grade,
            v_max_mps + recovery::SPEED_STEP_MPS,
            threads,
        )?;
        Ok(Self {
            vehicle,
            tables,
            recovery,
            turn_lateral_limit_mps2: f64::INFINITY,
        })
    }

    /// [`QuasiModel::build`] at the default resolution, covering the highest of `targets_kph`.
    pub fn for_targets(
        vehicle: &'v Vehicle,
        surface: &Surface,
        course: &Course,
        targets_kph: &[f64],
        threads: usize,
    ) -> Result<Self, SimError> {
        let v_max_kph = targets_kph.iter().copied().fold(0.0, f64::max);
        Self::build(
            vehicle,
            surface,
            course,
            crate::units::kph_to_mps(v_max_kph),
            &TableResolution::default(),
            threads,
        )
    }
}

/// A course's grade extents (level road included) and its largest absolute curvature.
pub fn extents(course: &Course) -> (f64, f64, f64) {
    let g = course.grade();
    let g_min = g.iter().copied().fold(0.0, f64::min);
    let g_max = g.iter().copied().fold(0.0, f64::max);
    let k_max = course
        .curvature_per_m()
        .iter()
        .fold(0.0_f64, |m, k| m.max(k.abs()));
    (g_min, g_max, k_max)
}
