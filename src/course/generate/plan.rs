//! One candidate layout: the turns drawn from the descriptor's bands, their angles made to sum to
//! one whole turn, and the straights between them solved so the loop closes with its length.
//!
//! The loop is straight S1, turn T1, straight S2, ..., straight SN, turn TN, back to the start,
//! in the driving direction. A turn is a clothoid in, an arc and a clothoid out, as the segment
//! loader builds it ([`crate::course::segments`]): radius R, angle a, clothoid c turns a and is
//! `R |a| + c` long.
//!
//! **Angles.** The magnitudes are drawn from their bands and the signs set (the drawn number of
//! counter turns against the loop's sense, the rest with it); then the magnitudes are moved
//! towards the ends of their bands by one common fraction of each one's room until the signed
//! sum is exactly 360 degrees (the sense of the loop). Every angle stays in its band; a draw
//! whose bands cannot reach 360 degrees is a miss.
//!
//! **Straights.** A straight's heading is fixed by the turns before it, so the end point of the
//! loop is linear in the straights' lengths `l`: with rows `cos th_i`, `sin th_i` and `1`, the
//! loop closes with its length when `A l = b` (`b` = minus the turns' displacement, and the
//! length left after the turns). The lengths start from a uniform random split (a Dirichlet(1)
//! draw) of that length and are moved by the minimum-norm correction `A^T (A A^T)^-1 (b - A l)`;
//! a straight that would fall below the shortest allowed is held there and the rest are solved
//! again, until all are long enough (or fewer than three are free: a miss).

use super::super::piece::{advance, heading, Piece};
use super::descriptor::{Descriptor, Quantity};
use super::draw::Draw;
use super::Miss;

/// Each drawn turn is redrawn at most this often while its clothoids do not fit in it.
const TURN_REDRAWS: usize = 50;

/// The straights are set this far above `straight_min_m` so the rounding of the written lengths
/// and the loader's closure correction (below a millimetre) cannot take one below it, m.
pub const STRAIGHT_MARGIN_M: f64 = 0.01;

/// The closure solve must leave less than this residual, m.
const CLOSURE_RESIDUAL_M: f64 = 1e-6;

/// Decimal places of the written radii, angles and clothoids (a millimetre, a thousandth of a
/// degree): readable, and far finer than anything a course is built to.
pub const DECIMALS: i32 = 3;

/// One turn of the layout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TurnPlan {
    /// Radius, m.
    pub radius_m: f64,
    /// Signed angle, degrees (+ left).
    pub angle_deg: f64,
    /// Clothoid at each end, m.
    pub clothoid_m: f64,
    /// True for a switchback.
    pub switchback: bool,
}

impl TurnPlan {
    /// Length along the centreline, m.
    pub fn length_m(&self) -> f64 {
        self.radius_m * self.angle_deg.to_radians().abs() + self.clothoid_m
    }

    /// The turn's pieces (as the segment loader expands a `turn`).
    fn pieces(&self) -> Vec<Piece> {
        let k = self.angle_deg.signum() / self.radius_m;
        let arc = self.radius_m * self.angle_deg.to_radians().abs();
        let p = |length_m, k0, k1| Piece {
            seg: 0,
            length_m,
            k0,
            k1,
            grade: None,
            straight: false,
        };
        let mut v = Vec::with_capacity(3);
        if self.clothoid_m > 0.0 {
            v.push(p(self.clothoid_m, 0.0, k));
        }
        if arc - self.clothoid_m > 0.0 {
            v.push(p(arc - self.clothoid_m, k, k));
        }
        if self.clothoid_m > 0.0 {
            v.push(p(self.clothoid_m, k, 0.0));
        }
        v
    }
}

/// A layout: total length, turns in driving order, and the straight before each turn.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Total length, m.
    pub length_m: f64,
    /// The turns, T1..TN.
    pub turns: Vec<TurnPlan>,
    /// The straights, S1..SN (S_i comes before T_i), m.
    pub straights_m: Vec<f64>,
}

/// `v` rounded to [`DECIMALS`] places, kept inside `[lo, hi]`.
pub fn round_in(v: f64, lo: f64, hi: f64) -> f64 {
    let s = 10f64.powi(DECIMALS);
    let r = (v * s).round() / s;
    if r < lo {
        let c = (v * s).ceil() / s;
        if c <= hi {
            return c;
        }
        v
    } else if r > hi {
        let f = (v * s).floor() / s;
        if f >= lo {
            return f;
        }
        v
    } else {
        r
    }
}

fn miss(q: &Quantity, reason: impl Into<String>) -> Miss {
    Miss {
        key: q.key.clone(),
        reason: reason.into(),
    }
}

