//! `tracksim lap`: dynamic laps with the PID path follower or a replayed input table, recorded
//! step by step.

use crate::cli::record_run::RunRecorder;
use crate::course::Course;
use crate::sim::files::driver_file::DriverFile;
use crate::sim::lap::{run_lap, LapOptions, LapReport};
use crate::sim::plant::StepSignals;
use crate::sim::replay_lap::run_replay_lap;
use crate::sim::run::Simulation;
use crate::vehicle::model::Vehicle;
use drivers::{DriverTelemetry, ReplayTable};
use std::sync::Arc;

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

/// The name a lap's recording carries, e.g. `munson lap 30 km/h` or `munson lap replaying
/// run.csv`.
pub fn run_name(course: &Course, speed_kph: f64, replay: Option<&std::path::Path>) -> String {
    match replay {
        Some(p) => format!("{} lap replaying {}", course.name(), p.display()),
        None => format!("{} lap {} km/h", course.name(), speed_kph),
    }
}

/// Reads and checks a replay file (`time_s, throttle, brake, steer` rows).
pub fn load_replay(p: &std::path::Path) -> anyhow::Result<Arc<ReplayTable>> {
    let text = std::fs::read_to_string(p)
        .map_err(|e| anyhow::anyhow!("{}: cannot read the replay file: {e}", p.display()))?;
    Ok(Arc::new(ReplayTable::parse(
        &text,
        &p.display().to_string(),
    )?))
}

/// Drives `course` at `speed_kph` with the path follower, or replays `replay`'s inputs when one
/// is given, and feeds every step to `rec`. Returns the report (with its wall time: the
/// simulation alone, not the loading) and a description of what was recorded. A failed lap
/// still finishes the recording, under the partial name with the failure as an error event, so
/// nothing recorded is lost and a good earlier file is not replaced.
pub fn run_recorded(
    vehicle: &Vehicle,
    course: &Course,
    speed_kph: f64,
    replay: Option<Arc<ReplayTable>>,
    opts: &LapOptions,
    mut rec: RunRecorder,
) -> anyhow::Result<(LapReport, String)> {
    let wall = std::time::Instant::now();
    let mut hook =
        |sim: &Simulation<'_>, s: &StepSignals, d: &DriverTelemetry| rec.step_on(sim, s, d, course);
    let result = match replay {
        Some(table) => run_replay_lap(vehicle, course, table, opts.laps, opts, &mut hook),
        None => run_lap(vehicle, course, speed_kph, opts, &mut hook),
    };
    let wall_s = wall.elapsed().as_secs_f64();
    let (mut rep, written) = rec.finish_run(result.map_err(anyhow::Error::from))?;
    rep.wall_time_s = wall_s;
    Ok((rep, written))
}
