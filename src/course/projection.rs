//! Interpolation along the centreline and projection of a pose onto it.
//!
//! The centreline is the polyline through the samples: between two samples position, elevation,
//! curvature and grade are interpolated linearly and the heading along the shorter arc. At the
//! 1 m spacing the chord lies within `ds^2 / (8 R)` of the true arc: 3 mm at R = 42 m, so the
//! polyline is the path to well within a driver's tolerance, and projection and `point_at`
//! agree exactly (the foot of a projection is `point_at(station)`).

use super::samples::Samples;
use crate::grid::floor_cell;
use drivers::path::{wrap_angle, PathPoint, Projection};

/// Half-width of the local projection search around the hint, in segments. A vehicle moves less
/// than a metre per driver update (18 m/s at 10 ms is 0.18 m), so the true station is within a
/// segment or two of the last update's; 5 leaves room for a hint a few metres off (a caller's
/// guess near a loop's seam, say), and a staler one slides the window.
pub const PROJECT_WINDOW_SEGMENTS: usize = 5;

/// How many times the local window may slide when the best segment lies on its edge (the pose
/// moved further than the window since the hint): each slide moves it by up to
/// [`PROJECT_WINDOW_SEGMENTS`], so a hint up to 45 segments stale is found. After that the local
/// answer stands; the cost stays bounded by
/// `(2 * PROJECT_WINDOW_SEGMENTS + 1) * (1 + PROJECT_MAX_SLIDES)` segments.
pub const PROJECT_MAX_SLIDES: usize = 9;

