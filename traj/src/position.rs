//! Position interface: the time-optimal jerk-limited profile from `(p0, v0, a0)` to
//! `(pf, vf, af)` (ruckig's "third order step 1" for one degree of freedom).
//!
//! # Profile families
//!
//! Pontryagin's principle for `min T` with `p''' = u`, `|u| <= j` and the state constraints
//! `a_min <= a <= a_max`, `v_min <= v <= v_max` gives costates `λ_p = const`, `λ_v` linear in
//! time and `u = -j sign(λ_a)`. An acceleration plateau at `a_max` needs `λ_v <= 0`, one at
//! `a_min` needs `λ_v >= 0`, and a velocity plateau needs `a = 0`. Since `λ_v` changes sign at
//! most once, every optimal profile is a degenerate case of the seven-phase pattern
//!
//! ```text
//! phase:  1    2         3    4           5    6         7
//! jerk:  +j    0 @a_max  -j   0 @v_max,a=0 -j   0 @a_min  +j      ("up-down-down-up", UDDU)
//! ```
//!
//! or its mirror image ("DUUD", all signs swapped: solved as the UDDU of the mirrored
//! problem). The UDDU profiles of duration `T` are the ones that reach the farthest at `T`
//! (the same principle applied to `max p(T)`), the DUUD ones the nearest, and both families
//! start at the time-optimal velocity change (position free, [`crate::velocity`]) with
//! displacement `d_v`. So a target with `Δp > d_v` is reached first by the UDDU family, one
//! with `Δp < d_v` by the DUUD family, and only that family is solved (the other one is a
//! fallback). A unit test checks this choice against solving both families on 200 000 random
//! problems (3 million were run once).
//!
//! # Cases and their equations (UDDU orientation)
//!
//! With `Δv = vf - v0`, `w0 = 2 j v0 - a0²`, `wf = 2 j vf - af²` and
//! `E = j² Δp + (a0 w0 - af wf)/2 + (a0³ - af³)/6`, the phases obey the acceleration and
//! velocity balances exactly by construction and the position balance as one polynomial
//! equation in one unknown (derived symbolically and verified; each is `den · (p(T) - pf)`):
//!
//! * **cruise** (phase 4 > 0, at `v_max`): phases 1-3 are the velocity change to `(v_max, 0)`,
//!   phases 5-7 the one from `(v_max, 0)` to the target, and `t4 = (Δp - d_13 - d_57)/v_3`
//!   with `v_3 = v_max` up to rounding (dividing by the velocity actually reached keeps a long
//!   cruise exact). Closed form; covers every combination of acceleration plateaus.
//! * **both accelerations** (phases 2 and 6 > 0): `t1 = (a_max - a0)/j`,
//!   `t3 = (a_max - a_min)/j`, `t7 = (af - a_min)/j`, `a_max t2 + a_min t6 = R` and a
//!   quadratic in `t2`.
//! * **first acceleration** (phase 2 > 0, lowest acceleration `z` not at a limit):
//!   `z⁴ - 2 a_max z³ + (a_max² + wf) z² - 2 a_max wf z + a_max²(w0 + wf)/2 - 2 a_max E
//!   + (wf² - w0²)/4 = 0`, then `t2 = (Δv - (2a_max² - a0² + af² - 2z²)/(2j))/a_max`.
//! * **second acceleration** (phase 6 > 0, peak `x` not at a limit):
//!   `x⁴ - 2 a_min x³ + (a_min² + w0) x² - 2 a_min w0 x + a_min²(w0 + wf)/2 + 2 a_min E
//!   + (w0² - wf²)/4 = 0`, then `t6 = (Δv - (2x² - a0² - 2a_min² + af²)/(2j))/a_min`.
//! * **no limit** (jerk `+j, -j, +j` with peak `x` and low point `z`): with `d = x - z`
//!   (`= j t3`) and `c = j Δv + (a0² - af²)/2 = x² - z²`:
//!   `d⁴ + 2(w0 + wf) d² - 4 E d - c² = 0`, `x = (c/d + d)/2`, `z = (c/d - d)/2`.
//!
//! The unknowns are searched only where the phase durations can be non-negative and the
//! accelerations within the limits (`t2 >= 0` is `z² >= (2a_max² - a0² + af² - 2jΔv)/2`,
//! `x <= a_max` is `d² - 2 a_max d + c <= 0`, ...), widened by [`tolerance::ROOT_INTERVAL`].
//! Every real root there becomes a candidate, is validated (`Problem::check`: durations,
//! limits including velocity extrema inside phases, end state within the guaranteed
//! tolerances) and the shortest valid one wins.
//!
//! The start may lie above `v_max` (or below `v_min`) after a brake ([`crate::brake`]): the
//! velocity check then lets the first phases bring it back, as long as it never moves away
//! from the limit before reaching it.

