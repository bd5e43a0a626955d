//! `tracksim calibrate`: the honest calibration of the unknown parameters against the source
//! paper's Table 1.
//!
//! Five parameters ([`params::PARAMS`]) are fitted to three published columns: the course's
//! grade and radius scales to the two average-speed columns, the accessory load and the
//! rolling (running-gear) resistance law `C_RR = c_rr0 + slope V` to the without-steering fuel
//! column (a per-time, a per-distance and a speed-proportional term: the three shapes the
//! column's U needs; with two the fit stayed 6.6 % off).
//! The with-steering fuel column and the steering delta are then *predictions*: the report
//! gives their errors against Table 1, and the level top speed (61 km/h, FM 3-22.1 [@m2a2-top-speed]) is kept as
//! an out-of-sample check on the vehicle.

pub mod diagnose;
pub mod fit;
pub mod interval;
pub mod params;
pub mod prior;

use serde::Serialize;

pub use fit::{fit, Column, FitError, FitResult, Inputs, Model};
pub use prior::Prior;

use crate::quasi::paper::PaperRow;

/// Largest absolute relative error of a column, %.
fn max_abs_pct(e: &[f64]) -> f64 {
    100.0 * e.iter().fold(0.0_f64, |m, x| m.max(x.abs()))
}

/// Error summary of the fitted model against Table 1.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorSummary {
    /// Max |error| of the W/O-steer average speeds, % (fitted by grade_scale).
    pub no_steer_speed_max_pct: f64,
    /// Max |error| of the with-steer average speeds, % (fitted by radius_scale).
    pub steer_speed_max_pct: f64,
    /// Max |error| of the W/O-steer fuel, % (fitted by accessory load and c_rr0).
    pub no_steer_fuel_max_pct: f64,
    /// Max |error| of the with-steer fuel, % (prediction).
    pub steer_fuel_max_pct: f64,
    /// Max |model - paper| of the steering delta, percentage points (prediction).
    pub steer_delta_max_points: f64,
}

/// The summary of `rows` against `paper`.
pub fn summary(rows: &[crate::quasi::QuasiRow], paper: &[PaperRow]) -> ErrorSummary {
    let e = |c| max_abs_pct(&fit::column_errors(rows, paper, c));
    ErrorSummary {
        no_steer_speed_max_pct: e(Column::NoSteerSpeed),
        steer_speed_max_pct: e(Column::SteerSpeed),
        no_steer_fuel_max_pct: e(Column::NoSteerFuel),
        steer_fuel_max_pct: e(Column::SteerFuel),
        steer_delta_max_points: rows
            .iter()
            .zip(paper)
            .map(|(m, p)| (m.steer_delta_pct - p.steer_delta_pct).abs())
            .fold(0.0, f64::max),
    }
}
