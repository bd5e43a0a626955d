//! Course geometry checks and summary statistics: turns, smallest radius, grades, self-crossing
//! and clearance between distant parts of the path.

use super::samples::Samples;
use rustc_hash::FxHashMap;

/// A bend counts as part of a turn where its radius is below this, m. At 40 km/h a 250 m radius
/// needs 0.05 g of lateral acceleration: a driver hardly steers for it, so it is "straight".
pub const TURN_RADIUS_MAX_M: f64 = 250.0;

/// A turn must change the heading by at least this much, degrees, to count; smaller wiggles
/// (a road's gentle kinks, or the ripple left after smoothing GPS noise) are not turns.
pub const TURN_ANGLE_MIN_DEG: f64 = 20.0;

/// Two bent stretches of the same hand separated by less than this much nearly-straight path,
/// m, are one turn (a compound curve or ripple inside one long arc), not two.
pub const TURN_MERGE_GAP_M: f64 = 15.0;

/// One turn found along the course.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turn {
    /// Station where the radius first falls below [`TURN_RADIUS_MAX_M`], m.
    pub start_m: f64,
    /// Station where it rises above it again, m (may be below `start_m` when a turn wraps
    /// across a loop's seam).
    pub end_m: f64,
    /// Heading change over the turn, rad (positive left).
    pub angle_rad: f64,
    /// Smallest radius in the turn, m.
    pub min_radius_m: f64,
}

/// Summary statistics of a course, computed once at load.
#[derive(Debug, Clone, PartialEq)]
pub struct CourseStats {
    /// Turns in driving order.
    pub turns: Vec<Turn>,
    /// Smallest radius anywhere, m (infinite for a straight course).
    pub min_radius_m: f64,
    /// Steepest climb (largest grade), rise over run.
    pub max_grade: f64,
    /// Steepest descent (smallest grade, negative downhill), rise over run.
    pub min_grade: f64,
    /// Heading change from start to finish, rad: +2 pi for a counter-clockwise loop.
    pub total_turning_rad: f64,
    /// Highest minus lowest elevation, m.
    pub elevation_range_m: f64,
}

impl CourseStats {
    /// Number of turns detected.
    pub fn turn_count(&self) -> usize {
        self.turns.len()
    }

    /// Steepest grade either way, rise over run.
    pub fn max_abs_grade(&self) -> f64 {
        self.max_grade.max(-self.min_grade)
    }
}

/// Computes the statistics of `s`.
pub(crate) fn stats(s: &Samples) -> CourseStats {
    let max_k = s
        .curvature_per_m
        .iter()
        .fold(0.0_f64, |m, k| m.max(k.abs()));
    let (zmin, zmax) = s
        .z_m
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &z| {
            (a.min(z), b.max(z))
        });
    CourseStats {
        turns: detect_turns(s),
        min_radius_m: 1.0 / max_k,
        max_grade: s.grade.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        min_grade: s.grade.iter().copied().fold(f64::INFINITY, f64::min),
        total_turning_rad: s.total_turning_rad(),
        elevation_range_m: zmax - zmin,
    }
}

/// A run of samples bending one way: `[first, last]` sample indices, hand, heading change.
#[derive(Debug, Clone, Copy)]
struct Run {
    first: usize,
    last: usize,
    sign: f64,
    angle: f64,
    max_k: f64,
}

