//! `tracksim quasi`: the source paper's quasi-dynamic method in Table 1's layout.

use serde::Serialize;

use crate::course::Course;
use crate::quasi::tables::TableStats;
use crate::quasi::{quasi_table, QuasiModel, QuasiTable, Start};
use crate::vehicle::model::Vehicle;

/// What `tracksim quasi --json` prints: Table 1's rows plus the table build figures.
#[derive(Debug, Clone, Serialize)]
pub struct QuasiReport {
    /// Course, start and the rows.
    #[serde(flatten)]
    pub table: QuasiTable,
    /// The steady-state tables: size, entries the laps solved, build time.
    pub tables: TableStats,
    /// The lateral cap in turns, g (`null`: none, the paper's method).
    pub turn_limit_g: Option<f64>,
    /// Wall time of the tables and laps, s.
    pub wall_time_s: f64,
}

/// Builds the tables for `speeds_kph` (km/h) on `threads` threads and runs both quasi laps
/// (without and with steering) at each target from `start`; `turn_limit_g` caps the lateral
/// acceleration in turns, g.
pub fn run(
    vehicle: &Vehicle,
    course: &Course,
    speeds_kph: &[f64],
    start: Start,
    turn_limit_g: Option<f64>,
    threads: usize,
) -> anyhow::Result<QuasiReport> {
    let wall = std::time::Instant::now();
    let surface = vehicle.surface(vehicle.default_surface)?;
    let mut model = QuasiModel::for_targets(vehicle, &surface, course, speeds_kph, threads)?;
    if let Some(g) = turn_limit_g {
        model.turn_lateral_limit_mps2 = g * crate::units::G;
    }
    let table = quasi_table(&model, course, speeds_kph, start)?;
    Ok(QuasiReport {
        table,
        tables: model.tables.stats(),
        turn_limit_g,
        wall_time_s: wall.elapsed().as_secs_f64(),
    })
}
