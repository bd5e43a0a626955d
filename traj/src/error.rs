//! Typed errors: every input check names the field and the offending value.

use std::fmt;

/// The input field an error refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Field {
    /// `Input::current.position` (m).
    CurrentPosition,
    /// `Input::current.velocity` (m/s).
    CurrentVelocity,
    /// `Input::current.acceleration` (m/s²).
    CurrentAcceleration,
    /// The target position (m) (position interface only).
    TargetPosition,
    /// The target velocity (m/s).
    TargetVelocity,
    /// The target acceleration (m/s²).
    TargetAcceleration,
    /// `Limits::max_velocity` (m/s).
    MaxVelocity,
    /// `Limits::min_velocity` (m/s).
    MinVelocity,
    /// `Limits::max_acceleration` (m/s²).
    MaxAcceleration,
    /// `Limits::min_acceleration` (m/s²).
    MinAcceleration,
    /// `Limits::max_jerk` (m/s³).
    MaxJerk,
    /// The cycle time of an [`Otg`](crate::Otg) (s).
    CycleTime,
}

impl fmt::Display for Field {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let name = match self {
            Field::CurrentPosition => "current.position",
            Field::CurrentVelocity => "current.velocity",
            Field::CurrentAcceleration => "current.acceleration",
            Field::TargetPosition => "target.position",
            Field::TargetVelocity => "target.velocity",
            Field::TargetAcceleration => "target.acceleration",
            Field::MaxVelocity => "limits.max_velocity",
            Field::MinVelocity => "limits.min_velocity",
            Field::MaxAcceleration => "limits.max_acceleration",
            Field::MinAcceleration => "limits.min_acceleration",
            Field::MaxJerk => "limits.max_jerk",
            Field::CycleTime => "cycle_time",
        };
        f.write_str(name)
    }
}

/// Everything that can go wrong when planning a trajectory.
///
/// Validation errors (all but [`TrajError::NoProfile`]) are raised before any computation and
/// name the field and the value that was rejected.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum TrajError {
    /// A value is NaN or infinite.
    #[error("{field} must be a finite number, got {value}")]
    NonFinite {
        /// The offending field.
        field: Field,
        /// The value that was given.
        value: f64,
    },
    /// A magnitude is beyond what the absolute tolerances of the solver are meant for.
    #[error("{field} = {value} is too large: |value| must not exceed {max}")]
    TooLarge {
        /// The offending field.
        field: Field,
        /// The value that was given.
        value: f64,
        /// The largest accepted magnitude.
        max: f64,
    },
    /// A limit (or the cycle time) that must be strictly positive is not.
    #[error("{field} must be greater than zero, got {value}")]
    NotPositive {
        /// The offending field.
        field: Field,
        /// The value that was given.
        value: f64,
    },
    /// `min_acceleration` must be strictly negative (otherwise the motion could never slow down).
    #[error("{field} must be less than zero, got {value}")]
    NotNegative {
        /// The offending field.
        field: Field,
        /// The value that was given.
        value: f64,
    },
    /// `min_velocity` must not be positive (standing still must be allowed).
    #[error("{field} must be zero or negative, got {value}")]
    Positive {
        /// The offending field.
        field: Field,
        /// The value that was given.
        value: f64,
    },
    /// A target velocity or acceleration lies outside `[min, max]` of its limit.
    #[error("{field} = {value} is outside the limits [{min}, {max}]")]
    TargetOutsideLimits {
        /// The offending field.
        field: Field,
        /// The value that was given.
        value: f64,
        /// The lower limit.
        min: f64,
        /// The upper limit.
        max: f64,
    },
    /// The target acceleration cannot be removed without crossing a velocity limit, before or
    /// after the target: bringing an acceleration `a` to zero at the jerk limit `j` moves the
    /// velocity by `a²/(2j)`, so every target needs
    /// `v_min + a²/(2j) <= v <= v_max - a²/(2j)` (for `a != 0`). Before the target this is
    /// reachability; after it, the target must allow the motion to go on within the limits
    /// (so that every state on the trajectory is within the limits and can be re-planned from
    /// without a brake).
    #[error(
        "target (velocity {velocity}, acceleration {acceleration}) is not within the limits: \
         removing the acceleration at max_jerk {jerk} {when} the target passes velocity \
         {extreme_velocity}, beyond the limit {limit}"
    )]
    TargetAccelerationTooLarge {
        /// The target velocity.
        velocity: f64,
        /// The target acceleration.
        acceleration: f64,
        /// The jerk limit.
        jerk: f64,
        /// `"before"` or `"after"`.
        when: &'static str,
        /// The velocity at which the acceleration would be zero.
        extreme_velocity: f64,
        /// The velocity limit it violates.
        limit: f64,
    },
    /// No profile within the limits reaches the target. This happens when `min_velocity = 0`
    /// and the target lies behind the (braked) current position or too close to stop; it would
    /// otherwise indicate a numerical failure of the solver.
    #[error(
        "no jerk-limited trajectory reaches target position {target_position} (velocity \
         {target_velocity}, acceleration {target_acceleration}) from position {position} \
         (velocity {velocity}, acceleration {acceleration}) within the limits"
    )]
    NoProfile {
        /// Current position (after the brake pre-trajectory).
        position: f64,
        /// Current velocity (after the brake pre-trajectory).
        velocity: f64,
        /// Current acceleration (after the brake pre-trajectory).
        acceleration: f64,
        /// Target position (NaN for the velocity interface, where it is free).
        target_position: f64,
        /// Target velocity.
        target_velocity: f64,
        /// Target acceleration.
        target_acceleration: f64,
    },
}
