//! Projection of a pose onto the centreline: with a hint it agrees with the global search and
//! costs a bounded number of segment checks whatever the course length; offsets and heading
//! errors have the right sign; stations wrap on loops.

use drivers::path::PathPreview;
use rand::{rngs::StdRng, Rng, SeedableRng};
use tracksim::course::projection::{PROJECT_MAX_SLIDES, PROJECT_WINDOW_SEGMENTS};
use tracksim::course::Course;

/// Most segments a hinted projection may examine.
const HINTED_BOUND: usize = (2 * PROJECT_WINDOW_SEGMENTS + 1) * (1 + PROJECT_MAX_SLIDES);

/// Distance between two stations around a loop of length `len`, m.
fn loop_gap(a: f64, b: f64, len: f64) -> f64 {
    let d = (a - b).rem_euclid(len);
    d.min(len - d)
}

/// Random poses near the path: station, offset up to `max_off` m, heading error up to 0.5 rad.
fn poses(c: &Course, seed: u64, count: usize, max_off: f64) -> Vec<(f64, f64, f64, f64, f64)> {
    let mut rng = StdRng::seed_from_u64(seed);
    (0..count)
        .map(|_| {
            let s = rng.random_range(0.0..c.length_m());
            let off = rng.random_range(-max_off..max_off);
            let dh = rng.random_range(-0.5..0.5);
            let p = c.point_at(s);
            let (x, y) = (
                p.x_m - off * p.heading_rad.sin(),
                p.y_m + off * p.heading_rad.cos(),
            );
            (s, off, x, y, p.heading_rad + dh)
        })
        .collect()
}

#[test]
fn hinted_projection_matches_the_global_search_on_munson() {
    let c = Course::builtin("munson").expect("builtin");
    // Offsets up to 10 m: well inside half the 50+ m clearance between distant parts.
    for (s, off, x, y, h) in poses(&c, 7, 2000, 10.0) {
        let hint = s + 2.0; // last step's station, a little off
        let (local, cost) = c.project_counted(x, y, h, Some(hint));
        let (global, gcost) = c.project_counted(x, y, h, None);
        assert!(cost <= HINTED_BOUND, "{cost}");
        assert_eq!(gcost, c.sample_count() - 1, "global examines every segment");
        let ds = loop_gap(local.station_m, global.station_m, c.length_m());
        assert!(
            ds.abs() < 1e-9,
            "station {} vs {}",
            local.station_m,
            global.station_m
        );
        assert!((local.lateral_m - global.lateral_m).abs() < 1e-9);
        // The pose was placed `off` to the left of the centreline at `s`.
        assert!(
            (local.lateral_m - off).abs() < 0.05,
            "{} vs {off}",
            local.lateral_m
        );
        let dst = loop_gap(local.station_m, s, c.length_m());
        assert!(dst.abs() < 0.5, "station {} vs {s}", local.station_m);
    }
}

#[test]
fn hinted_cost_does_not_grow_with_course_length() {
    let short = Course::builtin("circle-50m").expect("builtin");
    let long = Course::builtin("straight-2km").expect("builtin");
    let munson = Course::builtin("munson").expect("builtin");
    let worst = |c: &Course| {
        poses(c, 3, 500, 3.0)
            .into_iter()
            .map(|(s, _, x, y, h)| c.project_counted(x, y, h, Some(s)).1)
            .max()
            .expect("poses")
    };
    let (a, b, m) = (worst(&short), worst(&long), worst(&munson));
    assert!(a <= HINTED_BOUND && b <= HINTED_BOUND && m <= HINTED_BOUND);
    // One window each: the pose is at the hint.
    assert_eq!(a, 2 * PROJECT_WINDOW_SEGMENTS + 1);
    assert_eq!(m, 2 * PROJECT_WINDOW_SEGMENTS + 1);
    // While the global search grows with the length.
    let (_, g_short) = short.project_counted(0.0, 0.0, 0.0, None);
    let (_, g_long) = long.project_counted(0.0, 0.0, 0.0, None);
    assert!(g_long > 5 * g_short);
}

