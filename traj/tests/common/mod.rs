//! Shared helpers of the random test suites: seeded input generators (ruckig's test strategy:
//! normal positions, uniform limits and states) and independent checks of a trajectory.
#![allow(dead_code)]

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use traj::{calculate, Input, Limits, State, Target, Trajectory};

/// Relative (and, near zero, absolute) amount by which a limit may be exceeded outside the
/// brake: ruckig's figure; the solver itself works to 1e-13 (`traj::tolerance::LIMIT`).
pub const LIMIT_TOL: f64 = 1e-12;

/// End-state tolerances (ruckig's figures, the crate's public guarantee).
pub const POSITION_TOL: f64 = 1e-8;
/// See [`POSITION_TOL`].
pub const VELOCITY_TOL: f64 = 1e-8;
/// See [`POSITION_TOL`].
pub const ACCELERATION_TOL: f64 = 1e-10;

/// Re-planning from a state on the trajectory must reproduce the remaining duration to this
/// relative accuracy (plus the same absolute amount). The remaining duration is a continuous
/// function of the state; the durations of the candidate profiles are accurate to ~1e-12
/// except next to a double root of the case polynomial, where a root is only determined to
/// ~sqrt(eps) = 1.5e-8 relative. 1e-7 leaves margin for that.
pub const DURATION_TOL: f64 = 1e-7;

/// Number of random cases: `TRAJ_RANDOM_CASES` if set, else `default`.
pub fn cases(default: usize) -> usize {
    std::env::var("TRAJ_RANDOM_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// `seed` shifted by `TRAJ_RANDOM_SEED` (default 0), to run other case sets on demand.
pub fn seed(seed: u64) -> u64 {
    let shift: u64 = std::env::var("TRAJ_RANDOM_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    seed.wrapping_add(shift.wrapping_mul(1000))
}

/// Seeded random generator of inputs.
pub struct Gen {
    rng: ChaCha8Rng,
}

impl Gen {
    /// A generator with a fixed seed.
    pub fn new(seed: u64) -> Self {
        Self {
            rng: ChaCha8Rng::seed_from_u64(seed),
        }
    }

    /// Uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        if hi > lo {
            self.rng.random_range(lo..hi)
        } else {
            lo
        }
    }

    /// `true` with probability `p`.
    pub fn chance(&mut self, p: f64) -> bool {
        self.rng.random_bool(p)
    }

    /// Normal by the Box-Muller transform.
    pub fn normal(&mut self, mean: f64, sd: f64) -> f64 {
        let u1: f64 = 1.0 - self.rng.random::<f64>(); // (0, 1]
        let u2: f64 = self.rng.random();
        mean + sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }

    /// Random limits: uniform magnitudes, directional minima half of the time.
    pub fn limits(&mut self, scale: f64) -> Limits {
        let vmax = self.uniform(0.1, 10.0) * scale;
        let amax = self.uniform(0.1, 10.0);
        let jmax = self.uniform(0.1, 10.0);
        let mut lim = Limits::new(vmax, amax, jmax);
        if self.chance(0.5) {
            lim.min_velocity = -self.uniform(0.1, 10.0) * scale;
        }
        if self.chance(0.5) {
            lim.min_acceleration = -self.uniform(0.1, 10.0);
        }
        lim
    }

    /// A value in `[lo, hi]`, hitting either end (or zero, when inside) now and then.
    fn with_edges(&mut self, lo: f64, hi: f64) -> f64 {
        let r: f64 = self.rng.random();
        if r < 0.08 {
            lo
        } else if r < 0.16 {
            hi
        } else if r < 0.24 && lo <= 0.0 && hi >= 0.0 {
            0.0
        } else {
            self.uniform(lo, hi)
        }
    }

    /// A state inside the safe set (no brake needed): `a` within its limits and
    /// `v_min + a²/(2j) [a<0] <= v <= v_max - a²/(2j) [a>0]`.
    pub fn inside_state(&mut self, lim: &Limits, position_sd: f64) -> State {
        self.state_in(lim, position_sd, false)
    }

    /// A valid target state: `v_min + a²/(2j) <= v <= v_max - a²/(2j)`.
    pub fn target_state(&mut self, lim: &Limits, position_sd: f64) -> State {
        self.state_in(lim, position_sd, true)
    }

    fn state_in(&mut self, lim: &Limits, position_sd: f64, both_sides: bool) -> State {
        loop {
            let a = self.with_edges(lim.min_acceleration, lim.max_acceleration);
            let swing = a * a / (2.0 * lim.max_jerk);
            let (mut lo, mut hi) = (lim.min_velocity, lim.max_velocity);
            if a > 0.0 || both_sides {
                hi -= swing;
            }
            if a < 0.0 || both_sides {
                lo += swing;
            }
            if lo > hi {
                continue;
            }
            let v = self.with_edges(lo, hi);
            let p = self.normal(0.0, position_sd);
            return State::new(p, v, a);
        }
    }

    /// A state outside the safe set (a brake is needed).
    pub fn outside_state(&mut self, lim: &Limits, position_sd: f64) -> State {
        let span = lim.max_velocity - lim.min_velocity;
        loop {
            let v = self.uniform(lim.min_velocity - span, lim.max_velocity + span);
            let a = self.uniform(2.0 * lim.min_acceleration, 2.0 * lim.max_acceleration);
            let s = State::new(self.normal(0.0, position_sd), v, a);
            if !inside(&s, lim) {
                return s;
            }
        }
    }
}

/// How the current state of a random case is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Inside the limits (no brake).
    Inside,
    /// Outside the limits (brake pre-trajectory first).
    Outside,
    /// Everything on a coarse grid (ruckig's `random-discrete`): many exact coincidences such
    /// as `a0 = a_max`, `v0 = vf` or a zero distance, where phases vanish exactly.
    Discrete,
}