/// Draws the total length, m, rounded to [`DECIMALS`] places inside its band.
pub fn draw_length(d: &Descriptor, rng: &mut Draw) -> f64 {
    let (lo, hi) = d.length_m.support();
    round_in(d.length_m.draw(rng), lo, hi)
}

/// Draws a layout of `length_m` from `d` (in the driving direction: the turns sum to -360
/// degrees for a clockwise loop).
pub fn draw_plan(d: &Descriptor, rng: &mut Draw, length_m: f64) -> Result<Plan, Miss> {
    let n = d.turns.draw_count(rng);
    let b = d.switchbacks.draw_count(rng);
    let c = d.counter_turns.draw_count(rng);
    let switchbacks = rng.subset(n, b);
    let counter = rng.subset(n, c);
    // Magnitudes, with their bands, and signs in the loop's sense (+1 with it).
    let mut turns = Vec::with_capacity(n);
    let mut bounds = Vec::with_capacity(n);
    let mut sense = Vec::with_capacity(n);
    for i in 0..n {
        let sb = switchbacks.binary_search(&i).is_ok();
        let (rq, aq) = if sb {
            (&d.switchback_radius_m, &d.switchback_angle_deg)
        } else {
            (&d.turn_radius_m, &d.turn_angle_deg)
        };
        let mut drawn = None;
        for _ in 0..TURN_REDRAWS {
            let r = rq.draw(rng);
            let a = aq.draw(rng);
            let cl = d.clothoid_m.draw(rng);
            if cl <= r * a.to_radians() {
                drawn = Some((r, a, cl));
                break;
            }
        }
        let Some((r, a, cl)) = drawn else {
            return Err(miss(
                &d.clothoid_m,
                "the clothoids at both ends of a turn need more angle than the turn has \
                 (clothoid_m above radius x angle)",
            ));
        };
        let (rl, rh) = rq.support();
        let (cl_lo, cl_hi) = d.clothoid_m.support();
        turns.push(TurnPlan {
            radius_m: round_in(r, rl, rh),
            angle_deg: a,
            clothoid_m: round_in(cl, cl_lo, cl_hi),
            switchback: sb,
        });
        bounds.push(aq.support());
        sense.push(if counter.binary_search(&i).is_ok() {
            -1.0
        } else {
            1.0
        });
    }
    close_angles(d, &mut turns, &bounds, &sense)?;
    let dir = if d.clockwise { -1.0 } else { 1.0 };
    for (t, s) in turns.iter_mut().zip(&sense) {
        t.angle_deg *= s * dir;
        if t.clothoid_m > t.radius_m * t.angle_deg.to_radians().abs() {
            return Err(miss(
                &d.clothoid_m,
                "after the angles were made to close the loop, a turn became too short for its \
                 clothoids",
            ));
        }
    }
    let straights_m = solve_straights(d, rng, length_m, &turns)?;
    Ok(Plan {
        length_m,
        turns,
        straights_m,
    })
}

/// Moves the magnitudes inside their bands until the signed sum is 360 degrees, then rounds them
/// to [`DECIMALS`] places keeping the sum exact (the rounding residual goes to one turn with
/// room for it).
fn close_angles(
    d: &Descriptor,
    turns: &mut [TurnPlan],
    bounds: &[(f64, f64)],
    sense: &[f64],
) -> Result<(), Miss> {
    const TARGET_DEG: f64 = 360.0;
    let sum = |t: &[TurnPlan]| {
        t.iter()
            .zip(sense)
            .map(|(t, s)| s * t.angle_deg)
            .sum::<f64>()
    };
    let r = TARGET_DEG - sum(turns);
    // Room of each turn in the direction that moves the signed sum towards the target.
    let up = r > 0.0;
    let room: Vec<f64> = turns
        .iter()
        .zip(bounds)
        .zip(sense)
        .map(|((t, &(lo, hi)), &s)| {
            if (s > 0.0) == up {
                hi - t.angle_deg
            } else {
                t.angle_deg - lo
            }
        })
        .collect();
    let total: f64 = room.iter().sum();
    if total < r.abs() {
        return Err(miss(
            &d.counter_turns,
            format!(
                "with {} of {} turns against the loop's sense, the angles in their bands cannot \
                 add up to one whole turn (360 degrees)",
                sense.iter().filter(|&&s| s < 0.0).count(),
                turns.len()
            ),
        ));
    }
    let f = if total > 0.0 { r.abs() / total } else { 0.0 };
    for ((t, rm), &s) in turns.iter_mut().zip(&room).zip(sense) {
        let towards_hi = (s > 0.0) == up;
        t.angle_deg += if towards_hi { f * rm } else { -f * rm };
    }
    for (t, &(lo, hi)) in turns.iter_mut().zip(bounds) {
        t.angle_deg = round_in(t.angle_deg.clamp(lo, hi), lo, hi);
    }
    // The residual of rounding, a few thousandths of a degree, goes to the turn with most room.
    let res = TARGET_DEG - sum(turns);
    if res != 0.0 {
        let best = (0..turns.len()).max_by(|&i, &j| {
            let room = |k: usize| {
                let (lo, hi) = bounds[k];
                let v = turns[k].angle_deg + sense[k] * res;
                (v - lo).min(hi - v)
            };
            room(i).total_cmp(&room(j))
        });
        if let Some(k) = best {
            let s = 10f64.powi(DECIMALS);
            let v = ((turns[k].angle_deg + sense[k] * res) * s).round() / s;
            let (lo, hi) = bounds[k];
            if !(lo..=hi).contains(&v) {
                return Err(miss(
                    &d.turn_angle_deg,
                    "every turn is at the end of its angle band; no room to close the loop",
                ));
            }
            turns[k].angle_deg = v;
        }
    }
    Ok(())
}

