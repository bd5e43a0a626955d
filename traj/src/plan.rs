//! [`calculate`]: validation, brake pre-trajectory, then the time-optimal profile.

use crate::brake;
use crate::error::TrajError;
use crate::input::{Input, State, Target};
use crate::position;
use crate::profile::Problem;
use crate::trajectory::{Direction, ProfileKind, Trajectory};
use crate::velocity;

/// Plans the time-optimal jerk-limited trajectory for `input`.
///
/// Steps: [`Input::validate`]; a brake pre-trajectory if the current state lies outside the
/// limits ([`crate::brake`]); then the velocity-interface ([`crate::velocity`]) or
/// position-interface ([`crate::position`]) profile from the braked state. Does not allocate.
pub fn calculate(input: &Input) -> Result<Trajectory, TrajError> {
    input.validate()?;
    let lim = &input.limits;
    let (j, amax, amin) = (lim.max_jerk, lim.max_acceleration, lim.min_acceleration);
    let cur = input.current;
    let brake = brake::plan(cur.velocity, cur.acceleration, lim);
    let (p, v, a) = brake.end_state(cur.position, cur.velocity, cur.acceleration);
    let brake_phases = brake.phases().iter().map(|&seg| (seg, true));
    let (vf, af) = (input.target.velocity(), input.target.acceleration());
    let no_profile = |pf: f64| TrajError::NoProfile {
        position: p,
        velocity: v,
        acceleration: a,
        target_position: pf,
        target_velocity: vf,
        target_acceleration: af,
    };
    match input.target {
        Target::Velocity { .. } => {
            let prof =
                velocity::optimal(v, a, vf, af, amax, amin, j).ok_or(no_profile(f64::NAN))?;
            let end = State::new(p + prof.displacement(v, a), vf, af);
            let main = prof.segments().into_iter().map(|seg| (seg, false));
            let direction = if prof.jerk > 0.0 {
                Direction::Up
            } else {
                Direction::Down
            };
            Ok(Trajectory::from_phases(
                cur,
                brake_phases.chain(main),
                end,
                lim,
                ProfileKind::VelocityChange,
                direction,
            ))
        }
        Target::Position(target) => {
            let pb = Problem {
                v0: v,
                a0: a,
                vf,
                af,
                dp: target.position - p,
                vmax: lim.max_velocity,
                vmin: lim.min_velocity,
                amax,
                amin,
                j,
            };
            let sol = position::solve(&pb).ok_or(no_profile(target.position))?;
            let main = sol.segments.into_iter().map(|seg| (seg, false));
            Ok(Trajectory::from_phases(
                cur,
                brake_phases.chain(main),
                target,
                lim,
                sol.kind,
                sol.direction,
            ))
        }
    }
}
