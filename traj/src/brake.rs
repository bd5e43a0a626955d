//! Brake pre-trajectory: brings a current state that violates the limits back inside them.
//!
//! The safe set `S` is the set of `(v, a)` from which the limits can be kept for ever:
//!
//! ```text
//! a_min <= a <= a_max,
//! a >= 0:  v_min <= v <= v_max - a²/(2j)      (a > 0 can still be brought to 0 below v_max)
//! a <= 0:  v_min + a²/(2j) <= v <= v_max
//! ```
//!
//! (ruckig's `|a| <= sqrt(2 j (v_max - |v|))` with directional limits). The main profile starts
//! in `S` and keeps every limit. A state outside `S` is handled first, by at most two phases:
//!
//! * **too fast** (`v > v_max`, or `a > 0` and `v + a²/(2j) > v_max`): jerk towards the braking
//!   acceleration `a_b = max(a_min, -sqrt(2 j (v_max - v_min)))` (the strongest deceleration
//!   that is still in `S` at `v = v_max`), hold it, and stop as soon as `v = v_max` with
//!   `a_b <= a <= 0`, which is in `S`. While `a > 0` the jerk `-j` keeps `v + a²/(2j)`
//!   constant, so the excess cannot be removed earlier; afterwards `v` falls as fast as the
//!   limits allow.
//! * **too slow**: the mirror image.
//! * **acceleration beyond a limit only**: jerk `∓j` until the acceleration is at the limit
//!   (this keeps the stop velocity `v ± a²/(2j)` constant, so no velocity violation appears).
//!
//! When the state both overshoots and undershoots (`v > v_max` while decelerating so hard that
//! `v - a²/(2j) < v_min`) the undershoot is handled first (`+j` stops the plunge; `v` falls
//! below `v_max` on the way). During the brake the limits are, by definition, not met.

use crate::limits::Limits;
use crate::profile::{above, below, integrate, Segment};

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
        let none = Segment {
            t: 0.0,
            j: 0.0,
            hold: None,
        };
        Self {
            len: 0,
            segments: [none; 2],
        }
    }
}

impl Brake {
    fn push(&mut self, t: f64, j: f64, hold: Option<f64>) {
        if t > 0.0 && self.len < 2 {
            self.segments[self.len] = Segment { t, j, hold };
            self.len += 1;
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
        }
        (p, v, a)
    }
}

/// Limits in one orientation (the lower side is handled as the mirrored upper side).
#[derive(Clone, Copy)]
struct Side {
    vmax: f64,
    vmin: f64,
    amax: f64,
    amin: f64,
    j: f64,
}

impl Side {
    fn mirrored(self) -> Self {
        Self {
            vmax: -self.vmin,
            vmin: -self.vmax,
            amax: -self.amin,
            amin: -self.amax,
            j: self.j,
        }
    }

    /// `v > v_max`, or `a > 0` and the velocity will pass `v_max` before `a` can be zero.
    fn too_fast(&self, v: f64, a: f64) -> bool {
        above(v, self.vmax) || (a > 0.0 && above(v + a * a / (2.0 * self.j), self.vmax))
    }
}

/// Plans the brake pre-trajectory for the current `(v, a)`; empty if it is inside the limits.
pub(crate) fn plan(v: f64, a: f64, limits: &Limits) -> Brake {
    let up = Side {
        vmax: limits.max_velocity,
        vmin: limits.min_velocity,
        amax: limits.max_acceleration,
        amin: limits.min_acceleration,
        j: limits.max_jerk,
    };
    let down = up.mirrored();
    let fast = up.too_fast(v, a);
    let slow = down.too_fast(-v, -a);
    let mut brake = Brake::default();
    if fast && (a > 0.0 || !slow) {
        slow_down(v, a, &up, 1.0, &mut brake);
    } else if slow {
        slow_down(-v, -a, &down, -1.0, &mut brake);
    } else if above(a, up.amax) {
        brake.push((a - up.amax) / up.j, -up.j, None);
    } else if below(a, up.amin) {
        brake.push((up.amin - a) / up.j, up.j, None);
    }
    brake
}

/// The "too fast" brake in the orientation `side` (`sign = -1` for the mirrored side).
fn slow_down(v: f64, a: f64, side: &Side, sign: f64, brake: &mut Brake) {
    let j = side.j;
    let a_b = side.amin.max(-(2.0 * j * (side.vmax - side.vmin)).sqrt());
    if a > a_b {
        // Ramp down with -j; v reaches v_max on the way (with a <= 0) if the ramp is long enough.
        let t_ramp = (a - a_b) / j;
        let (_, v_ramp, _) = integrate(0.0, v, a, -j, t_ramp);
        if v_ramp <= side.vmax {
            // v + a t - j t²/2 = v_max, later root (after the velocity peak).
            let disc = (a * a + 2.0 * j * (v - side.vmax)).max(0.0);
            let t = ((a + disc.sqrt()) / j).clamp(0.0, t_ramp);
            brake.push(t, -sign * j, None);
        } else {
            brake.push(t_ramp, -sign * j, None);
            brake.push((side.vmax - v_ramp) / a_b, 0.0, Some(sign * a_b));
        }
    } else {
        // a <= a_b < 0: relax the deceleration with +j; v keeps falling meanwhile.
        let t_ramp = (a_b - a) / j;
        let (_, v_ramp, _) = integrate(0.0, v, a, j, t_ramp);
        if v_ramp <= side.vmax {
            // v + a t + j t²/2 = v_max, first root; and the acceleration must be >= a_min.
            let disc = (a * a - 2.0 * j * (v - side.vmax)).max(0.0);
            let t_v = (-a - disc.sqrt()) / j;
            let t_a = ((side.amin - a) / j).max(0.0);
            brake.push(t_v.max(t_a).clamp(0.0, t_ramp), sign * j, None);
        } else {
            brake.push(t_ramp, sign * j, None);
            brake.push((side.vmax - v_ramp) / a_b, 0.0, Some(sign * a_b));
        }
    }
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
        // v = v_max + 3, a = 0, j = 1, a_min = -1: ramp to -1 in 1 s (v drops 0.5), then hold
        // until v = v_max: 2.5 s more.
        let lim = Limits::new(10.0, 1.0, 1.0);
        let b = plan(13.0, 0.0, &lim);
        assert_eq!(b.len, 2);
        let [s1, s2] = b.segments;
        assert!((s1.t - 1.0).abs() < 1e-15 && (s2.t - 2.5).abs() < 1e-15);
        let (_, v, a) = b.end_state(0.0, 13.0, 0.0);
        assert!((v - 10.0).abs() < 1e-14 && (a + 1.0).abs() < 1e-15);
    }
}
