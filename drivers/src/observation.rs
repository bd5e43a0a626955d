//! What the driver sees and what the driver does.

use crate::path::PathPreview;

/// Planar pose of the hull: position of the centre of gravity and heading.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// East, m.
    pub x_m: f64,
    /// North, m.
    pub y_m: f64,
    /// Heading of the hull's forward axis, rad, counter-clockwise from east.
    pub heading_rad: f64,
}

/// Everything a driver in the hatch knows at one instant.
#[derive(Clone, Copy)]
pub struct Observation<'a> {
    /// Simulated time since the start of the run, s.
    pub time_s: f64,
    /// Hull pose.
    pub pose: Pose,
    /// Forward speed of the hull along its own axis, m/s (negative when reversing).
    pub speed_mps: f64,
    /// Yaw rate, rad/s, positive counter-clockwise (turning left).
    pub yaw_rate_rps: f64,
    /// Longitudinal acceleration along the hull axis, m/s^2 (what the driver feels).
    pub accel_mps2: f64,
    /// The course ahead, when there is one (a scripted maneuver needs none).
    pub path: Option<&'a dyn PathPreview>,
}

/// The driver's three controls.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Controls {
    /// Accelerator pedal, 0 (released) to 1 (floored). Sets the engine command schedule.
    pub throttle: f64,
    /// Service brake pedal, 0 (released) to 1 (full braking torque).
    pub brake: f64,
    /// Steering yoke, -1 (full right) to +1 (full left).
    pub steer: f64,
}

impl Controls {
    /// Controls from one longitudinal command `u` in [-1, 1] (throttle when positive, brake when
    /// negative, as a driver moves one foot between the pedals) and a yoke position.
    pub fn from_longitudinal(u: f64, steer: f64) -> Self {
        Self {
            throttle: u.max(0.0),
            brake: (-u).max(0.0),
            steer,
        }
    }

    /// The controls with every value clamped to its physical range, NaN mapped to zero.
    #[inline]
    pub fn clamped(self) -> Self {
        // inlined: the simulation step clamps its controls twice per step
        #[inline]
        fn c(v: f64, lo: f64, hi: f64) -> f64 {
            if v.is_nan() {
                0.0
            } else {
                v.clamp(lo, hi)
            }
        }
        Self {
            throttle: c(self.throttle, 0.0, 1.0),
            brake: c(self.brake, 0.0, 1.0),
            steer: c(self.steer, -1.0, 1.0),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamping_maps_out_of_range_and_nan() {
        let c = Controls {
            throttle: 1.5,
            brake: f64::NAN,
            steer: -3.0,
        }
        .clamped();
        assert_eq!(c.throttle, 1.0);
        assert_eq!(c.brake, 0.0);
        assert_eq!(c.steer, -1.0);
    }
}