/// The closest point of segment `j` (samples `j`, `j + 1`) to `(px, py)`: `(t, dist^2)`.
#[inline]
fn closest_on_segment(s: &Samples, j: usize, px: f64, py: f64) -> (f64, f64) {
    let (ax, ay) = (s.x_m[j], s.y_m[j]);
    let (dx, dy) = (s.x_m[j + 1] - ax, s.y_m[j + 1] - ay);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 {
        (((px - ax) * dx + (py - ay) * dy) / l2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let (fx, fy) = (ax + t * dx - px, ay + t * dy - py);
    (t, fx * fx + fy * fy)
}

/// Segments in one projection window.
const WINDOW: usize = 2 * PROJECT_WINDOW_SEGMENTS + 1;

/// [`closest_on_segment`] for the [`WINDOW`] segments from `first` (all inside the path), as
/// `(t, dist^2)` per segment: the same arithmetic on slices, without per-segment index
/// wrapping or bounds checks.
#[inline(always)] // compiled into the AVX projection
#[allow(clippy::needless_range_loop)] // index loops over fixed-size windows
#[allow(clippy::manual_clamp)] // `clamp` keeps the loop scalar (NaN handling); see below
fn window_distances(s: &Samples, first: usize, px: f64, py: f64) -> ([f64; WINDOW], [f64; WINDOW]) {
    let xs = &s.x_m[first..first + WINDOW + 1];
    let ys = &s.y_m[first..first + WINDOW + 1];
    let mut t = [0.0; WINDOW];
    let mut d2 = [0.0; WINDOW];
    for k in 0..WINDOW {
        let (ax, ay) = (xs[k], ys[k]);
        let (dx, dy) = (xs[k + 1] - ax, ys[k + 1] - ay);
        let l2 = dx * dx + dy * dy;
        // `max` then `min` is `clamp` for the finite quotient of a segment of positive length,
        // and lets the loop run in vector registers
        let tk = if l2 > 0.0 {
            (((px - ax) * dx + (py - ay) * dy) / l2).max(0.0).min(1.0)
        } else {
            0.0
        };
        let (fx, fy) = (ax + tk * dx - px, ay + tk * dy - py);
        t[k] = tk;
        d2[k] = fx * fx + fy * fy;
    }
    (t, d2)
}

/// Station (wrapped on a loop, clamped on an open course) to `(segment, fraction)`.
#[inline]
fn locate(s: &Samples, station_m: f64) -> (usize, f64) {
    let n = s.intervals();
    let len = s.length_m();
    let st = if s.closed {
        // `rem_euclid` returns a station already on the loop unchanged; skip its libm `fmod`
        if (0.0..len).contains(&station_m) {
            station_m
        } else {
            station_m.rem_euclid(len)
        }
    } else {
        station_m.clamp(0.0, len)
    };
    // `st >= 0`
    let (j, t) = floor_cell(st / s.spacing_m, n - 1);
    (j, t.clamp(0.0, 1.0))
}

/// `v` interpolated at fraction `t` of segment `j` (samples `j`, `j + 1`).
#[inline(always)]
fn lerp(v: &[f64], j: usize, t: f64) -> f64 {
    // one bounds check per array: the two samples as a slice of two
    let w = &v[j..j + 2];
    w[0] + t * (w[1] - w[0])
}

/// The curvature of [`point_at`] at `station_m` (the same bits), without the point's other
/// fields.
#[inline]
pub(crate) fn curvature_at(s: &Samples, station_m: f64) -> f64 {
    let (j, t) = locate(s, station_m);
    lerp(&s.curvature_per_m, j, t)
}

/// The east and north of [`point_at`] at `station_m` (the same bits), without the point's other
/// fields.
#[inline]
pub(crate) fn position_at(s: &Samples, station_m: f64) -> (f64, f64) {
    let (j, t) = locate(s, station_m);
    (lerp(&s.x_m, j, t), lerp(&s.y_m, j, t))
}

/// The interpolated centreline point at `station_m`.
#[inline(always)] // compiled into the AVX projection, whose foot point it is
pub(crate) fn point_at(s: &Samples, station_m: f64) -> PathPoint {
    let (j, t) = locate(s, station_m);
    let lerp = |v: &[f64]| lerp(v, j, t);
    let h = &s.heading_rad[j..j + 2];
    let h0 = h[0];
    PathPoint {
        station_m: (j as f64 + t) * s.spacing_m,
        x_m: lerp(&s.x_m),
        y_m: lerp(&s.y_m),
        z_m: lerp(&s.z_m),
        heading_rad: wrap_angle(h0 + t * wrap_angle(h[1] - h0)),
        curvature_per_m: lerp(&s.curvature_per_m),
        grade: lerp(&s.grade),
    }
}

/// Segment index `base + offset` wrapped on a loop or clamped to `0..n` on an open course.
#[inline]
fn seg_index(s: &Samples, base: i64, offset: i64) -> usize {
    let n = s.intervals() as i64;
    let j = base + offset;
    if s.closed {
        j.rem_euclid(n) as usize
    } else {
        j.clamp(0, n - 1) as usize
    }
}

crate::cpu::avx_dispatch! {
    /// Projects `(x, y, heading)` onto the centreline. Returns the projection and the number of
    /// segments examined (the cost: bounded with a hint, the whole path without one). Where the
    /// CPU has AVX the same code runs compiled for it (see [`crate::cpu`]; the same bits).
    pub(crate) fn project / project_avx => project_portable(
        s: &Samples,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        hint_station_m: Option<f64>,
    ) -> (Projection, usize);
}

/// The projection itself, inlined into both [`project`] variants.
#[inline(always)]
fn project_portable(
    s: &Samples,
    x_m: f64,
    y_m: f64,
    heading_rad: f64,
    hint_station_m: Option<f64>,
) -> (Projection, usize) {
    let n = s.intervals();
    let mut examined = 0usize;
    let (mut best_j, mut best_t, mut best_d2) = (0usize, 0.0, f64::INFINITY);
    match hint_station_m.filter(|h| h.is_finite()) {
        None => {
            for j in 0..n {
                let (t, d2) = closest_on_segment(s, j, x_m, y_m);
                examined += 1;
                if d2 < best_d2 {
                    (best_j, best_t, best_d2) = (j, t, d2);
                }
            }
        }
        Some(hint) => {
            let w = PROJECT_WINDOW_SEGMENTS as i64;
            let mut centre = locate(s, hint).0 as i64;
            for _ in 0..=PROJECT_MAX_SLIDES {
                let mut edge_hit = false;
                if centre >= w && centre + w < n as i64 {
                    // The window lies inside the path (no wrap, no clamp): scan it as slices.
                    let first = (centre - w) as usize;
                    let (t, d2) = window_distances(s, first, x_m, y_m);
                    examined += WINDOW;
                    for k in 0..WINDOW {
                        if d2[k] < best_d2 {
                            (best_j, best_t, best_d2) = (first + k, t[k], d2[k]);
                            edge_hit = k == 0 || k == WINDOW - 1;
                        }
                    }
                } else {
                    for off in -w..=w {
                        let j = seg_index(s, centre, off);
                        let (t, d2) = closest_on_segment(s, j, x_m, y_m);
                        examined += 1;
                        if d2 < best_d2 {
                            (best_j, best_t, best_d2) = (j, t, d2);
                            edge_hit = off.abs() == w;
                        }
                    }
                }
                // An open course's ends are real ends, not window edges.
                let at_course_end = !s.closed && (best_j == 0 || best_j == n - 1);
                if !edge_hit || at_course_end {
                    break;
                }
                centre = best_j as i64;
            }
        }
    }
    let station = (best_j as f64 + best_t) * s.spacing_m;
    let point = point_at(s, station);
    let (dx, dy) = (x_m - point.x_m, y_m - point.y_m);
    let (sx, sy) = (
        s.x_m[best_j + 1] - s.x_m[best_j],
        s.y_m[best_j + 1] - s.y_m[best_j],
    );
    let cross = (sx * dy - sy * dx) / sx.hypot(sy).max(f64::MIN_POSITIVE);
    // Inside a segment the offset is perpendicular to it and `cross` is the signed distance; at
    // a clamped end (or a convex corner) keep the true distance with the side from `cross`.
    let lateral = if best_t > 0.0 && best_t < 1.0 {
        cross
    } else {
        dx.hypot(dy).copysign(cross)
    };
    let station_m = if s.closed && station >= s.length_m() {
        station - s.length_m()
    } else {
        station
    };
    (
        Projection {
            station_m,
            lateral_m: lateral,
            heading_error_rad: wrap_angle(heading_rad - point.heading_rad),
            point,
        },
        examined,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    /// Circle of radius 20 m, counter-clockwise, centre (0, 20), start at the origin heading east.
    fn circle() -> Samples {
        let r = 20.0;
        let len = 2.0 * PI * r;
        let n = len.ceil() as usize;
        let ds = len / n as f64;
        let mut s = Samples::with_intervals(true, n, ds);
        for k in 0..=n {
            let a = k as f64 * ds / r;
            s.push(r * a.sin(), r - r * a.cos(), 0.0, a, 1.0 / r, 0.0);
        }
        s.close_seam();
        s
    }

    #[test]
    fn inside_the_circle_is_left_and_wraps_at_the_seam() {
        let s = circle();
        // A point 1 m inside the circle just before the seam, heading east.
        let a: f64 = -0.5 / 20.0;
        let (x, y) = (19.0 * a.sin(), 20.0 - 19.0 * a.cos());
        let (p, cost) = project(&s, x, y, 0.0, Some(0.3));
        assert!((p.lateral_m - 1.0).abs() < 0.01, "{p:?}");
        assert!((p.station_m - (s.length_m() - 0.5)).abs() < 0.05, "{p:?}");
        assert!(p.heading_error_rad.abs() < 0.05);
        assert!(cost <= 2 * PROJECT_WINDOW_SEGMENTS + 1);
        let (g, gcost) = project(&s, x, y, 0.0, None);
        assert_eq!(gcost, s.intervals());
        assert!((g.station_m - p.station_m).abs() < 1e-9);
    }

    #[test]
    fn curvature_and_position_are_the_bits_of_point_at() {
        let mut s = circle();
        // a curvature that varies along the loop, so interpolation shows
        for (k, c) in s.curvature_per_m.iter_mut().enumerate() {
            *c = 0.05 * (0.1 * k as f64).sin();
        }
        let len = s.length_m();
        for i in -200..=1400 {
            let st = i as f64 * 0.1003;
            for st in [st, st + len, len] {
                let p = point_at(&s, st);
                assert_eq!(curvature_at(&s, st).to_bits(), p.curvature_per_m.to_bits());
                let (x, y) = position_at(&s, st);
                assert_eq!(
                    (x.to_bits(), y.to_bits()),
                    (p.x_m.to_bits(), p.y_m.to_bits())
                );
            }
        }
    }

    #[test]
    fn point_at_wraps_and_interpolates_heading_across_pi() {
        let s = circle();
        let half = s.length_m() / 2.0;
        let p = point_at(&s, half);
        assert!((p.heading_rad.abs() - PI).abs() < 0.01, "{p:?}");
        let q = point_at(&s, half + s.length_m());
        assert!((q.x_m - p.x_m).abs() < 1e-9 && (q.y_m - p.y_m).abs() < 1e-9);
    }
}