use crate::profile::{Problem, Segment};
use crate::roots;
use crate::tolerance;
use crate::trajectory::{Direction, ProfileKind};
use crate::velocity;

/// A solved position profile in real (not mirrored) coordinates.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Solution {
    /// The seven phases (zero durations for phases that are not used).
    pub(crate) segments: [Segment; 7],
    /// Which limits the profile reaches.
    pub(crate) kind: ProfileKind,
    /// Orientation of the profile.
    pub(crate) direction: Direction,
}

/// Solves the position problem; `None` if no valid profile exists (only possible with
/// `v_min = 0`, or on numerical failure).
pub(crate) fn solve(pb: &Problem) -> Option<Solution> {
    let vel = velocity::optimal(pb.v0, pb.a0, pb.vf, pb.af, pb.amax, pb.amin, pb.j)?;
    let d_vel = vel.displacement(pb.v0, pb.a0);
    if (pb.dp - d_vel).abs() <= tolerance::POSITION_ON_VELOCITY_PROFILE {
        let none = Segment::EMPTY;
        let [s1, s2, s3] = vel.segments();
        return Some(Solution {
            segments: [s1, s2, s3, none, none, none, none],
            kind: ProfileKind::VelocityChange,
            direction: if vel.jerk > 0.0 {
                Direction::Up
            } else {
                Direction::Down
            },
        });
    }
    let order = if pb.dp > d_vel {
        [Direction::Up, Direction::Down]
    } else {
        [Direction::Down, Direction::Up]
    };
    for direction in order {
        let (oriented, sign) = match direction {
            Direction::Up => (*pb, 1.0),
            Direction::Down => (pb.mirrored(), -1.0),
        };
        if let Some((t, _, kind)) = best_uddu(&oriented) {
            let jerks = oriented.uddu_jerks();
            let holds = oriented.uddu_holds();
            let segments = std::array::from_fn(|k| Segment {
                hold: holds[k].map(|h| sign * h),
                ..Segment::ramp(t[k], sign * jerks[k])
            });
            return Some(Solution {
                segments,
                kind,
                direction,
            });
        }
    }
    None
}

/// The shortest valid UDDU candidate of `pb`: `(durations, total, kind)`.
fn best_uddu(pb: &Problem) -> Option<([f64; 7], f64, ProfileKind)> {
    let mut best: Option<([f64; 7], f64, ProfileKind)> = None;
    let mut consider = |candidate: [f64; 7], kind: ProfileKind| {
        if let Some((t, total)) = pb.check(candidate) {
            if best.is_none_or(|b| total < b.1) {
                best = Some((t, total, kind));
            }
        }
    };
    cruise(pb, &mut consider);
    both_accelerations(pb, &mut consider);
    first_acceleration(pb, &mut consider);
    second_acceleration(pb, &mut consider);
    no_limit(pb, &mut consider);
    best
}

/// Quantities shared by the polynomial cases.
struct Terms {
    dv: f64,
    w0: f64,
    wf: f64,
    e: f64,
}

