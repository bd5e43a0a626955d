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
//! | [`vehicle`] | the plant, in the order power flows: engine -> transmission (gear network, HMPT500-3, controller) -> drivetrain -> hull (planar body, resistances, Merritt steering); the vehicle spec |
//! | [`cpu`] | CPU feature detection for the hot loops compiled for AVX |
//! | [`course`] | centreline import (CSV, GPX, segment TOML), 1 m resampling, curvature, grade, projection |
//! | [`sim`] | simulation state, the Adams-Bashforth integrator, one plant evaluation, the runners (relay test, maneuver, lap) and the driver file they read |
//! | [`analysis`] | tools on top of the model and runners: steady operating points, performance sweeps, speed-loop tuning, fuel breakdown |
//! | [`quasi`] | the source paper's quasi-dynamic method and its tables |
//! | [`calib`] | `tracksim calibrate`: the fit of the unknown course and vehicle parameters against Table 1 |
//! | [`record`] | recorders: the Rerun writer thread, CSV, null; the signal list |
//! | [`plot`] | PNG line charts for `performance --plots` and `compare --plots` |
//! | [`cli`] | clap commands, table and JSON output |
//! | [`inputs`] | every input file kind with the parser the command line uses (what the fuzz targets drive) |
//! | [`jobs`] | what each command computes, as functions the CLI and the Python package share |
//! | [`files`] | writing result files whole (under a partial name, renamed on success) |
//! | [`parallel`] | deterministic parallel map over indices (scoped threads) |
//! | [`bands`] | parameter bands in the vehicle, course and driver files: syntax, checks, stripping, sampling into a file |
//! | [`ensemble`] | the model over samples of the bands: design, percentiles, sensitivity, shards |
//! | [`validate`] | spec validation helpers and the error that names file, key and allowed range |
//! | [`units`] | unit conversions and physical constants |
//!
//! Units are SI inside (m, s, kg, rad, N, W); names carry a unit suffix where a value is not SI
//! (`speed_kph`, `grade_pct`). Conversions live in [`units`].
#![warn(missing_docs)]

pub mod analysis;
pub mod bands;
pub mod bracket;
pub mod calib;
#[cfg(feature = "rerun")]
pub mod cli;
pub mod course;
pub mod cpu;
// The interactive driver and the jobs record through the Rerun recorder and take the CLI's
// vehicle source: they build with the `rerun` feature, as the command line does.
#[cfg(feature = "rerun")]
pub mod drive;
pub mod ensemble;
pub mod files;
pub mod grid;
pub mod inputs;
#[cfg(feature = "rerun")]
pub mod jobs;
pub mod parallel;
pub mod plot;
pub mod quasi;
pub mod record;
pub mod sim;
pub mod units;
pub mod validate;
pub mod vehicle;
