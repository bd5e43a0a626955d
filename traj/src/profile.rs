//! Constant-jerk kinematics and the validation of candidate seven-phase profiles.
//!
//! Within a phase of constant jerk `j` starting from `(p, v, a)`:
//!
//! ```text
//! a(t) = a + j t
//! v(t) = v + a t + j t²/2
//! p(t) = p + v t + a t²/2 + j t³/6
//! ```

use crate::tolerance;

/// One phase of a profile: duration, jerk, and exact values that rounding noise must not
/// blur: the acceleration a constant phase holds (see [`Problem::uddu_holds`]) and the velocity
/// a brake phase ends at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment {
    /// Duration (s).
    pub t: f64,
    /// Jerk (m/s³).
    pub j: f64,
    /// Exact acceleration of a constant phase, if known.
    pub hold: Option<f64>,
    /// Exact velocity at the end of the phase, if known.
    pub end_velocity: Option<f64>,
}

impl Segment {
    /// An unused phase.
    pub const EMPTY: Segment = Segment::ramp(0.0, 0.0);

    /// A phase of duration `t` and jerk `j`.
    pub const fn ramp(t: f64, j: f64) -> Self {
        Self {
            t,
            j,
            hold: None,
            end_velocity: None,
        }
    }

    /// A constant phase of duration `t` at the exact acceleration `a`.
    pub const fn hold(t: f64, a: f64) -> Self {
        Self {
            t,
            j: 0.0,
            hold: Some(a),
            end_velocity: None,
        }
    }
}

/// Integrates a constant-jerk phase of duration `t` from `(p, v, a)`.
#[inline]
pub fn integrate(p: f64, v: f64, a: f64, j: f64, t: f64) -> (f64, f64, f64) {
    (
        p + t * (v + t * (0.5 * a + t * (j / 6.0))),
        v + t * (a + t * (0.5 * j)),
        a + t * j,
    )
}

/// The extreme velocities of a constant-jerk phase over `(0, t]`: the end value and the
/// interior extremum, but not the start value.
#[inline]
pub fn velocity_range_after_start(v: f64, a: f64, j: f64, t: f64) -> (f64, f64) {
    let v_end = v + t * (a + t * (0.5 * j));
    let (mut lo, mut hi) = (v_end, v_end);
    if j != 0.0 {
        let t_zero = -a / j;
        if t_zero > 0.0 && t_zero < t {
            let v_zero = v - a * a / (2.0 * j);
            lo = lo.min(v_zero);
            hi = hi.max(v_zero);
        }
    }
    (lo, hi)
}

/// `true` if `value` exceeds the upper `limit` by more than the relative tolerance
/// [`tolerance::LIMIT`] (with an absolute floor of the same size near zero).
#[inline]
pub fn above(value: f64, limit: f64) -> bool {
    value > limit + tolerance::LIMIT * limit.abs().max(1.0)
}

/// `true` if `value` falls below the lower `limit` by more than the relative tolerance.
#[inline]
pub fn below(value: f64, limit: f64) -> bool {
    value < limit - tolerance::LIMIT * limit.abs().max(1.0)
}

/// The velocity-limit check of a profile whose start may lie outside the velocity limits.
///
/// After a brake the profile starts above `v_max` (on the release curve) or below `v_min`, and
/// its first phases bring the velocity back. Until the velocity first reaches the limit it must
/// not move away from it (never beyond the value at the start of each phase); from then on it
/// must stay within `[v_min, v_max]`. The start value itself is never checked: it is the given
/// state, or the end of the previous phase, already checked.
///
/// The tolerance is [`tolerance::LIMIT`] relative to the largest velocity magnitude of the
/// problem (limits and start): rounding scales with the velocities integrated, and after a
/// long brake the start may lie far beyond the limits.
#[derive(Debug, Clone, Copy)]
pub struct Recovery {
    vmax: f64,
    vmin: f64,
    slack: f64,
    /// `+1` while above `v_max`, `-1` while below `v_min`, `0` once within the limits.
    outside: f64,
}

impl Recovery {
    /// The check for a profile starting at velocity `v0`.
    pub fn new(v0: f64, vmax: f64, vmin: f64) -> Self {
        let slack = tolerance::LIMIT * v0.abs().max(vmax.abs()).max(vmin.abs()).max(1.0);
        let outside = if v0 > vmax + slack {
            1.0
        } else if v0 < vmin - slack {
            -1.0
        } else {
            0.0
        };
        Self {
            vmax,
            vmin,
            slack,
            outside,
        }
    }

    /// Checks one phase from `(v, a)` with jerk `j` for `t`, and tracks the re-entry.
    pub fn phase_ok(&mut self, v: f64, a: f64, j: f64, t: f64) -> bool {
        if self.outside == 0.0 {
            let (lo, hi) = velocity_range_after_start(v, a, j, t);
            return hi <= self.vmax + self.slack && lo >= self.vmin - self.slack;
        }
        // Work in the orientation where the violated limit is an upper one.
        let s = self.outside;
        let bound = if s > 0.0 { self.vmax } else { -self.vmin };
        let (vs, as_, js) = (s * v, s * a, s * j);
        let entry = crate::roots::quadratic(vs - bound, as_, 0.5 * js)
            .as_slice()
            .iter()
            .copied()
            .find(|&tau| tau > 0.0 && tau <= t);
        let approach = entry.unwrap_or(t);
        let (_, hi) = velocity_range_after_start(vs, as_, js, approach);
        if hi > vs + self.slack {
            return false; // moving away from the limit before coming back
        }
        let Some(tau) = entry else {
            return true;
        };
        self.outside = 0.0;
        let (_, v_in, a_in) = integrate(0.0, v, a, j, tau);
        self.phase_ok(v_in, a_in, j, t - tau)
    }
}