impl Terms {
    fn new(pb: &Problem) -> Self {
        let j = pb.j;
        let w0 = 2.0 * j * pb.v0 - pb.a0 * pb.a0;
        let wf = 2.0 * j * pb.vf - pb.af * pb.af;
        let e = j * j * pb.dp
            + 0.5 * (pb.a0 * w0 - pb.af * wf)
            + (pb.a0 * pb.a0 * pb.a0 - pb.af * pb.af * pb.af) / 6.0;
        Self {
            dv: pb.vf - pb.v0,
            w0,
            wf,
            e,
        }
    }
}

/// Half-width of the widening of a root interval of span `span`.
fn widen(span: f64) -> f64 {
    tolerance::ROOT_INTERVAL * span.abs().max(f64::MIN_POSITIVE)
}

/// Calls `f(lo, hi)` for the parts of `[lo, hi]` (widened by `pad`) where `x² >= q`.
fn for_square_at_least(lo: f64, hi: f64, q: f64, pad: f64, mut f: impl FnMut(f64, f64)) {
    if q <= 0.0 {
        if lo <= hi + 2.0 * pad {
            f(lo - pad, hi + pad);
        }
        return;
    }
    let r = q.sqrt();
    if r <= pad {
        f(lo - pad, hi + pad);
        return;
    }
    let (lo1, hi1) = (lo, hi.min(-r));
    let (lo2, hi2) = (lo.max(r), hi);
    if lo1 <= hi1 + 2.0 * pad {
        f(lo1 - pad, hi1 + pad);
    }
    if lo2 <= hi2 + 2.0 * pad {
        f(lo2 - pad, hi2 + pad);
    }
}

/// End position of the UDDU profile with durations `t` (no checks; negative `t` allowed).
fn end_position(pb: &Problem, t: &[f64; 7]) -> f64 {
    pb.end_state(t).0
}

/// Cruise at `v_max` between the velocity changes up to it and down from it.
fn cruise(pb: &Problem, consider: &mut impl FnMut([f64; 7], ProfileKind)) {
    let Some(rise) = velocity::up(pb.v0, pb.a0, pb.vmax, 0.0, pb.amax, pb.j) else {
        return;
    };
    let Some(fall) = velocity::down(pb.vmax, 0.0, pb.vf, pb.af, pb.amin, pb.j) else {
        return;
    };
    let mut t = [rise[0], rise[1], rise[2], 0.0, fall[0], fall[1], fall[2]];
    let rest = pb.dp - end_position(pb, &t);
    // The cruise runs at the velocity the rise actually ends with (v_max up to rounding):
    // dividing by v_max instead would leave an error (v_3 - v_max) t4 that grows with the
    // cruise length.
    let v_cruise = pb
        .end_state(&[rise[0], rise[1], rise[2], 0.0, 0.0, 0.0, 0.0])
        .1;
    t[3] = if pb.vmax > 0.0 && v_cruise > 0.0 {
        rest / v_cruise
    } else if rest.abs() <= tolerance::POSITION {
        0.0 // cruising at zero velocity gains nothing
    } else {
        return;
    };
    consider(t, ProfileKind::Cruise);
}

/// Plateaus at both `a_max` (phase 2) and `a_min` (phase 6): a quadratic in `t2`.
fn both_accelerations(pb: &Problem, consider: &mut impl FnMut([f64; 7], ProfileKind)) {
    let (j, amax, amin, a0, af) = (pb.j, pb.amax, pb.amin, pb.a0, pb.af);
    let t1 = (amax - a0) / j;
    let t3 = (amax - amin) / j;
    let t7 = (af - amin) / j;
    let slack = tolerance::duration_slack(0.0);
    if t1 < -slack || t7 < -slack {
        return;
    }
    let terms = Terms::new(pb);
    // Velocity balance: a_max t2 + a_min t6 = r.
    let r = terms.dv
        - ((amax * amax - a0 * a0) + (amax * amax - amin * amin) + (af * af - amin * amin))
            / (2.0 * j);
    let profile = |t2: f64| [t1, t2, t3, 0.0, 0.0, (r - amax * t2) / amin, t7];
    let quad = -amax * (amax - amin) / (2.0 * amin);
    let lin = -(amax - amin) * (2.0 * amax * amax - amax * amin + terms.w0) / (2.0 * amin * j);
    let constant = end_position(pb, &profile(0.0)) - pb.dp;
    for &t2 in roots::quadratic(constant, lin, quad).as_slice() {
        consider(profile(t2), ProfileKind::BothAccelerations);
    }
}

