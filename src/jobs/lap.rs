//! `tracksim lap`: dynamic laps with the PID path follower, recorded step by step.

use crate::cli::record_run::RunRecorder;
use crate::course::Course;
use crate::record::EventLevel;
use crate::sim::files::driver_file::DriverFile;
use crate::sim::lap::{run_lap, LapOptions, LapReport};
use crate::vehicle::model::Vehicle;

/// Lap options as `tracksim lap` sets them: `laps` measured laps (at least one) after the
/// default run-in, driven by `driver`, optionally paced to the wall clock. Checks `speed_kph`
/// (km/h, positive) too, so a bad target fails before any recording is opened.
pub fn lap_options(
    laps: usize,
    speed_kph: f64,
    driver: DriverFile,
    realtime: bool,
) -> anyhow::Result<LapOptions> {
    if laps == 0 {
        anyhow::bail!("--laps must be at least 1");
    }
    if !(speed_kph.is_finite() && speed_kph > 0.0) {
        anyhow::bail!("--speed-kph must be a positive speed, found {speed_kph}");
    }
    Ok(LapOptions {
        laps,
        driver: std::sync::Arc::new(driver),
        realtime,
        ..LapOptions::default()
    })
}

/// The name a lap's recording carries, e.g. `munson lap 30 km/h`.
pub fn run_name(course: &Course, speed_kph: f64) -> String {
    format!("{} lap {} km/h", course.name(), speed_kph)
}

/// Drives `course` at `speed_kph` and feeds every step to `rec`. Returns the report (with its
/// wall time: the simulation alone, not the loading) and a description of what was recorded.
/// A failed lap still finishes the recording, with the failure as an error event, so nothing
/// recorded is lost.
pub fn run_recorded(
    vehicle: &Vehicle,
    course: &Course,
    speed_kph: f64,
    opts: &LapOptions,
    mut rec: RunRecorder,
) -> anyhow::Result<(LapReport, String)> {
    let wall = std::time::Instant::now();
    let result = run_lap(vehicle, course, speed_kph, opts, &mut |sim, s, d| {
        rec.step_on(sim, s, d, course)
    });
    let wall_s = wall.elapsed().as_secs_f64();
    if let Err(e) = &result {
        rec.event(f64::NAN, EventLevel::Error, &e.to_string());
    }
    let written = rec.finish()?;
    let mut rep = result?;
    rep.wall_time_s = wall_s;
    Ok((rep, written))
}
