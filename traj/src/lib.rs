//! Time-optimal, jerk-limited online trajectory generation for one degree of freedom, in the
//! style of ruckig (Berscheid & Kröger, "Jerk-limited Real-time Trajectory Generation with
//! Arbitrary Target States", RSS 2021). Written from the equations, not from ruckig's code.
//!
//! In tracksim the degree of freedom is the distance along the path: position = distance (m),
//! velocity = vehicle speed (m/s), then acceleration and jerk. The path-following driver uses
//! it to shape speed targets.
//!
//! # Problem
//!
//! The motion is a triple integrator `p''' = j(t)` with piecewise-constant jerk. Given the
//! current state `(p0, v0, a0)`, a target and the [`Limits`]
//!
//! ```text
//! |j| <= j_max,   a_min <= a <= a_max,   v_min <= v <= v_max     (a_min < 0 < a_max, v_min <= 0 < v_max)
//! ```
//!
//! find the trajectory of least duration `T` that reaches
//!
//! * the **position interface** target `(pf, vf, af)` ([`Target::Position`]), or
//! * the **velocity interface** target `(vf, af)`, position free ([`Target::Velocity`]).
//!
//! # Profile structure
//!
//! By Pontryagin's minimum principle the optimal jerk only takes the values `+j_max`, `0`,
//! `-j_max`, with `0` only on a constraint arc (acceleration at a limit, or velocity at a limit
//! with zero acceleration). For the velocity interface the profile is `(+j, 0, -j)` or its
//! mirror (3 phases, [`velocity`]). For the position interface it is the seven-phase
//! "up-down-down-up" profile
//!
//! ```text
//! jerk:   +j | 0 (a = a_max) | -j | 0 (v = v_max, a = 0) | -j | 0 (a = a_min) | +j
//! ```
//!
//! or its mirror image, with any of the constant phases possibly of zero length (limit not
//! reached). Within a phase of duration `t` from `(p, v, a)` with jerk `j`:
//! `a + j t`, `v + a t + j t²/2`, `p + v t + a t²/2 + j t³/6`. For each combination of
//! reached limits the acceleration and velocity balances fix all but one unknown, and the
//! position balance becomes a polynomial of degree at most four in it (see [`position`] for
//! the equations). All real roots are found by derivative isolation with safeguarded Newton
//! iterations ([`roots`]); every root gives a candidate that is checked against the limits
//! and the end state; the shortest valid candidate is the answer. A cruise at the velocity
//! limit is closed form (two velocity changes plus a cruise that absorbs the distance). Only
//! the family that reaches the target first is solved: "up" if the target lies beyond where
//! the velocity-optimal profile ends, "down" if before.
//!
//! # States outside the limits
//!
//! The current state may violate the limits: a velocity beyond a limit, an acceleration beyond
//! its limit, or an acceleration that cannot be removed before the velocity crosses a limit
//! (`a > 0` with `v + a²/(2 j_max) > v_max`, and the mirror; ruckig's
//! `|a| > sqrt(2 j_max (v_max - |v|))`). A brake pre-trajectory ([`brake`], at most two
//! phases) jerks the acceleration towards the braking limit until the state can be released
//! onto the velocity limit with zero acceleration; the profile then starts there (still
//! beyond the limit) and either releases or keeps braking, whichever reaches the target first.
//! Everything up to the moment the velocity is back within the limits is flagged as brake
//! ([`Phase::brake`], [`Trajectory::brake_duration`]). The target must satisfy the limits
//! ([`Input::validate`]).
//!
//! # Sampling
//!
//! [`Trajectory::at_time`] returns `(p, v, a, j)`: the start state before `t = 0`, and from
//! `t = duration` on the exact target extrapolated with zero jerk (constant acceleration, as
//! ruckig does; for the usual `a_f = 0` the target velocity is held).
//!
//! # Guarantees
//!
//! Checked by the seeded random suites in `tests/` (100 000+ cases per `cargo test`, more with
//! `TRAJ_RANDOM_CASES`):
//!
//! * the end state matches the target to 1e-8 in position and velocity and 1e-10 in
//!   acceleration (absolute; [`tolerance`]), so use SI units of moderate magnitude;
//! * outside the brake, the limits are exceeded by no more than 1e-12 (relative to the limit,
//!   or for the velocity to the start velocity if that is larger);
//! * the duration is minimal: re-planning from any state sampled on the trajectory reproduces
//!   the remaining duration and the rest of the trajectory;
//! * no allocation in [`calculate`] and [`Otg::update`]; inputs are validated and every error
//!   names the field and the value ([`TrajError`]).
//!
//! # Example
//!
//! ```
//! use traj::{calculate, Input, Limits, Otg, State, Status};
//!
//! // From standstill to 100 m ahead, stopping there: 10 m/s, 1 m/s² (braking 2 m/s²), 2 m/s³.
//! let limits = Limits::new(10.0, 1.0, 2.0).with_min_acceleration(-2.0);
//! let input = Input::position(State::default(), State::new(100.0, 0.0, 0.0), limits);
//! let trajectory = calculate(&input).unwrap();
//! // Rise to 10 m/s: 10/1 + 1/2 = 10.5 s, fall: 10/2 + 2/2 = 6 s, together 10 (10.5 + 6)/2 =
//! // 82.5 m; the remaining 17.5 m are a 1.75 s cruise: T = 18.25 s.
//! assert!((trajectory.duration() - 18.25).abs() < 1e-12);
//! let (_p, v, a, jerk) = trajectory.at_time(11.0);
//! assert!((v - 10.0).abs() < 1e-12 && a.abs() < 1e-12 && jerk == 0.0); // cruising
//! let last = trajectory.phases().last().unwrap();
//! let (p_end, v_end, _, _) = last.sample(last.duration);
//! assert!((p_end - 100.0).abs() < 1e-8 && v_end.abs() < 1e-8);
//!
//! // The same in an online loop at 100 Hz.
//! let mut otg = Otg::new(0.01).unwrap();
//! let mut input = input;
//! while let (Status::Working, state) = otg.update(&input).unwrap() {
//!     assert!(state.velocity <= 10.0 + 1e-12);
//!     input.current = state;
//! }
//! ```

#![warn(missing_docs)]

pub mod brake;
mod error;
mod input;
mod limits;
mod otg;
mod plan;
pub mod position;
mod profile;
pub mod roots;
pub mod tolerance;
mod trajectory;
pub mod velocity;

pub use error::{Field, TrajError};
pub use input::{Input, State, Target};
pub use limits::{Limits, MAX_MAGNITUDE};
pub use otg::{Otg, Status};
pub use plan::calculate;
pub use trajectory::{Direction, Phase, PositionExtrema, ProfileKind, Trajectory, MAX_PHASES};
