//! The planned trajectory: a list of constant-jerk phases, sampled at any time.

use crate::input::State;
use crate::limits::Limits;
use crate::profile::{above, below, integrate, Segment};

/// Largest number of phases: two brake phases, seven profile phases, and one more when the
/// first profile phase is split where the state re-enters the velocity limits.
pub const MAX_PHASES: usize = 10;

/// Orientation of a profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// Starts with positive jerk ("up-down-down-up" for positions, `+j, 0, -j` for velocities).
    Up,
    /// Starts with negative jerk (the mirror image).
    Down,
}

/// Which limits the main profile reaches (ruckig's `ReachedLimits`, for one DoF).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ProfileKind {
    /// A time-optimal velocity change `±j, 0, ∓j` (the velocity interface, or a position
    /// target that happens to lie on it).
    VelocityChange,
    /// Reaches the velocity limit and cruises there (phase 4); acceleration plateaus may occur.
    Cruise,
    /// Plateaus at both acceleration limits (phases 2 and 6), no cruise.
    BothAccelerations,
    /// Plateau at the first acceleration limit only (phase 2).
    FirstAcceleration,
    /// Plateau at the second acceleration limit only (phase 6).
    SecondAcceleration,
    /// No limit reached: jerk `±j, ∓j, ±j`.
    NoLimit,
}

/// One constant-jerk phase.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Phase {
    /// Time at which the phase starts (s).
    pub start_time: f64,
    /// Duration (s), `> 0`.
    pub duration: f64,
    /// Jerk during the phase (m/s³).
    pub jerk: f64,
    /// State at the start of the phase.
    pub start: State,
    /// `true` for phases of the brake pre-trajectory (which may violate the limits).
    pub brake: bool,
}

impl Phase {
    /// The state and jerk `dt` after the phase start.
    #[inline]
    pub fn sample(&self, dt: f64) -> (f64, f64, f64, f64) {
        let (p, v, a) = integrate(
            self.start.position,
            self.start.velocity,
            self.start.acceleration,
            self.jerk,
            dt,
        );
        (p, v, a, self.jerk)
    }
}

/// Extreme positions reached over `[0, duration]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionExtrema {
    /// Smallest position (m).
    pub min: f64,
    /// Time at which it is reached (s).
    pub time_of_min: f64,
    /// Largest position (m).
    pub max: f64,
    /// Time at which it is reached (s).
    pub time_of_max: f64,
}

/// A time-optimal jerk-limited trajectory from the current state to the target.
///
/// Sampling ([`Trajectory::at_time`]): before `t = 0` it returns the start state (jerk 0);
/// from `t = duration` on it returns the **exact target** state extrapolated with zero jerk,
/// i.e. with constant acceleration `a_f` (ruckig's behaviour): `p_f + v_f τ + a_f τ²/2`,
/// `v_f + a_f τ`, `a_f` with `τ = t - duration`. For the usual targets with `a_f = 0` this
/// holds the target velocity. (Inside the trajectory the state is within the guaranteed
/// tolerances of the target at the end, so the switch is continuous to 1e-8.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trajectory {
    phases: [Phase; MAX_PHASES],
    len: usize,
    brake_len: usize,
    start: State,
    end: State,
    duration: f64,
    kind: ProfileKind,
    direction: Direction,
}

impl Trajectory {
    /// Builds the phase list from the start state and `(segment, is_brake)` pairs; zero-length
    /// phases are dropped, constant phases start at their exact acceleration. `end` is the
    /// exact end state used from `duration` on.
    pub(crate) fn from_phases(
        start: State,
        phases: impl IntoIterator<Item = (Segment, bool)>,
        end: State,
        limits: &Limits,
        kind: ProfileKind,
        direction: Direction,
    ) -> Self {
        let mut out = [Phase::default(); MAX_PHASES];
        let (mut len, mut brake_len) = (0, 0);
        let mut time = 0.0;
        let mut state = start;
        for (seg, brake) in phases {
            let (duration, jerk) = (seg.t, seg.j);
            if duration.is_nan() || duration <= 0.0 || len == MAX_PHASES {
                continue;
            }
            if let Some(hold) = seg.hold {
                state.acceleration = hold;
            }
            out[len] = Phase {
                start_time: time,
                duration,
                jerk,
                start: state,
                brake,
            };
            let (p, v, a) = integrate(
                state.position,
                state.velocity,
                state.acceleration,
                jerk,
                duration,
            );
            state = State::new(p, seg.end_velocity.unwrap_or(v), a);
            time += duration;
            len += 1;
            if brake {
                brake_len = len;
            }
        }
        let mut trajectory = Self {
            phases: out,
            len,
            brake_len,
            start,
            end,
            duration: time,
            kind,
            direction,
        };
        trajectory.mark_recovery(limits);
        trajectory
    }