/// One 1-DoF position problem in "up" orientation: from `(0, v0, a0)` to `(dp, vf, af)`.
///
/// The opposite ("down") orientation is solved as the mirrored problem
/// ([`Problem::mirrored`]): states negated, upper and lower limits swapped and negated.
#[derive(Debug, Clone, Copy)]
pub struct Problem {
    /// Start velocity.
    pub v0: f64,
    /// Start acceleration.
    pub a0: f64,
    /// Target velocity.
    pub vf: f64,
    /// Target acceleration.
    pub af: f64,
    /// Target position relative to the start.
    pub dp: f64,
    /// Upper velocity limit.
    pub vmax: f64,
    /// Lower velocity limit.
    pub vmin: f64,
    /// Upper acceleration limit.
    pub amax: f64,
    /// Lower acceleration limit.
    pub amin: f64,
    /// Jerk limit.
    pub j: f64,
}

impl Problem {
    /// The same problem seen with the position axis reversed.
    pub fn mirrored(&self) -> Self {
        Self {
            v0: -self.v0,
            a0: -self.a0,
            vf: -self.vf,
            af: -self.af,
            dp: -self.dp,
            vmax: -self.vmin,
            vmin: -self.vmax,
            amax: -self.amin,
            amin: -self.amax,
            j: self.j,
        }
    }

    /// Jerks of the seven phases of the up-down-down-up profile in this orientation.
    pub fn uddu_jerks(&self) -> [f64; 7] {
        let j = self.j;
        [j, 0.0, -j, 0.0, -j, 0.0, j]
    }

    /// The exact accelerations of the constant phases 2, 4 and 6 (`a_max`, `0`, `a_min`).
    ///
    /// Integration leaves rounding noise of order `1e-16 a_max` in the acceleration at the start
    /// of a constant phase; over a long cruise that noise would integrate into a velocity drift
    /// beyond the limit. So constant phases start from their exact acceleration instead
    /// (a jump of rounding size, checked to be below [`tolerance::ACCELERATION`]).
    pub fn uddu_holds(&self) -> [Option<f64>; 7] {
        [
            None,
            Some(self.amax),
            None,
            Some(0.0),
            None,
            Some(self.amin),
            None,
        ]
    }

    /// End state of the UDDU profile with durations `t`, constant phases snapped to their
    /// exact accelerations (no checks; negative durations are integrated as given).
    pub fn end_state(&self, t: &[f64; 7]) -> (f64, f64, f64) {
        let (mut p, mut v, mut a) = (0.0, self.v0, self.a0);
        for ((&ti, &ji), &hold) in t.iter().zip(&self.uddu_jerks()).zip(&self.uddu_holds()) {
            if ti != 0.0 {
                a = hold.unwrap_or(a);
                (p, v, a) = integrate(p, v, a, ji, ti);
            }
        }
        (p, v, a)
    }

    /// Validates a candidate seven-phase UDDU profile with durations `t`.
    ///
    /// Durations down to `-tolerance::duration_slack(..)` are clamped to zero. The profile must keep the
    /// acceleration and the velocity within the limits (velocity extrema inside phases
    /// included) and end at the target within the guaranteed tolerances. Returns the clamped
    /// durations and the total duration.
    pub fn check(&self, mut t: [f64; 7]) -> Option<([f64; 7], f64)> {
        let slack = tolerance::duration_slack(t.iter().map(|x| x.abs()).sum());
        for ti in t.iter_mut() {
            if ti.is_nan() || *ti < -slack {
                return None;
            }
            *ti = ti.max(0.0);
        }
        let jerks = self.uddu_jerks();
        let holds = self.uddu_holds();
        let (mut p, mut v, mut a) = (0.0, self.v0, self.a0);
        let mut total = 0.0;
        let mut recovery = Recovery::new(self.v0, self.vmax, self.vmin);
        for ((&ti, &ji), &hold) in t.iter().zip(&jerks).zip(&holds) {
            if ti == 0.0 {
                continue;
            }
            if let Some(h) = hold {
                if (a - h).abs() > tolerance::ACCELERATION {
                    return None;
                }
                a = h;
            }
            if !recovery.phase_ok(v, a, ji, ti) {
                return None;
            }
            (p, v, a) = integrate(p, v, a, ji, ti);
            if above(a, self.amax) || below(a, self.amin) {
                return None;
            }
            total += ti;
        }
        let ok = (p - self.dp).abs() <= tolerance::POSITION
            && (v - self.vf).abs() <= tolerance::VELOCITY
            && (a - self.af).abs() <= tolerance::ACCELERATION;
        ok.then_some((t, total))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrate_matches_taylor_series() {
        let (p, v, a) = integrate(1.0, 2.0, 3.0, 4.0, 0.5);
        assert!((p - (1.0 + 1.0 + 0.375 + 4.0 * 0.125 / 6.0)).abs() < 1e-15);
        assert!((v - (2.0 + 1.5 + 0.5)).abs() < 1e-15);
        assert!((a - 5.0).abs() < 1e-15);
    }

    #[test]
    fn velocity_range_sees_interior_extremum() {
        // a goes from 2 to -2 with j = -4 over 1 s: the peak is at t = 0.5, v = 0 + 2²/8.
        let (lo, hi) = velocity_range_after_start(0.0, 2.0, -4.0, 1.0);
        assert!((hi - 0.5).abs() < 1e-15);
        assert!(lo.abs() < 1e-15);
    }
}