/// Plateau at `a_max` (phase 2) only; the unknown is the lowest acceleration `z`.
fn first_acceleration(pb: &Problem, consider: &mut impl FnMut([f64; 7], ProfileKind)) {
    let (j, amax, amin, a0, af) = (pb.j, pb.amax, pb.amin, pb.a0, pb.af);
    let t1 = (amax - a0) / j;
    if t1 < -tolerance::duration_slack(0.0) {
        return;
    }
    let Terms { dv, w0, wf, e } = Terms::new(pb);
    let c0 = 0.5 * amax * amax * (w0 + wf) - 2.0 * amax * e + 0.25 * (wf * wf - w0 * w0);
    let coefficients = [c0, -2.0 * amax * wf, amax * amax + wf, -2.0 * amax, 1.0];
    let pad = widen(amax - amin);
    // t2 >= 0 needs z² >= (2 a_max² - a0² + af² - 2 j Δv)/2.
    let q = 0.5 * (2.0 * amax * amax - a0 * a0 + af * af - 2.0 * j * dv);
    for_square_at_least(amin, af.min(amax), q, pad, |lo, hi| {
        for &z in roots::in_interval(&coefficients, lo, hi).as_slice() {
            let t2 =
                (dv - (2.0 * amax * amax - a0 * a0 + af * af - 2.0 * z * z) / (2.0 * j)) / amax;
            let t = [t1, t2, (amax - z) / j, 0.0, 0.0, 0.0, (af - z) / j];
            consider(t, ProfileKind::FirstAcceleration);
        }
    });
}

/// Plateau at `a_min` (phase 6) only; the unknown is the peak acceleration `x`.
fn second_acceleration(pb: &Problem, consider: &mut impl FnMut([f64; 7], ProfileKind)) {
    let (j, amax, amin, a0, af) = (pb.j, pb.amax, pb.amin, pb.a0, pb.af);
    let t7 = (af - amin) / j;
    if t7 < -tolerance::duration_slack(0.0) {
        return;
    }
    let Terms { dv, w0, wf, e } = Terms::new(pb);
    let c0 = 0.5 * amin * amin * (w0 + wf) + 2.0 * amin * e + 0.25 * (w0 * w0 - wf * wf);
    let coefficients = [c0, -2.0 * amin * w0, amin * amin + w0, -2.0 * amin, 1.0];
    let pad = widen(amax - amin);
    // t6 >= 0 (with a_min < 0) needs x² >= (2 j Δv + a0² + 2 a_min² - af²)/2.
    let q = 0.5 * (2.0 * j * dv + a0 * a0 + 2.0 * amin * amin - af * af);
    for_square_at_least(a0.max(amin), amax, q, pad, |lo, hi| {
        for &x in roots::in_interval(&coefficients, lo, hi).as_slice() {
            let t6 =
                (dv - (2.0 * x * x - a0 * a0 - 2.0 * amin * amin + af * af) / (2.0 * j)) / amin;
            let t = [(x - a0) / j, 0.0, (x - amin) / j, 0.0, 0.0, t6, t7];
            consider(t, ProfileKind::SecondAcceleration);
        }
    });
}