    /// Extends the brake over the start of the profile while the velocity is still outside its
    /// limits (after a brake the profile starts on the release curve, above `v_max`), splitting
    /// the phase in which the velocity comes back to the limit.
    fn mark_recovery(&mut self, limits: &Limits) {
        while self.brake_len < self.len {
            let k = self.brake_len;
            let ph = self.phases[k];
            let v = ph.start.velocity;
            let bound = if above(v, limits.max_velocity) {
                limits.max_velocity
            } else if below(v, limits.min_velocity) {
                limits.min_velocity
            } else {
                return;
            };
            let (a, j) = (ph.start.acceleration, ph.jerk);
            let entry = crate::roots::quadratic(v - bound, a, 0.5 * j)
                .as_slice()
                .iter()
                .copied()
                .find(|&tau| tau > 0.0 && tau < ph.duration);
            self.phases[k].brake = true;
            self.brake_len = k + 1;
            let Some(tau) = entry else {
                continue;
            };
            if self.len == MAX_PHASES {
                return;
            }
            let (p, v, a, _) = ph.sample(tau);
            self.phases.copy_within(k + 1..self.len, k + 2);
            self.phases[k].duration = tau;
            self.phases[k + 1] = Phase {
                start_time: ph.start_time + tau,
                duration: ph.duration - tau,
                jerk: j,
                start: State::new(p, v, a),
                brake: false,
            };
            self.len += 1;
            return;
        }
    }

    /// Total duration (s), brake included.
    pub fn duration(&self) -> f64 {
        self.duration
    }

    /// Duration of the brake pre-trajectory (s) (zero when the start state was within limits).
    pub fn brake_duration(&self) -> f64 {
        self.phases[..self.brake_len]
            .iter()
            .map(|p| p.duration)
            .sum()
    }

    /// All phases in time order, brake phases first (flagged [`Phase::brake`]).
    pub fn phases(&self) -> &[Phase] {
        &self.phases[..self.len]
    }

    /// The state the trajectory starts from.
    pub fn start(&self) -> State {
        self.start
    }

    /// The state at the end: the target (for the velocity interface with the integrated
    /// position).
    pub fn end(&self) -> State {
        self.end
    }

    /// Which limits the main profile reaches.
    pub fn kind(&self) -> ProfileKind {
        self.kind
    }

    /// Orientation of the main profile.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// `(position, velocity, acceleration, jerk)` at time `t` (see the type docs for `t < 0`
    /// and `t >= duration`).
    #[inline] // sampled every control cycle
    pub fn at_time(&self, t: f64) -> (f64, f64, f64, f64) {
        if t < 0.0 {
            let s = self.start;
            return (s.position, s.velocity, s.acceleration, 0.0);
        }
        if t >= self.duration {
            let s = self.end;
            let (p, v, a) = integrate(
                s.position,
                s.velocity,
                s.acceleration,
                0.0,
                t - self.duration,
            );
            return (p, v, a, 0.0);
        }
        // Last phase starting at or before t (there is one: t < duration implies len > 0).
        let phase = self.phases[..self.len]
            .iter()
            .rev()
            .find(|p| p.start_time <= t)
            .unwrap_or(&self.phases[0]);
        phase.sample(t - phase.start_time)
    }

    /// The state at time `t` (as [`Trajectory::at_time`], without the jerk).
    pub fn state_at(&self, t: f64) -> State {
        let (p, v, a, _) = self.at_time(t);
        State::new(p, v, a)
    }

    /// The smallest and largest position over `[0, duration]`, from the phase ends and the
    /// zero crossings of the velocity inside phases (`v + a τ + j τ²/2 = 0`).
    pub fn position_extrema(&self) -> PositionExtrema {
        let mut ext = PositionExtrema {
            min: self.start.position,
            time_of_min: 0.0,
            max: self.start.position,
            time_of_max: 0.0,
        };
        let mut visit = |p: f64, t: f64| {
            if p < ext.min {
                ext.min = p;
                ext.time_of_min = t;
            }
            if p > ext.max {
                ext.max = p;
                ext.time_of_max = t;
            }
        };
        for phase in self.phases() {
            let (v, a, j) = (phase.start.velocity, phase.start.acceleration, phase.jerk);
            for &tau in crate::roots::quadratic(v, a, 0.5 * j).as_slice() {
                if tau > 0.0 && tau < phase.duration {
                    visit(phase.sample(tau).0, phase.start_time + tau);
                }
            }
            visit(
                phase.sample(phase.duration).0,
                phase.start_time + phase.duration,
            );
        }
        visit(self.end.position, self.duration);
        ext
    }
}
