//! Brake pre-trajectory for a current state outside the limits (ruckig's `brake.cpp`, in
//! concept).
//!
//! Bringing the acceleration `a` to zero as fast as the jerk limit allows moves the velocity to
//! the *stop velocity* `v_s = v + a|a|/(2j)`. The state can keep the velocity limits only if
//! `v_min <= v_s <= v_max` (ruckig's `|a| <= sqrt(2 j (v_max - |v|))`, with directional
//! limits). The brake handles, by at most two phases:
//!
//! * **too fast**, `v_s > v_max`: jerk `-j` down to the trough `a_t = -sqrt(a²/2 + j (v - v_max))`
//!   (or to `a_min` and hold it) until the state lies on the *release curve*
//!   `v = v_max + a²/(2j)`, `a < 0`, from which `+j` lands exactly at `(v_max, 0)`. Along `-j`
//!   the quantity `a²/2 + j (v - v_max)` is invariant, so `a_t` is fixed from the start (and
//!   re-planning mid-brake continues the same brake). The profile that follows starts with the
//!   state still above `v_max` and either releases (`+j` to `(v_max, 0)`) or keeps braking if
//!   the target needs it; until the velocity is back within the limits that part of the first
//!   profile phase also counts as brake ([`crate::Trajectory::brake_duration`]).
//! * **too slow**, `v_s < v_min`: the mirror image.
//! * **acceleration beyond a limit** (with `v_min <= v_s <= v_max`): jerk `∓j` until the
//!   acceleration is at the limit. This keeps `v_s` constant, so no velocity violation appears.
//!
//! A state with `v > v_max` but `v_s <= v_max` (already decelerating enough) needs no brake
//! phase: the profile recovers by itself. During the brake the limits are, by definition, not
//! met; the jerk limit always is.

use crate::limits::Limits;
use crate::profile::{above, below, integrate, Segment};
use crate::tolerance;

/// The brake phases (at most two).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Brake {
    /// Number of phases used.
    pub(crate) len: usize,
    /// The phases.
    pub(crate) segments: [Segment; 2],
}

impl Default for Brake {
    fn default() -> Self {
        Self {
            len: 0,
            segments: [Segment::EMPTY; 2],
        }
    }
}

impl Brake {
    fn push(&mut self, segment: Segment) {
        if segment.t > 0.0 && self.len < 2 {
            self.segments[self.len] = segment;
            self.len += 1;
        }
    }

    /// Marks the last phase as ending exactly at velocity `v`: a long brake integrates the
    /// velocity across a wide range, and the rounding noise of that (about `1e-16` of the range)
    /// must not leave the braked state off the release curve.
    fn ends_at(&mut self, v: f64) {
        if self.len > 0 {
            self.segments[self.len - 1].end_velocity = Some(v);
        }
    }

    /// The phases used.
    pub(crate) fn phases(&self) -> &[Segment] {
        &self.segments[..self.len]
    }

    /// The state `(p, v, a)` at the end of the brake, starting from `(p, v, a)`.
    pub(crate) fn end_state(&self, p: f64, v: f64, a: f64) -> (f64, f64, f64) {
        let (mut p, mut v, mut a) = (p, v, a);
        for seg in self.phases() {
            a = seg.hold.unwrap_or(a);
            (p, v, a) = integrate(p, v, a, seg.j, seg.t);
            v = seg.end_velocity.unwrap_or(v);
        }
        (p, v, a)
    }
}

