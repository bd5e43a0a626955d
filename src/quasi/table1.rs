//! Table 1's layout: per target speed, the quasi-dynamic lap without and with steering and the
//! extra fuel steering costs (`steer_delta_pct = 100 (steer / no_steer - 1)`, in L/100 km).

use serde::Serialize;

use super::lap::{QuasiError, QuasiLap, QuasiModel, Start};
use super::paper::{row_for, PaperRow, Side};
use crate::course::Course;
use crate::units::kph_to_mps;

/// One row: a target and both laps.
#[derive(Debug, Clone, Serialize)]
pub struct QuasiRow {
    /// Target speed, km/h.
    pub target_kph: f64,
    /// Without steering (course curvature set to zero).
    pub no_steer: Side,
    /// With steering.
    pub steer: Side,
    /// Steering's extra fuel, %.
    pub steer_delta_pct: f64,
    /// The paper's row at this target, if it has one.
    pub paper: Option<PaperRow>,
    /// The laps in full (limits, profile).
    #[serde(skip)]
    pub laps: [QuasiLap; 2],
}

/// The whole table.
#[derive(Debug, Clone, Serialize)]
pub struct QuasiTable {
    /// Course name.
    pub course: String,
    /// How each lap starts.
    pub start: Start,
    /// The rows, in target order.
    pub rows: Vec<QuasiRow>,
}

fn side(l: &QuasiLap) -> Side {
    Side {
        avg_speed_kph: l.avg_speed_kph,
        fuel_l_per_100km: l.fuel_l_per_100km,
    }
}

/// Both quasi laps at every target of `targets_kph`.
pub fn quasi_table(
    model: &QuasiModel<'_>,
    course: &Course,
    targets_kph: &[f64],
    start: Start,
) -> Result<QuasiTable, QuasiError> {
    let mut rows = Vec::with_capacity(targets_kph.len());
    let (straight, turning) = (
        model.metre_limits(course, false)?,
        model.metre_limits(course, true)?,
    );
    for &t in targets_kph {
        let v = kph_to_mps(t);
        let no = model.lap_within(course, &straight, v, start)?;
        let st = model.lap_within(course, &turning, v, start)?;
        rows.push(QuasiRow {
            target_kph: t,
            no_steer: side(&no),
            steer: side(&st),
            steer_delta_pct: 100.0 * (st.fuel_l_per_100km / no.fuel_l_per_100km - 1.0),
            paper: row_for(t),
            laps: [no, st],
        });
    }
    Ok(QuasiTable {
        course: course.name().to_string(),
        start,
        rows,
    })
}