/// Finds turns: maximal runs where `|curvature| >= 1 / TURN_RADIUS_MAX_M` with one sign, runs of
/// the same sign less than [`TURN_MERGE_GAP_M`] apart merged, and kept when their heading change
/// (the integral of curvature, trapezoidal) reaches [`TURN_ANGLE_MIN_DEG`]. On a loop a run
/// through the seam is one turn.
fn detect_turns(s: &Samples) -> Vec<Turn> {
    let n = s.intervals();
    let ds = s.spacing_m;
    let k_on = 1.0 / TURN_RADIUS_MAX_M;
    // On a loop sample n repeats sample 0, so scan samples 0..n only.
    let m = if s.closed { n } else { n + 1 };
    let kappa = &s.curvature_per_m[..m];
    let sign_at = |i: usize| -> f64 {
        let k = kappa[i];
        if k.abs() >= k_on {
            k.signum()
        } else {
            0.0
        }
    };
    let mut runs: Vec<Run> = Vec::new();
    let mut i = 0;
    while i < m {
        let sg = sign_at(i);
        if sg == 0.0 {
            i += 1;
            continue;
        }
        let first = i;
        let mut angle = 0.0;
        let mut max_k: f64 = 0.0;
        while i < m && sign_at(i) == sg {
            angle += kappa[i] * ds;
            max_k = max_k.max(kappa[i].abs());
            i += 1;
        }
        runs.push(Run {
            first,
            last: i - 1,
            sign: sg,
            angle,
            max_k,
        });
    }
    let gap_samples = (TURN_MERGE_GAP_M / ds).round() as usize;
    let mut merged: Vec<Run> = Vec::new();
    for r in runs {
        if let Some(prev) = merged.last_mut() {
            if prev.sign == r.sign && r.first - prev.last <= gap_samples + 1 {
                // Heading change across the gap too.
                let gap_angle: f64 = (prev.last + 1..r.first).map(|j| kappa[j] * ds).sum();
                prev.angle += gap_angle + r.angle;
                prev.last = r.last;
                prev.max_k = prev.max_k.max(r.max_k);
                continue;
            }
        }
        merged.push(r);
    }
    if s.closed && merged.len() > 1 {
        let first = merged[0];
        let last = *merged.last().expect("len > 1");
        let gap = first.first + m - last.last;
        if first.sign == last.sign && gap <= gap_samples + 1 {
            let gap_angle: f64 = (last.last + 1..m)
                .chain(0..first.first)
                .map(|j| kappa[j] * ds)
                .sum();
            let joined = Run {
                first: last.first,
                last: first.last,
                sign: first.sign,
                angle: last.angle + gap_angle + first.angle,
                max_k: first.max_k.max(last.max_k),
            };
            merged.pop();
            merged.remove(0);
            merged.push(joined);
        }
    }
    let min_angle = TURN_ANGLE_MIN_DEG.to_radians();
    merged
        .into_iter()
        .filter(|r| r.angle.abs() >= min_angle)
        .map(|r| Turn {
            start_m: s.station_m[r.first],
            end_m: s.station_m[(r.last + 1).min(n)],
            angle_rad: r.angle,
            min_radius_m: 1.0 / r.max_k,
        })
        .collect()
}

