//! The kinematic state, the target and the planning input, with their validation.

use crate::error::{Field, TrajError};
use crate::limits::{check_value, Limits};
use crate::tolerance;

/// Position, velocity and acceleration of the degree of freedom (SI units: m, m/s, m/s²; for
/// the path-following driver the position is the distance along the path).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct State {
    /// Position (m).
    pub position: f64,
    /// Velocity (m/s).
    pub velocity: f64,
    /// Acceleration (m/s²).
    pub acceleration: f64,
}

impl State {
    /// A state from its three components.
    pub const fn new(position: f64, velocity: f64, acceleration: f64) -> Self {
        Self {
            position,
            velocity,
            acceleration,
        }
    }
}

/// What to reach: the control interface of ruckig, for one degree of freedom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Target {
    /// Position interface: reach the full state (position, velocity, acceleration).
    Position(State),
    /// Velocity interface: reach a velocity and an acceleration; the position is free.
    Velocity {
        /// Target velocity (m/s).
        velocity: f64,
        /// Target acceleration (m/s²).
        acceleration: f64,
    },
}

impl Target {
    /// The target velocity.
    pub fn velocity(&self) -> f64 {
        match *self {
            Target::Position(s) => s.velocity,
            Target::Velocity { velocity, .. } => velocity,
        }
    }

    /// The target acceleration.
    pub fn acceleration(&self) -> f64 {
        match *self {
            Target::Position(s) => s.acceleration,
            Target::Velocity { acceleration, .. } => acceleration,
        }
    }
}

/// Everything [`calculate`](crate::calculate) needs: where we are, where to go, the limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input {
    /// The current state. It may lie outside the limits; a brake pre-trajectory then brings it
    /// back inside first.
    pub current: State,
    /// The target. It must lie within the limits.
    pub target: Target,
    /// The kinematic limits.
    pub limits: Limits,
}

impl Input {
    /// A position-interface input.
    pub fn position(current: State, target: State, limits: Limits) -> Self {
        Self {
            current,
            target: Target::Position(target),
            limits,
        }
    }

    /// A velocity-interface input.
    pub fn velocity(current: State, velocity: f64, acceleration: f64, limits: Limits) -> Self {
        Self {
            current,
            target: Target::Velocity {
                velocity,
                acceleration,
            },
            limits,
        }
    }

    /// Checks the whole input; see [`TrajError`] for what is rejected.
    ///
    /// The current state only has to be finite (states outside the limits are braked). The
    /// target must satisfy the limits: `v_min <= v_f <= v_max`, `a_min <= a_f <= a_max` exactly,
    /// and the jerk condition `v_min + a_f²/(2 j_max) <= v_f <= v_max - a_f²/(2 j_max)` (its
    /// acceleration can be removed without crossing a velocity limit, before or after the
    /// target) up to the relative rounding allowance [`tolerance::TARGET`].
    pub fn validate(&self) -> Result<(), TrajError> {
        self.limits.validate()?;
        check_value(Field::CurrentPosition, self.current.position)?;
        check_value(Field::CurrentVelocity, self.current.velocity)?;
        check_value(Field::CurrentAcceleration, self.current.acceleration)?;
        if let Target::Position(s) = self.target {
            check_value(Field::TargetPosition, s.position)?;
        }
        let (vf, af) = (self.target.velocity(), self.target.acceleration());
        check_value(Field::TargetVelocity, vf)?;
        check_value(Field::TargetAcceleration, af)?;
        let lim = &self.limits;
        if !(lim.min_velocity..=lim.max_velocity).contains(&vf) {
            return Err(TrajError::TargetOutsideLimits {
                field: Field::TargetVelocity,
                value: vf,
                min: lim.min_velocity,
                max: lim.max_velocity,
            });
        }
        if !(lim.min_acceleration..=lim.max_acceleration).contains(&af) {
            return Err(TrajError::TargetOutsideLimits {
                field: Field::TargetAcceleration,
                value: af,
                min: lim.min_acceleration,
                max: lim.max_acceleration,
            });
        }
        // The acceleration returns to zero at best within |a_f|/j_max, and the velocity moves by
        // a_f²/(2 j_max) meanwhile: against the sign of a_f before the target, with it after.
        let swing = af * af / (2.0 * lim.max_jerk);
        let (low, high) = (vf - swing, vf + swing);
        let (before_high, after_high) = if af < 0.0 {
            ("before", "after")
        } else {
            ("after", "before")
        };
        for (extreme, limit, violated, when) in [
            (
                high,
                lim.max_velocity,
                target_above(high, lim.max_velocity),
                before_high,
            ),
            (
                low,
                lim.min_velocity,
                target_above(lim.min_velocity, low),
                after_high,
            ),
        ] {
            if violated && af != 0.0 {
                return Err(TrajError::TargetAccelerationTooLarge {
                    velocity: vf,
                    acceleration: af,
                    jerk: lim.max_jerk,
                    when,
                    extreme_velocity: extreme,
                    limit,
                });
            }
        }
        Ok(())
    }
}

/// `value > limit` beyond the rounding allowance [`tolerance::TARGET`].
fn target_above(value: f64, limit: f64) -> bool {
    value > limit + tolerance::TARGET * value.abs().max(limit.abs()).max(1.0)
}