impl Gen {
    /// A value on the grid `step * k` within `[lo, hi]` (`lo` itself if the grid misses).
    pub fn grid(&mut self, lo: f64, hi: f64, step: f64) -> f64 {
        let k_lo = (lo / step).ceil() as i64;
        let k_hi = (hi / step).floor() as i64;
        if k_hi < k_lo {
            return lo;
        }
        self.rng.random_range(k_lo..=k_hi) as f64 * step
    }

    /// Limits on a grid of 0.5.
    pub fn grid_limits(&mut self) -> Limits {
        let mut lim = Limits::new(
            self.grid(0.5, 5.0, 0.5),
            self.grid(0.5, 5.0, 0.5),
            self.grid(0.5, 5.0, 0.5),
        );
        if self.chance(0.5) {
            // Not 0: with min_velocity = 0 targets behind are unreachable (tested separately).
            lim.min_velocity = -self.grid(0.5, 5.0, 0.5);
        }
        if self.chance(0.5) {
            lim.min_acceleration = -self.grid(0.5, 5.0, 0.5);
        }
        lim
    }

    /// A state on a grid of 0.5 that is inside (`target = false`) or a valid target.
    pub fn grid_state(&mut self, lim: &Limits, target: bool) -> State {
        loop {
            let a = self.grid(lim.min_acceleration, lim.max_acceleration, 0.5);
            let v = self.grid(lim.min_velocity, lim.max_velocity, 0.5);
            let s = State::new(self.grid(-5.0, 5.0, 0.5), v, a);
            let swing = a * a / (2.0 * lim.max_jerk);
            let ok = if target {
                v - swing >= lim.min_velocity && v + swing <= lim.max_velocity
            } else {
                inside(&s, lim)
            };
            if ok {
                return s;
            }
        }
    }

    /// A random position-interface input of the given mode.
    pub fn position_input(&mut self, mode: Mode, scale: f64, position_sd: f64) -> Input {
        let (lim, current, target) = self.states(mode, scale, position_sd);
        Input::position(current, target, lim)
    }

    /// A random velocity-interface input of the given mode.
    pub fn velocity_input(&mut self, mode: Mode, scale: f64, position_sd: f64) -> Input {
        let (lim, current, target) = self.states(mode, scale, position_sd);
        Input::velocity(current, target.velocity, target.acceleration, lim)
    }

    fn states(&mut self, mode: Mode, scale: f64, position_sd: f64) -> (Limits, State, State) {
        match mode {
            Mode::Discrete => {
                let lim = self.grid_limits();
                let current = self.grid_state(&lim, false);
                let target = self.grid_state(&lim, true);
                (lim, current, target)
            }
            Mode::Inside | Mode::Outside => {
                let lim = self.limits(scale);
                let current = if mode == Mode::Inside {
                    self.inside_state(&lim, position_sd)
                } else {
                    self.outside_state(&lim, position_sd)
                };
                let target = self.target_state(&lim, position_sd);
                (lim, current, target)
            }
        }
    }
}

/// Checks the brake: present exactly for states outside the limits, and ending inside them.
pub fn check_brake(input: &Input, traj: &Trajectory) -> Result<(), String> {
    let braked = traj.brake_duration() > 0.0;
    // Braked states must be outside; states that are not braked must be inside up to the limit
    // tolerance (a generated boundary state may be outside by an ulp).
    if (braked && inside(&input.current, &input.limits))
        || (!braked && !inside_tolerant(&input.current, &input.limits))
    {
        return Err(format!(
            "brake {braked} for current state {:?}",
            input.current
        ));
    }
    if braked {
        let s = traj.state_at(traj.brake_duration());
        if !inside_tolerant(&s, &input.limits) {
            return Err(format!("brake ends outside the limits at {s:?}"));
        }
    }
    Ok(())
}