/// Sign of the turn a -> b -> c: positive counter-clockwise, 0 collinear.
fn orient(ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64) -> f64 {
    (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
}

/// True if segments p1-p2 and p3-p4 share a point (proper crossing, touching or overlapping).
fn segments_meet(p: [f64; 8]) -> bool {
    let [x1, y1, x2, y2, x3, y3, x4, y4] = p;
    let d1 = orient(x3, y3, x4, y4, x1, y1);
    let d2 = orient(x3, y3, x4, y4, x2, y2);
    let d3 = orient(x1, y1, x2, y2, x3, y3);
    let d4 = orient(x1, y1, x2, y2, x4, y4);
    if d1 * d2 < 0.0 && d3 * d4 < 0.0 {
        return true;
    }
    let on = |ax: f64, ay: f64, bx: f64, by: f64, cx: f64, cy: f64, d: f64| {
        d == 0.0 && cx >= ax.min(bx) && cx <= ax.max(bx) && cy >= ay.min(by) && cy <= ay.max(by)
    };
    on(x3, y3, x4, y4, x1, y1, d1)
        || on(x3, y3, x4, y4, x2, y2, d2)
        || on(x1, y1, x2, y2, x3, y3, d3)
        || on(x1, y1, x2, y2, x4, y4, d4)
}

/// The first pair of non-adjacent centreline segments `(i, j)`, `i < j`, that meet, with the
/// meeting point; `None` if the path is simple. Segment `i` joins samples `i` and `i + 1`.
/// Uses a uniform grid of cells a few samples wide, so the cost is linear in the length.
pub(crate) fn first_self_intersection(s: &Samples) -> Option<(usize, usize, f64, f64)> {
    /// Grid cell edge in sample spacings: large enough that a segment touches few cells,
    /// small enough that a cell holds few segments.
    const CELL_SPACINGS: f64 = 4.0;
    let n = s.intervals();
    let cell = CELL_SPACINGS * s.spacing_m;
    let key = |v: f64| (v / cell).floor() as i64;
    // FxHash: the keys are small integer pairs of our own, and the answer (the least meeting
    // pair) does not depend on the order the cells are visited in.
    let mut grid: FxHashMap<(i64, i64), Vec<usize>> = FxHashMap::default();
    for i in 0..n {
        let (x0, x1) = (s.x_m[i].min(s.x_m[i + 1]), s.x_m[i].max(s.x_m[i + 1]));
        let (y0, y1) = (s.y_m[i].min(s.y_m[i + 1]), s.y_m[i].max(s.y_m[i + 1]));
        for cx in key(x0)..=key(x1) {
            for cy in key(y0)..=key(y1) {
                grid.entry((cx, cy)).or_default().push(i);
            }
        }
    }
    let adjacent = |i: usize, j: usize| j == i + 1 || (s.closed && i == 0 && j == n - 1);
    let mut best: Option<(usize, usize)> = None;
    for list in grid.values() {
        for (a, &i) in list.iter().enumerate() {
            for &j in &list[a + 1..] {
                let (i, j) = (i.min(j), i.max(j));
                if i == j || adjacent(i, j) {
                    continue;
                }
                if best.is_some_and(|b| (i, j) >= b) {
                    continue;
                }
                let p = [
                    s.x_m[i],
                    s.y_m[i],
                    s.x_m[i + 1],
                    s.y_m[i + 1],
                    s.x_m[j],
                    s.y_m[j],
                    s.x_m[j + 1],
                    s.y_m[j + 1],
                ];
                if segments_meet(p) {
                    best = Some((i, j));
                }
            }
        }
    }
    best.map(|(i, j)| {
        let x = 0.5 * (s.x_m[i] + s.x_m[i + 1]);
        let y = 0.5 * (s.y_m[i] + s.y_m[i + 1]);
        (i, j, x, y)
    })
}

/// Smallest plan distance between two samples more than `min_separation_m` apart along the path
/// (around the loop the shorter way, on a loop), with their stations: `(distance, s_a, s_b)`.
/// This is how close two distant parts of the course come; brute force over sample pairs, meant
/// for checks at load or in tests, not per step.
pub(crate) fn min_clearance(s: &Samples, min_separation_m: f64) -> (f64, f64, f64) {
    let n = s.intervals();
    let m = if s.closed { n } else { n + 1 };
    let len = s.length_m();
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for i in 0..m {
        for j in i + 1..m {
            let mut sep = s.station_m[j] - s.station_m[i];
            if s.closed {
                sep = sep.min(len - sep);
            }
            if sep <= min_separation_m {
                continue;
            }
            let d = (s.x_m[i] - s.x_m[j]).hypot(s.y_m[i] - s.y_m[j]);
            if d < best.0 {
                best = (d, s.station_m[i], s.station_m[j]);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// A polyline through `pts` at unit spacing (spacing is only used for stations and the grid).
    fn poly(pts: &[(f64, f64)], closed: bool) -> Samples {
        let n = pts.len() - 1;
        let mut s = Samples::with_intervals(closed, n, 1.0);
        for &(x, y) in pts {
            s.push(x, y, 0.0, 0.0, 0.0, 0.0);
        }
        s
    }

    #[test]
    fn crossing_found_and_simple_path_passes() {
        let simple = poly(&[(0.0, 0.0), (1.0, 0.0), (2.0, 0.0), (2.0, 1.0)], false);
        assert!(first_self_intersection(&simple).is_none());
        // A path that comes back down across its first segment.
        let cross = poly(
            &[(0.0, 0.0), (2.0, 0.0), (2.0, 1.0), (1.0, 1.0), (1.0, -1.0)],
            false,
        );
        let (i, j, _, _) = first_self_intersection(&cross).expect("crosses");
        assert_eq!((i, j), (0, 3));
        // A square loop: the seam segments are adjacent, not a crossing.
        let sq = poly(
            &[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0), (0.0, 0.0)],
            true,
        );
        assert!(first_self_intersection(&sq).is_none());
    }

    #[test]
    fn turns_on_a_stadium_loop() {
        // Two straights of 100 m and two half circles of 50 m radius, counter-clockwise.
        let r = 50.0;
        let len = 200.0 + 2.0 * PI * r;
        let n = len.round() as usize;
        let ds = len / n as f64;
        let mut s = Samples::with_intervals(true, n, ds);
        for k in 0..=n {
            let st = k as f64 * ds;
            let k_here = if (st > 100.0 && st < 100.0 + PI * r) || st > 200.0 + PI * r {
                1.0 / r
            } else {
                0.0
            };
            s.push(0.0, 0.0, 0.0, 0.0, k_here, 0.0);
        }
        let t = detect_turns(&s);
        assert_eq!(t.len(), 2, "{t:?}");
        for turn in &t {
            assert!((turn.angle_rad - PI).abs() < 0.05, "{turn:?}");
            assert!((turn.min_radius_m - r).abs() < 1e-9);
        }
    }

    #[test]
    fn a_full_circle_is_one_turn() {
        let n = 314;
        let mut s = Samples::with_intervals(true, n, 1.0);
        for _ in 0..=n {
            s.push(0.0, 0.0, 0.0, 0.0, 0.02, 0.0);
        }
        let t = detect_turns(&s);
        assert_eq!(t.len(), 1);
        assert!((t[0].angle_rad - 314.0 * 0.02).abs() < 1e-9);
    }
}