#[test]
fn a_stale_hint_slides_the_window_until_it_finds_the_pose() {
    let c = Course::builtin("straight-2km").expect("builtin");
    // The pose is 40 m ahead of the hint: the window slides forward.
    let (p, cost) = c.project_counted(540.0, 1.0, 0.0, Some(500.0));
    assert!((p.station_m - 540.0).abs() < 1e-9, "{p:?}");
    assert!(cost > 2 * PROJECT_WINDOW_SEGMENTS + 1 && cost <= HINTED_BOUND);
}

#[test]
fn offsets_are_positive_left_and_heading_error_is_pose_minus_path() {
    let c = Course::builtin("straight-2km").expect("builtin");
    let p = c.project(100.3, 2.5, 0.2, Some(100.0));
    assert!((p.station_m - 100.3).abs() < 1e-12);
    assert!((p.lateral_m - 2.5).abs() < 1e-12);
    assert!((p.heading_error_rad - 0.2).abs() < 1e-12);
    let q = c.project(100.0, -1.0, -3.0, Some(100.0));
    assert!((q.lateral_m + 1.0).abs() < 1e-12);
    assert!((q.heading_error_rad + 3.0).abs() < 1e-12);
    // Past the end of an open course: clamped to the finish, distance kept.
    let e = c.project(2003.0, 4.0, 0.0, Some(1999.0));
    assert!((e.station_m - 2000.0).abs() < 1e-12);
    assert!((e.lateral_m - 5.0).abs() < 1e-9);
    // The turn-left circle: inside is left.
    let circle = Course::builtin("circle-50m").expect("builtin");
    let p = circle.project(0.0, 5.0, 0.0, Some(0.0));
    let from_start = p.station_m.min(circle.length_m() - p.station_m);
    assert!(
        (p.lateral_m - 5.0).abs() < 1e-3 && from_start < 0.1,
        "{p:?}"
    );
}

#[test]
fn stations_wrap_on_a_loop_and_clamp_on_an_open_course() {
    let c = Course::builtin("munson").expect("builtin");
    let l = c.length_m();
    let a = c.point_at(-10.0);
    let b = c.point_at(l - 10.0);
    assert!((a.x_m - b.x_m).abs() < 1e-9 && (a.y_m - b.y_m).abs() < 1e-9);
    assert!((a.station_m - (l - 10.0)).abs() < 1e-9);
    // Across the seam the hinted search wraps: a pose 3 m before the start, hint 1 m after it.
    let p = c.point_at(l - 3.0);
    let (q, cost) = c.project_counted(p.x_m, p.y_m, p.heading_rad, Some(1.0));
    assert!((q.station_m - (l - 3.0)).abs() < 1e-6, "{q:?}");
    assert!(cost <= 2 * PROJECT_WINDOW_SEGMENTS + 1);
    let s = Course::builtin("straight-2km").expect("builtin");
    assert_eq!(s.point_at(-5.0).x_m, 0.0);
    assert_eq!(s.point_at(2500.0).x_m, 2000.0);
}

#[test]
fn point_at_interpolates_between_samples() {
    let c = Course::builtin("grade-ramp").expect("builtin");
    let p = c.point_at(400.25);
    assert!((p.x_m - 400.25).abs() < 1e-12);
    assert!((p.z_m - (6.0 + 0.06 * 0.25)).abs() < 1e-12);
    let m = Course::builtin("munson").expect("builtin");
    // Between samples the polyline is within ds^2 / (8 R) of the arc: 3.1 mm at R = 40 m.
    for i in (0..m.sample_count() - 1).step_by(37) {
        let s = m.stations_m()[i] + 0.5;
        let p = m.point_at(s);
        let q = m.project(p.x_m, p.y_m, p.heading_rad, Some(s));
        assert!((q.station_m - s).abs() < 1e-9 && q.lateral_m.abs() < 1e-9);
        assert!(q.heading_error_rad.abs() < 1e-9);
    }
}