/// No plateau: jerk `+j, -j, +j`; the unknown is `d = x - z`.
fn no_limit(pb: &Problem, consider: &mut impl FnMut([f64; 7], ProfileKind)) {
    let (j, amax, amin, a0, af) = (pb.j, pb.amax, pb.amin, pb.a0, pb.af);
    let Terms { dv, w0, wf, e } = Terms::new(pb);
    let c = j * dv + 0.5 * (a0 * a0 - af * af);
    let coefficients = [-c * c, -4.0 * e, 2.0 * (w0 + wf), 0.0, 1.0];
    // Admissible d: x = (c/d + d)/2 <= a_max means d² - 2 a_max d + c <= 0, and
    // z = (c/d - d)/2 >= a_min means d² + 2 a_min d - c <= 0; both bound d to an interval
    // (between the roots of the quadratic), within (0, a_max - a_min].
    let span = amax - amin;
    let pad = widen(span);
    let noise = tolerance::ROOT_INTERVAL * (amax * amax + amin * amin + c.abs());
    let (gx, gz) = (amax * amax - c, amin * amin + c);
    if gx < -noise || gz < -noise {
        return;
    }
    let (rx, rz) = (gx.max(0.0).sqrt(), gz.max(0.0).sqrt());
    let lo = (amax - rx).max(-amin - rz).max(0.0);
    let hi = (amax + rx).min(-amin + rz).min(span);
    if lo > hi + 2.0 * pad {
        return;
    }
    for &d in roots::in_interval(&coefficients, lo - pad, hi + pad).as_slice() {
        if d <= 0.0 {
            continue;
        }
        let x = 0.5 * (c / d + d);
        let z = 0.5 * (c / d - d);
        let t = [(x - a0) / j, 0.0, d / j, 0.0, 0.0, 0.0, (af - z) / j];
        consider(t, ProfileKind::NoLimit);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random problem with start and target states within the limits.
    fn problem(rng: &mut ChaCha8Rng) -> Problem {
        let (vmax, amax, j) = (
            rng.random_range(0.1..10.0),
            rng.random_range(0.1..10.0),
            rng.random_range(0.1..10.0),
        );
        let vmin = if rng.random_bool(0.5) {
            -vmax
        } else {
            -rng.random_range(0.1..10.0)
        };
        let amin = if rng.random_bool(0.5) {
            -amax
        } else {
            -rng.random_range(0.1..10.0)
        };
        let mut state = |both: bool| loop {
            let a: f64 = rng.random_range(amin..amax);
            let swing = a * a / (2.0 * j);
            let hi = if a > 0.0 || both { vmax - swing } else { vmax };
            let lo = if a < 0.0 || both { vmin + swing } else { vmin };
            if lo < hi {
                return (rng.random_range(lo..hi), a);
            }
        };
        let (v0, a0) = state(false);
        let (vf, af) = state(true);
        let dp = 8.0 * (rng.random::<f64>() - 0.5);
        Problem {
            v0,
            a0,
            vf,
            af,
            dp,
            vmax,
            vmin,
            amax,
            amin,
            j,
        }
    }

    /// The choice of the family by `Δp` against the displacement of the velocity-optimal profile
    /// (UDDU reaches farther first, DUUD nearer) never misses a shorter profile of the other
    /// family: compared with solving both families on 200 000 random problems (or
    /// `TRAJ_RANDOM_CASES`).
    #[test]
    fn family_choice_matches_exhaustive_search() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let n = std::env::var("TRAJ_RANDOM_CASES")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(200_000);
        for _ in 0..n {
            let pb = problem(&mut rng);
            let chosen = solve(&pb).expect("solvable");
            let total: f64 = chosen.segments.iter().map(|s| s.t).sum();
            let up = best_uddu(&pb).map(|b| b.1);
            let down = best_uddu(&pb.mirrored()).map(|b| b.1);
            let best = up
                .unwrap_or(f64::INFINITY)
                .min(down.unwrap_or(f64::INFINITY));
            assert!(
                total <= best * (1.0 + 1e-12) + 1e-12,
                "{pb:?}: chosen {total} but exhaustive {best}"
            );
        }
    }
}
