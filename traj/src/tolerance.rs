//! Numerical tolerances of the solver, all absolute (SI units), with the reason for each value.
//!
//! The public guarantees (checked by the random test suites) are: the end state matches the
//! target to [`POSITION`] and [`VELOCITY`] in position and velocity and to [`ACCELERATION`] in
//! acceleration; outside the brake pre-trajectory, limits are exceeded by at most [`LIMIT`]
//! relative to the limit (with an absolute floor of the same size near zero), and for the
//! velocity relative to the larger of the limit and the start velocity (after a brake from far
//! outside the limits the rounding scales with the velocities integrated).

/// Guaranteed end-position accuracy (m) (ruckig's figure). A candidate profile whose integrated
/// end position misses the target by more is rejected.
pub const POSITION: f64 = 1e-8;

/// Guaranteed end-velocity accuracy (m/s) (ruckig's figure).
pub const VELOCITY: f64 = 1e-8;

/// Guaranteed end-acceleration accuracy (m/s²) (ruckig's figure). The acceleration is
/// piecewise linear with slopes ±j, so its end error is j times the error of the phase
/// durations.
pub const ACCELERATION: f64 = 1e-10;

/// Relative amount by which the kinematic limits may be exceeded: a few hundred ulps, the
/// rounding of the closed-form phase durations. The random suites check 1e-12.
pub const LIMIT: f64 = 1e-13;

/// Phase durations computed as slightly negative, down to `-DURATION * max(1 s, T)` with `T`
/// the summed phase durations of the candidate, are rounding noise of a phase that vanishes at
/// a case boundary and are clamped to zero. The rounding of a duration computed from
/// accelerations and velocities grows with `|v|/|a|` and with `T`; 1e-11 s per second covers
/// it with margin. Clamping moves the end state a little, and every clamped candidate is
/// checked against the end-state tolerances afterwards, so this value only decides which
/// candidates are considered, never whether a result meets the guarantees.
pub const DURATION: f64 = 1e-11;

/// The clamping allowance of [`DURATION`] for phases summing to `total` seconds.
pub fn duration_slack(total: f64) -> f64 {
    DURATION * total.max(1.0)
}

/// Position mismatch (m) below which the velocity-optimal profile is accepted as the answer of
/// the position interface (the target lies on it): a tenth of [`POSITION`].
pub const POSITION_ON_VELOCITY_PROFILE: f64 = 1e-9;

/// Relative interval widening for root searches, so that a root sitting exactly on the boundary
/// of its case (a vanishing phase) is not lost to rounding. Candidates found in the widened part
/// are clamped and then validated like all others.
pub const ROOT_INTERVAL: f64 = 1e-9;

/// Relative allowance for the jerk condition of a target (`v ± a²/(2j)` against the velocity
/// limits): a target computed to lie exactly on that boundary is off by a few ulps. Ten times
/// below [`LIMIT`], so a target accepted this way never forces the profile beyond the limits.
pub const TARGET: f64 = 1e-14;
