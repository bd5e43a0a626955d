//! Driver models for tracksim.
//!
//! A driver sees what a driver in the hatch sees ([`Observation`]: time, pose, speed, yaw rate and a
//! preview of the course ahead through [`PathPreview`]) and acts only through the three controls a
//! Bradley driver has ([`Controls`]: throttle, service brake and the steering yoke). A driver knows
//! nothing of gears, strokes or engine maps; the plant knows nothing of drivers beyond the
//! [`Driver`] trait.
//!
//! Conventions: SI units (m, s, rad); the ground frame is east-north-up with heading measured
//! counter-clockwise from east; a positive yoke (or lateral offset, or curvature) means left.
#![warn(missing_docs)]

pub mod follower;
pub mod interactive;
pub mod logistic;
pub mod observation;
pub mod path;
pub mod pid;
pub mod replay;
pub mod scripted;

pub use follower::{FollowerParams, PathFollower};
pub use interactive::{InteractiveDriver, InteractiveParams, KeySteps, RampRates};
pub use observation::{Controls, Observation, Pose};
pub use path::{PathPoint, PathPreview, ProjectedPath, Projection};
pub use pid::{Pid, PidGains, TuningRule};
pub use replay::{Replay, ReplayError, ReplayTable, REPLAY_COLUMNS};
pub use scripted::{ManeuverPlan, Phase, ScriptedManeuver};

/// A driver model: turns an observation into controls once per driver update.
///
/// Implementations keep their own state (integrators, filters, the planned speed profile);
/// [`Driver::reset`] returns them to the state they had when built.
pub trait Driver: Send {
    /// A short name for tables and recordings, e.g. `"pid-path-follower"`.
    fn name(&self) -> &str;

    /// Returns the driver to its initial state, ready for a new run.
    fn reset(&mut self);

    /// The controls for the next `dt_s` seconds, given what the driver sees now.
    fn act(&mut self, obs: &Observation<'_>, dt_s: f64) -> Controls;

    /// Signals the driver wants recorded, as `(name, value)` pairs: target speed, errors,
    /// look-ahead point. The default records nothing.
    fn telemetry(&self) -> DriverTelemetry {
        DriverTelemetry::default()
    }
}

/// What a driver reports about its own intent each update, for the recording.
///
/// Fields a driver does not have stay NaN, so a plot shows a gap instead of a false zero.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriverTelemetry {
    /// Speed the driver is aiming for now, m/s.
    pub target_speed_mps: f64,
    /// Signed lateral offset from the path, m (positive: vehicle left of the path).
    pub cross_track_m: f64,
    /// Heading error, rad (vehicle heading minus path heading, wrapped to (-pi, pi]).
    pub heading_error_rad: f64,
    /// Look-ahead point the lateral controller aims at, ground frame east, m.
    pub lookahead_x_m: f64,
    /// Look-ahead point the lateral controller aims at, ground frame north, m.
    pub lookahead_y_m: f64,
    /// Station of the vehicle along the path, m.
    pub station_m: f64,
}

impl Default for DriverTelemetry {
    fn default() -> Self {
        Self {
            target_speed_mps: f64::NAN,
            cross_track_m: f64::NAN,
            heading_error_rad: f64::NAN,
            lookahead_x_m: f64::NAN,
            lookahead_y_m: f64::NAN,
            station_m: f64::NAN,
        }
    }
}