/// [`inside`] with the limit tolerance.
pub fn inside_tolerant(s: &State, lim: &Limits) -> bool {
    let (v, a, j) = (s.velocity, s.acceleration, lim.max_jerk);
    let up = if a > 0.0 { v + a * a / (2.0 * j) } else { v };
    let down = if a < 0.0 { v - a * a / (2.0 * j) } else { v };
    !exceeds(a, lim.max_acceleration)
        && !under(a, lim.min_acceleration)
        && !exceeds(up, lim.max_velocity)
        && !under(down, lim.min_velocity)
}

/// Independent membership test of the forward safe set.
pub fn inside(s: &State, lim: &Limits) -> bool {
    let (v, a, j) = (s.velocity, s.acceleration, lim.max_jerk);
    a <= lim.max_acceleration
        && a >= lim.min_acceleration
        && v <= lim.max_velocity
        && v >= lim.min_velocity
        && (a <= 0.0 || v + a * a / (2.0 * j) <= lim.max_velocity)
        && (a >= 0.0 || v - a * a / (2.0 * j) >= lim.min_velocity)
}

fn exceeds(value: f64, limit: f64) -> bool {
    value > limit + LIMIT_TOL * limit.abs().max(1.0)
}

fn under(value: f64, limit: f64) -> bool {
    value < limit - LIMIT_TOL * limit.abs().max(1.0)
}

/// [`exceeds`] with the tolerance relative to `scale` as well: after a brake from far outside
/// the limits, rounding scales with the start velocity (the crate documents this).
fn exceeds_scaled(value: f64, limit: f64, scale: f64) -> bool {
    value > limit + LIMIT_TOL * limit.abs().max(scale).max(1.0)
}

/// `(p, v, a)` after `t` with constant jerk `j` (independent of the crate's integrator).
pub fn step(s: State, j: f64, t: f64) -> State {
    State::new(
        s.position + s.velocity * t + s.acceleration * t * t / 2.0 + j * t * t * t / 6.0,
        s.velocity + s.acceleration * t + j * t * t / 2.0,
        s.acceleration + j * t,
    )
}

/// The end state obtained by integrating the last phase from its stored start state (not the
/// snapped `Trajectory::end`); the stored phase starts are checked for continuity separately.
pub fn integrated_end(traj: &Trajectory) -> State {
    match traj.phases().last() {
        Some(ph) => step(ph.start, ph.jerk, ph.duration),
        None => traj.start(),
    }
}

fn check_state_limits(s: &State, lim: &Limits, v_scale: f64, what: &str) -> Result<(), String> {
    if exceeds_scaled(s.velocity, lim.max_velocity, v_scale)
        || exceeds_scaled(-s.velocity, -lim.min_velocity, v_scale)
    {
        return Err(format!("{what}: velocity {} outside limits", s.velocity));
    }
    if exceeds(s.acceleration, lim.max_acceleration) || under(s.acceleration, lim.min_acceleration)
    {
        return Err(format!(
            "{what}: acceleration {} outside limits",
            s.acceleration
        ));
    }
    Ok(())
}

