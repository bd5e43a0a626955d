//! Velocity interface: the time-optimal jerk-limited change from `(v0, a0)` to `(vf, af)` with
//! the position free (ruckig's "second order step 1", here with acceleration limits).
//!
//! By Pontryagin's principle the optimal jerk is bang-bang with at most one switch, the
//! acceleration held at a limit in between when it reaches it. So the profile is either
//! "up" `(+j, 0, -j)` or "down" `(-j, 0, +j)`. For "up" with peak acceleration `x`:
//!
//! ```text
//! t1 = (x - a0)/j,  t3 = (x - af)/j,
//! vf - v0 = (x² - a0²)/(2j) + (x² - af²)/(2j)   =>   x² = j (vf - v0) + (a0² + af²)/2
//! ```
//!
//! with `x >= max(a0, af)`: `x = -sqrt(..)` when that is admissible (both accelerations
//! negative; it is the shorter one), else `x = +sqrt(..)`. If `x > a_max` the peak is clipped
//! and a plateau `t2 = (vf - v0 - (2 a_max² - a0² - af²)/(2j)) / a_max` is inserted. "Down"
//! is the mirror image. Both are computed and the shorter valid one is optimal.

use crate::profile::Segment;
use crate::tolerance;

/// A velocity change: durations of the phases with jerks `[jerk, 0, -jerk]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct VelocityProfile {
    /// Phase durations (s).
    pub(crate) t: [f64; 3],
    /// Jerk of the first phase: `+j` for "up", `-j` for "down".
    pub(crate) jerk: f64,
    /// Acceleration of the plateau (phase 2): `a_max` for "up", `a_min` for "down".
    pub(crate) hold: f64,
}

impl VelocityProfile {
    /// Total duration.
    pub(crate) fn duration(&self) -> f64 {
        self.t[0] + self.t[1] + self.t[2]
    }

    /// The three phases as segments.
    pub(crate) fn segments(&self) -> [Segment; 3] {
        let j = self.jerk;
        [
            Segment::ramp(self.t[0], j),
            Segment::hold(self.t[1], self.hold),
            Segment::ramp(self.t[2], -j),
        ]
    }

    /// Position change over the profile, starting at velocity `v0` and acceleration `a0`.
    pub(crate) fn displacement(&self, v0: f64, a0: f64) -> f64 {
        let (mut p, mut v, mut a) = (0.0, v0, a0);
        for seg in self.segments() {
            if seg.t > 0.0 {
                a = seg.hold.unwrap_or(a);
                (p, v, a) = crate::profile::integrate(p, v, a, seg.j, seg.t);
            }
        }
        p
    }
}

/// The "up" profile `(+j, 0 at a_max, -j)` from `(v0, a0)` to `(vf, af)`, if one exists.
pub(crate) fn up(v0: f64, a0: f64, vf: f64, af: f64, amax: f64, j: f64) -> Option<[f64; 3]> {
    let dv = vf - v0;
    let k = j * dv + 0.5 * (a0 * a0 + af * af);
    // A slightly negative k is a start or target state on the boundary of the limits, off by
    // the tolerated rounding; it is treated as zero. The velocity scale of that rounding is the
    // one with which `brake::plan` counts a state as within the limits: the velocities and the
    // stop-velocity terms a²/(2j).
    let v_scale = v0
        .abs()
        .max(vf.abs())
        .max((a0 * a0).max(af * af) / (2.0 * j))
        .max(1.0);
    let k_noise = 2.0 * j * tolerance::LIMIT * v_scale + 8.0 * f64::EPSILON * (a0 * a0 + af * af);
    if k < -k_noise {
        return None;
    }
    // x = ±sqrt(k) must not lie below max(a0, af). The comparison is made on k (x² against the
    // square of the bound), where a state on the boundary of the limits is off by at most
    // `k_noise`; x is then clamped to the bound, which moves the end velocity by no more than
    // `k_noise / j`.
    let floor = a0.max(af);
    let s = k.max(0.0).sqrt();
    let mut x = if floor < 0.0 && k <= floor * floor + k_noise {
        (-s).max(floor)
    } else if floor <= 0.0 || k >= floor * floor - k_noise {
        s.max(floor)
    } else {
        return None;
    };
    let mut t2 = 0.0;
    if x > amax {
        t2 = (dv - (2.0 * amax * amax - a0 * a0 - af * af) / (2.0 * j)) / amax;
        x = amax;
    }
    let t1 = (x - a0) / j;
    let t3 = (x - af) / j;
    let min = -tolerance::duration_slack(t1.abs() + t2.abs() + t3.abs());
    if !(t1 >= min && t2 >= min && t3 >= min) {
        return None;
    }
    Some([t1.max(0.0), t2.max(0.0), t3.max(0.0)])
}