/// The straights' lengths (see the module documentation).
fn solve_straights(
    d: &Descriptor,
    rng: &mut Draw,
    length_m: f64,
    turns: &[TurnPlan],
) -> Result<Vec<f64>, Miss> {
    let n = turns.len();
    let l_min = d.straight_min_m.support().0 + STRAIGHT_MARGIN_M;
    // Headings of the straights and the turns' own displacement.
    let mut dirs = Vec::with_capacity(n);
    let (mut th, mut tx, mut ty, mut tl) = (0.0, 0.0, 0.0, 0.0);
    for t in turns {
        dirs.push(th);
        for p in t.pieces() {
            let (dx, dy) = advance(&p, th, 0.0, p.length_m);
            tx += dx;
            ty += dy;
            th = heading(&p, th, p.length_m);
        }
        tl += t.length_m();
    }
    let left = length_m - tl;
    if left < n as f64 * l_min {
        return Err(miss(
            &d.length_m,
            format!(
                "the turns take {tl:.1} m of the {length_m:.1} m, leaving {left:.1} m for {n} \
                 straights of at least {l_min:.2} m"
            ),
        ));
    }
    // A uniform random split of what is left (Dirichlet(1): normalised exponential draws).
    let w: Vec<f64> = (0..n).map(|_| -rng.unit_open0().ln()).collect();
    solve_with_split(d, &dirs, (tx, ty), left, l_min, &w)
}

/// Solves the straights from the weights `w` of the initial split.
fn solve_with_split(
    d: &Descriptor,
    dirs: &[f64],
    (tx, ty): (f64, f64),
    left: f64,
    l_min: f64,
    w: &[f64],
) -> Result<Vec<f64>, Miss> {
    let n = dirs.len();
    let wsum: f64 = w.iter().sum();
    let extra = left - n as f64 * l_min;
    let mut l: Vec<f64> = w.iter().map(|wi| l_min + extra * wi / wsum).collect();
    let mut free = vec![true; n];
    let fail = || {
        miss(
            &d.straight_min_m,
            format!(
                "the straights cannot close the loop with each at least {:.2} m long",
                l_min
            ),
        )
    };
    for _ in 0..=n {
        let idx: Vec<usize> = (0..n).filter(|&i| free[i]).collect();
        if idx.len() < 3 {
            return Err(fail());
        }
        let (mut ex, mut ey, mut el) = (tx, ty, 0.0);
        for i in 0..n {
            ex += l[i] * dirs[i].cos();
            ey += l[i] * dirs[i].sin();
            el += l[i];
        }
        let r = nalgebra::Vector3::new(-ex, -ey, left - el);
        if r.norm() < CLOSURE_RESIDUAL_M && l.iter().all(|&v| v >= l_min - 1e-9) {
            return Ok(l);
        }
        let mut a = nalgebra::DMatrix::<f64>::zeros(3, idx.len());
        for (col, &i) in idx.iter().enumerate() {
            a[(0, col)] = dirs[i].cos();
            a[(1, col)] = dirs[i].sin();
            a[(2, col)] = 1.0;
        }
        let aat = &a * a.transpose();
        let Some(inv) = aat
            .try_inverse()
            .filter(|m| m.iter().all(|v| v.is_finite()))
        else {
            return Err(fail());
        };
        let rv = nalgebra::DVector::from_column_slice(r.as_slice());
        let delta = a.transpose() * inv * rv;
        let mut clamped = false;
        for (col, &i) in idx.iter().enumerate() {
            l[i] += delta[col];
            if l[i] < l_min {
                l[i] = l_min;
                free[i] = false;
                clamped = true;
            }
        }
        if !clamped {
            return Ok(l);
        }
    }
    Err(fail())
}
