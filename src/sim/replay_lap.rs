//! Replayed laps (`tracksim lap --replay FILE`): the [`drivers::Replay`] data driver drives a
//! course from rest on the start line, as a `tracksim drive` session starts, until the
//! replay's last row (its end time) or the end of the measured distance, whichever comes first.

use drivers::{Replay, ReplayTable};

use super::lap::{run_lap_with, LapError, LapFlow, LapOptions, LapPlan, LapReport};
use super::maneuver::StepHook;
use crate::course::Course;
use crate::vehicle::model::Vehicle;

/// Drives `laps` laps of `course` (one on an open course) with the controls of `table`.
pub fn run_replay_lap(
    vehicle: &Vehicle,
    course: &Course,
    table: std::sync::Arc<ReplayTable>,
    laps: usize,
    opts: &LapOptions,
    hook: &mut StepHook<'_>,
) -> Result<LapReport, LapError> {
    let mut driver = Replay::new(table);
    let end_s = driver.end_time_s();
    let plan = LapPlan::from_start(course, laps);
    run_lap_with(
        vehicle,
        course,
        &mut driver,
        &plan,
        opts,
        hook,
        &mut |u, _| {
            if u.sim.state.t >= end_s {
                LapFlow::Stop
            } else {
                LapFlow::Continue
            }
        },
    )
}