/// The "down" profile `(-j, 0 at a_min, +j)`: the mirror image of [`up`].
pub(crate) fn down(v0: f64, a0: f64, vf: f64, af: f64, amin: f64, j: f64) -> Option<[f64; 3]> {
    up(-v0, -a0, -vf, -af, -amin, j)
}

/// `true` if the profile `t` with first jerk `jerk` and plateau `hold` ends at `(vf, af)`
/// within the guaranteed tolerances (clamped rounding may not move it further).
fn reaches(t: [f64; 3], jerk: f64, hold: f64, (v0, a0): (f64, f64), (vf, af): (f64, f64)) -> bool {
    let p = VelocityProfile { t, jerk, hold };
    let (mut v, mut a) = (v0, a0);
    for seg in p.segments() {
        if seg.t > 0.0 {
            a = seg.hold.unwrap_or(a);
            (_, v, a) = crate::profile::integrate(0.0, v, a, seg.j, seg.t);
        }
    }
    (v - vf).abs() <= tolerance::VELOCITY && (a - af).abs() <= tolerance::ACCELERATION
}

/// The time-optimal velocity change: the shorter of [`up`] and [`down`] among those that
/// reach the target within the guaranteed tolerances.
pub(crate) fn optimal(
    v0: f64,
    a0: f64,
    vf: f64,
    af: f64,
    amax: f64,
    amin: f64,
    j: f64,
) -> Option<VelocityProfile> {
    let (start, end) = ((v0, a0), (vf, af));
    let u = up(v0, a0, vf, af, amax, j)
        .filter(|&t| reaches(t, j, amax, start, end))
        .map(|t| VelocityProfile {
            t,
            jerk: j,
            hold: amax,
        });
    let d = down(v0, a0, vf, af, amin, j)
        .filter(|&t| reaches(t, -j, amin, start, end))
        .map(|t| VelocityProfile {
            t,
            jerk: -j,
            hold: amin,
        });
    match (u, d) {
        (Some(u), Some(d)) => Some(if d.duration() < u.duration() { d } else { u }),
        (u, d) => u.or(d),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rest_to_speed_without_reaching_amax() {
        // 0 -> 2 m/s with j = 1: x² = 2, T = 2 sqrt(2).
        let p = optimal(0.0, 0.0, 2.0, 0.0, 10.0, -10.0, 1.0).unwrap();
        assert!((p.duration() - 2.0 * 2f64.sqrt()).abs() < 1e-15);
        assert_eq!(p.jerk, 1.0);
    }

    #[test]
    fn negative_accelerations_choose_the_shorter_branch() {
        // a0 = af = -5, dv = -1, j = 1: "up" with x = -sqrt(24) takes 10 - 2 sqrt(24) = 0.2020;
        // "down" with trough -sqrt(26) takes 2 sqrt(26) - 10 = 0.1980 and is optimal.
        let p = optimal(0.0, -5.0, -1.0, -5.0, 10.0, -10.0, 1.0).unwrap();
        assert!((p.duration() - (2.0 * 26f64.sqrt() - 10.0)).abs() < 1e-13);
        assert_eq!(p.jerk, -1.0);
    }
}