/// Structural and limit checks of a trajectory: finite, durations > 0, |jerk| <= j_max, phase
/// states continuous, and (after the brake) velocity and acceleration within limits at every
/// phase boundary, at velocity extrema inside phases and at `samples` random times. The
/// velocity tolerance is [`LIMIT_TOL`] relative to the larger of the limit and the start
/// velocity (the same as the limit for starts within the limits).
pub fn check_structure(
    traj: &Trajectory,
    lim: &Limits,
    gen: &mut Gen,
    samples: usize,
) -> Result<(), String> {
    let d = traj.duration();
    if !d.is_finite() || d < 0.0 {
        return Err(format!("bad duration {d}"));
    }
    let mut s = traj.start();
    let v_scale = s.velocity.abs();
    let mut time = 0.0;
    for (k, ph) in traj.phases().iter().enumerate() {
        let st = ph.start;
        if ![
            st.position,
            st.velocity,
            st.acceleration,
            ph.jerk,
            ph.duration,
        ]
        .iter()
        .all(|x| x.is_finite())
        {
            return Err(format!("phase {k} not finite: {ph:?}"));
        }
        if ph.duration <= 0.0 || ph.jerk.abs() > lim.max_jerk {
            return Err(format!("phase {k} bad duration or jerk: {ph:?}"));
        }
        let cont = (st.position - s.position).abs() <= 1e-9 * (1.0 + s.position.abs())
            && (st.velocity - s.velocity).abs() <= 1e-9 * (1.0 + s.velocity.abs())
            && (st.acceleration - s.acceleration).abs() <= 1e-9 * (1.0 + s.acceleration.abs());
        if !cont || (ph.start_time - time).abs() > 1e-9 * (1.0 + time) {
            return Err(format!(
                "phase {k} discontinuous: {ph:?} vs {s:?} at {time}"
            ));
        }
        let end = step(st, ph.jerk, ph.duration);
        if !ph.brake {
            check_state_limits(&st, lim, v_scale, &format!("phase {k} start"))?;
            check_state_limits(&end, lim, v_scale, &format!("phase {k} end"))?;
            if ph.jerk != 0.0 {
                let tz = -st.acceleration / ph.jerk;
                if tz > 0.0 && tz < ph.duration {
                    let ext = step(st, ph.jerk, tz);
                    check_state_limits(&ext, lim, v_scale, &format!("phase {k} extremum"))?;
                }
            }
        }
        s = end;
        time += ph.duration;
    }
    let brake = traj.brake_duration();
    for _ in 0..samples {
        let t = gen.uniform(brake, d.max(brake));
        let (p, v, a, j) = traj.at_time(t);
        if ![p, v, a, j].iter().all(|x| x.is_finite()) {
            return Err(format!("non-finite sample at {t}"));
        }
        check_state_limits(
            &State::new(p, v, a),
            lim,
            v_scale,
            &format!("sample at {t}"),
        )?;
    }
    Ok(())
}

/// The integrated end state matches the target.
pub fn check_end(traj: &Trajectory, target: &Target) -> Result<(), String> {
    let e = integrated_end(traj);
    let (vf, af) = (target.velocity(), target.acceleration());
    let ok_p = match target {
        Target::Position(s) => (e.position - s.position).abs() <= POSITION_TOL,
        Target::Velocity { .. } => true,
    };
    if !ok_p
        || (e.velocity - vf).abs() > VELOCITY_TOL
        || (e.acceleration - af).abs() > ACCELERATION_TOL
    {
        return Err(format!("end state {e:?} misses target {target:?}"));
    }
    Ok(())
}

/// Re-plans from the state at a random time (the brake included: re-planning mid-brake
/// continues the same brake) and compares the duration and the remainder.
pub fn check_replan(input: &Input, traj: &Trajectory, gen: &mut Gen) -> Result<f64, String> {
    let d = traj.duration();
    let t = gen.uniform(0.0, d);
    let mut again = *input;
    again.current = traj.state_at(t);
    let second = calculate(&again).map_err(|e| format!("re-plan at t = {t} failed: {e}"))?;
    let rest = d - t;
    let err = (second.duration() - rest).abs();
    if err > DURATION_TOL * (1.0 + rest) {
        return Err(format!(
            "re-plan at t = {t} from {:?}: duration {} but {} remained (kinds {:?} -> {:?})",
            again.current,
            second.duration(),
            rest,
            traj.kind(),
            second.kind()
        ));
    }
    for k in 1..=4 {
        let s = second.duration() * k as f64 / 4.0;
        let a = second.state_at(s);
        let b = traj.state_at(t + s);
        let scale = 1.0 + rest;
        let dp = (a.position - b.position).abs();
        let dv = (a.velocity - b.velocity).abs();
        if dp > 1e-6 * scale * scale || dv > 1e-6 * scale {
            return Err(format!(
                "re-plan at t = {t}: remainder differs at +{s}: {a:?} vs {b:?}"
            ));
        }
    }
    Ok(err)
}

/// Prints a random suite's summary (`what`: interface, mode and seed) and fails the test with
/// the first failures if there are any.
/// Every property check of one case: brake pre-trajectory, phase structure and limits, final
/// state, and re-planning from an intermediate state. Returns the re-planning mismatch.
pub fn check_case(input: &Input, traj: &Trajectory, gen: &mut Gen) -> Result<f64, String> {
    check_brake(input, traj)?;
    check_structure(traj, &input.limits, gen, 4)?;
    check_end(traj, &input.target)?;
    check_replan(input, traj, gen)
}

pub fn assert_no_failures(what: &str, n: usize, worst_replan: f64, failures: &[String]) {
    eprintln!(
        "{what}: {n} cases, worst re-plan duration error {worst_replan:e}, {} failures",
        failures.len()
    );
    assert!(
        failures.is_empty(),
        "{} of {n} failed, first ones:\n{}",
        failures.len(),
        failures
            .iter()
            .take(8)
            .cloned()
            .collect::<Vec<_>>()
            .join("\n")
    );
}
