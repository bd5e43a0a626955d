//! Kinematic limits of the single degree of freedom and their validation.

use crate::error::{Field, TrajError};

/// Largest magnitude accepted for any input value.
///
/// The solver's acceptance tolerances are absolute (see [`crate::tolerance`]), like ruckig's;
/// they are meaningful for SI values of moderate size. 1e9 keeps `value * f64::EPSILON` around
/// 1e-7, the order of the position tolerance, so larger inputs could not meet the guarantees.
pub const MAX_MAGNITUDE: f64 = 1e9;

/// Velocity, acceleration and jerk limits.
///
/// `min_velocity` and `min_acceleration` are separate (directional) limits: a vehicle may brake
/// harder than it accelerates (`min_acceleration = -6.0` with `max_acceleration = 1.5`), and
/// `min_velocity = 0.0` forbids reversing. The jerk limit is symmetric.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Largest velocity, `> 0` (m/s).
    pub max_velocity: f64,
    /// Smallest (most negative) velocity, `<= 0` (m/s). [`Limits::new`] sets `-max_velocity`.
    pub min_velocity: f64,
    /// Largest acceleration, `> 0` (m/s²).
    pub max_acceleration: f64,
    /// Smallest (most negative, braking) acceleration, `< 0` (m/s²). [`Limits::new`] sets
    /// `-max_acceleration`.
    pub min_acceleration: f64,
    /// Largest magnitude of the jerk, `> 0` (m/s³).
    pub max_jerk: f64,
}

impl Limits {
    /// Symmetric limits: `min_velocity = -max_velocity`, `min_acceleration = -max_acceleration`.
    pub fn new(max_velocity: f64, max_acceleration: f64, max_jerk: f64) -> Self {
        Self {
            max_velocity,
            min_velocity: -max_velocity,
            max_acceleration,
            min_acceleration: -max_acceleration,
            max_jerk,
        }
    }

    /// The same limits with another `min_velocity` (must be `<= 0`).
    pub fn with_min_velocity(mut self, min_velocity: f64) -> Self {
        self.min_velocity = min_velocity;
        self
    }

    /// The same limits with another (braking) `min_acceleration` (must be `< 0`).
    pub fn with_min_acceleration(mut self, min_acceleration: f64) -> Self {
        self.min_acceleration = min_acceleration;
        self
    }

    /// Checks every limit: finite, not too large, correct sign.
    pub fn validate(&self) -> Result<(), TrajError> {
        let fields = [
            (Field::MaxVelocity, self.max_velocity),
            (Field::MinVelocity, self.min_velocity),
            (Field::MaxAcceleration, self.max_acceleration),
            (Field::MinAcceleration, self.min_acceleration),
            (Field::MaxJerk, self.max_jerk),
        ];
        for (field, value) in fields {
            check_value(field, value)?;
        }
        for (field, value) in [
            (Field::MaxVelocity, self.max_velocity),
            (Field::MaxAcceleration, self.max_acceleration),
            (Field::MaxJerk, self.max_jerk),
        ] {
            if value <= 0.0 {
                return Err(TrajError::NotPositive { field, value });
            }
        }
        if self.min_velocity > 0.0 {
            return Err(TrajError::Positive {
                field: Field::MinVelocity,
                value: self.min_velocity,
            });
        }
        if self.min_acceleration >= 0.0 {
            return Err(TrajError::NotNegative {
                field: Field::MinAcceleration,
                value: self.min_acceleration,
            });
        }
        Ok(())
    }
}

/// Rejects non-finite and too large values.
pub(crate) fn check_value(field: Field, value: f64) -> Result<(), TrajError> {
    if !value.is_finite() {
        return Err(TrajError::NonFinite { field, value });
    }
    if value.abs() > MAX_MAGNITUDE {
        return Err(TrajError::TooLarge {
            field,
            value,
            max: MAX_MAGNITUDE,
        });
    }
    Ok(())
}
