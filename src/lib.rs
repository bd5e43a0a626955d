//! # tracksim
//!
//! A closed-loop, driver-in-the-loop simulator of a tracked vehicle's powertrain, steering and
//! fuel use. The default vehicle is the M2A2 Bradley with its HMPT500-3 hydromechanical steering
//! transmission; the default course is the Munson fuel-economy loop.
//!
//! ## The crate map
//!
//! | module | what it holds |
//! |---|---|
//! | [`vehicle`] | the plant: engine, transmission (gear network + HMPT500-3 + controller), drivetrain, hull, Merritt steering, the vehicle spec |
//! | [`course`] | centreline import (CSV, GPX, segment TOML), 1 m resampling, curvature, grade, projection |
//! | [`sim`] | simulation state, the Adams-Bashforth integrator, one step, lap and maneuver runners |
//! | [`quasi`] | the source paper's quasi-dynamic method and its tables |
//! | [`files`] | writing result files whole (beside, then renamed) |
//! | [`parallel`] | deterministic parallel map over indices (crossbeam scoped threads) |
//! | [`record`] | recorders: the Rerun writer thread, CSV, null; the signal list |
//! | [`calib`] | `tracksim calibrate`: the fit of the unknown course and vehicle parameters against Table 1 |
//! | [`cli`] | clap commands, table and JSON output |
//! | [`validate`] | spec validation helpers and the error that names file, key and allowed range |
//!
//! Units are SI inside (m, s, kg, rad, N, W); names carry a unit suffix where a value is not SI
//! (`speed_kph`, `grade_pct`). Conversions live in [`units`].
#![warn(missing_docs)]

pub mod calib;
pub mod cli;
pub mod course;
pub mod files;
pub mod parallel;
pub mod plot;
pub mod quasi;
pub mod record;
pub mod sim;
pub mod units;
pub mod validate;
pub mod vehicle;