/// Plans the brake pre-trajectory for the current `(v, a)`; empty if none is needed.
pub(crate) fn plan(v: f64, a: f64, limits: &Limits) -> Brake {
    let j = limits.max_jerk;
    let swing = a * a.abs() / (2.0 * j);
    let stop = v + swing;
    // The stop velocity of a state sampled on a trajectory carries the rounding of the
    // velocities integrated to get there; an excess of that size must not start a brake (its
    // ramp would last sqrt(excess / j), far more than rounding). Hence the tolerance is relative
    // to the terms of the stop velocity as well as to the limits.
    let (vmax, vmin) = (limits.max_velocity, limits.min_velocity);
    let tol = tolerance::LIMIT
        * v.abs()
            .max(swing.abs())
            .max(vmax.abs())
            .max(vmin.abs())
            .max(1.0);
    let mut brake = Brake::default();
    if stop > vmax + tol {
        release_curve(
            v,
            a,
            limits.max_velocity,
            limits.min_acceleration,
            j,
            1.0,
            &mut brake,
        );
    } else if stop < vmin - tol {
        // Mirror image: negate the state, swap and negate the limits, negate the jerks.
        let (vmax, amin) = (-limits.min_velocity, -limits.max_acceleration);
        release_curve(-v, -a, vmax, amin, j, -1.0, &mut brake);
    } else if above(a, limits.max_acceleration) {
        brake.push(Segment::ramp((a - limits.max_acceleration) / j, -j));
    } else if below(a, limits.min_acceleration) {
        brake.push(Segment::ramp((limits.min_acceleration - a) / j, j));
    }
    brake
}

/// The "too fast" brake towards the release curve of `v_max`, in the orientation `sign`.
fn release_curve(v: f64, a: f64, vmax: f64, amin: f64, j: f64, sign: f64, brake: &mut Brake) {
    let trough = -(0.5 * a * a + j * (v - vmax)).max(0.0).sqrt();
    if trough >= amin {
        brake.push(Segment::ramp((a - trough) / j, -sign * j));
        brake.ends_at(sign * (vmax + trough * trough / (2.0 * j)));
        return;
    }
    // The trough lies beyond the braking limit: reach a_min (from above with -j, or from
    // below with +j), then hold it until v = v_max + a_min²/(2j).
    let ramp_jerk = if a > amin { -j } else { j };
    let t_ramp = (a - amin).abs() / j;
    let (_, v_ramp, _) = integrate(0.0, v, a, ramp_jerk, t_ramp);
    let v_release = vmax + amin * amin / (2.0 * j);
    brake.push(Segment::ramp(t_ramp, sign * ramp_jerk));
    brake.push(Segment::hold((v_release - v_ramp) / amin, sign * amin));
    brake.ends_at(sign * v_release);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inside_limits_needs_no_brake() {
        let lim = Limits::new(10.0, 2.0, 1.0);
        assert_eq!(plan(5.0, 1.0, &lim).len, 0);
    }

    #[test]
    fn overspeed_at_zero_acceleration() {
        // v = v_max + 3, a = 0, j = 1, a_min = -1: the trough sqrt(0 + 3) exceeds 1, so ramp to
        // -1 in 1 s (v drops 0.5 to 12.5), then hold until v = 10 + 1/2: 2 s more.
        let lim = Limits::new(10.0, 1.0, 1.0);
        let b = plan(13.0, 0.0, &lim);
        assert_eq!(b.len, 2);
        let [s1, s2] = b.segments;
        assert!((s1.t - 1.0).abs() < 1e-15 && (s2.t - 2.0).abs() < 1e-15);
        let (_, v, a) = b.end_state(0.0, 13.0, 0.0);
        assert!((v - 10.5).abs() < 1e-14 && (a + 1.0).abs() < 1e-15);
    }

    #[test]
    fn overspeed_within_the_braking_limit() {
        // v = v_max + 0.5, a = 0, j = 1, a_min = -2: trough -sqrt(0.5), reached after sqrt(0.5)
        // s; the release (+j for sqrt(0.5) s) then lands at (v_max, 0).
        let lim = Limits::new(10.0, 2.0, 1.0);
        let b = plan(10.5, 0.0, &lim);
        assert_eq!(b.len, 1);
        assert!((b.segments[0].t - 0.5f64.sqrt()).abs() < 1e-15);
        let (_, v, a) = b.end_state(0.0, 10.5, 0.0);
        assert!((v - (10.0 + a * a / 2.0)).abs() < 1e-14);
    }
}
