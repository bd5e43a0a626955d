//! The built-in courses: the Munson stand-in's contract (2430 m closed loop, 12 turns, design
//! radii that allow ~40 km/h at 0.3 g and design gradients, both scaled by the file's
//! `[calibration]` against Table 1, clockwise), and each test course's defining geometry.

use drivers::path::{wrap_angle, PathPreview};
use std::f64::consts::{PI, TAU};
use tracksim::course::design::{report, CLOSURE_TOL_M};
use tracksim::course::{Course, CourseError, Direction};
use tracksim::units::G;

/// Lateral acceleration of the reference lap: 0.30 g [@est-reference-turn-accel].
const REFERENCE_LATERAL_ACCEL_G: f64 = 0.30;

/// A value of the Munson file's `[calibration]` table (the scales `tracksim calibrate` fitted
/// to Table 1's speed columns; the built-in course applies them to the design).
fn munson_calibration(key: &str) -> f64 {
    let text = std::fs::read_to_string("courses/munson.toml").expect("file");
    let spec: toml::Value = toml::from_str(&text).expect("toml");
    spec["calibration"][key].as_float().expect(key)
}

#[test]
fn every_builtin_loads_with_a_provenance_text() {
    for name in Course::builtin_names() {
        let c = Course::builtin(name).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(c.name(), name);
        assert!(c.source().len() > 80, "{name} needs a source text");
        // at most 1 m (to rounding: a 2430 m loop over 2430 spacings may come out 2e-16 over)
        assert!(
            c.spacing_m() <= 1.0 + 1e-12 && c.spacing_m() > 0.99,
            "{name}: {}",
            c.spacing_m()
        );
        assert_eq!(c.curvature_per_m().len(), c.sample_count());
        assert_eq!(c.grade().len(), c.sample_count());
    }
    let e = Course::builtin("nope").unwrap_err();
    assert!(matches!(e, CourseError::UnknownBuiltin { .. }));
    assert!(e.to_string().contains("munson"), "{e}");
}

#[test]
fn munson_is_a_closed_2430_m_loop_closing_within_a_centimetre() {
    let text = std::fs::read_to_string("courses/munson.toml").expect("file");
    let r = report("courses/munson.toml", &text).expect("builds");
    assert!(r.closure_gap_m < CLOSURE_TOL_M, "gap {}", r.closure_gap_m);
    assert!(
        r.closure_gap_m < 1e-6,
        "the solve is exact: gap {}",
        r.closure_gap_m
    );
    assert!((r.length_m - 2430.0).abs() < 1e-9);
    assert!(
        (r.total_turning_rad - TAU).abs() < 1e-9,
        "designed CCW, +360 degrees"
    );
    // The file's straights are the solution: the solve only absorbs rounding.
    let spec: toml::Value = toml::from_str(&text).expect("toml");
    let segs = spec["segment"].as_array().expect("segments");
    let stated: Vec<f64> = segs
        .iter()
        .filter(|s| s["type"].as_str() == Some("straight"))
        .map(|s| s["length_m"].as_float().expect("length"))
        .collect();
    assert_eq!(stated.len(), 12);
    for ((label, solved), st) in r.straights.iter().zip(&stated) {
        assert!(
            (solved - st).abs() < 0.01,
            "{label}: file {st}, solved {solved}"
        );
    }
    let c = Course::builtin("munson").expect("builds");
    assert!(c.is_closed());
    assert!((c.length_m() - 2430.0).abs() < 1e-9);
    assert_eq!(c.sample_count(), 2431);
    assert!((c.spacing_m() - 1.0).abs() < 1e-12);
}

#[test]
fn munson_has_twelve_turns_none_slower_than_about_40_kph() {
    let c = Course::builtin("munson").expect("builds");
    let st = c.stats();
    assert_eq!(st.turn_count(), 12, "{:#?}", st.turns);
    // Design radii from 40 m: sqrt(0.3 g R) >= 39 km/h ([@est-munson-radii]: R ~ 40-45 m for ~40 km/h); the
    // calibration scales every radius by radius_scale.
    let scale = munson_calibration("radius_scale");
    assert!(
        (st.min_radius_m - 40.0 * scale).abs() < 1e-9,
        "{} vs 40 m x {scale}",
        st.min_radius_m
    );
    let v_kph = (REFERENCE_LATERAL_ACCEL_G * G * st.min_radius_m / scale).sqrt() * 3.6;
    assert!((38.5..41.5).contains(&v_kph), "{v_kph}");
    // Four switchbacks of 150-160 degrees, alternating hands in pairs.
    let big: Vec<f64> = st
        .turns
        .iter()
        .filter(|t| t.angle_rad.abs() > 140f64.to_radians())
        .map(|t| t.angle_rad)
        .collect();
    assert_eq!(big.len(), 4, "{big:?}");
    assert!(big[0] * big[1] < 0.0 && big[2] * big[3] < 0.0);
    // Detected turn angles add up to the loop's -360 degrees less the gentle clothoid tails.
    let sum: f64 = st.turns.iter().map(|t| t.angle_rad).sum();
    assert!(
        (sum + TAU).abs() < 5f64.to_radians(),
        "{}",
        sum.to_degrees()
    );
}

#[test]
fn munson_is_driven_clockwise_with_gradients_and_does_not_cross_itself() {
    let c = Course::builtin("munson").expect("builds");
    assert_eq!(c.direction(), Direction::Cw);
    assert!((c.stats().total_turning_rad + TAU).abs() < 1e-9);
    let st = c.stats();
    // The profile's harmonics (+-1.7 %, [@est-munson-elevation]) plus the 4.71 % hill, and the elevation, all times the
    // calibrated grade_scale.
    let k = munson_calibration("grade_scale");
    assert!(
        st.max_grade > 0.03 * k && st.max_grade < 0.07 * k,
        "{} (grade_scale {k})",
        st.max_grade
    );
    assert!(
        st.min_grade < -0.03 * k && st.min_grade > -0.07 * k,
        "{} (grade_scale {k})",
        st.min_grade
    );
    assert!(
        st.elevation_range_m > 5.0 * k && st.elevation_range_m < 20.0 * k,
        "{}",
        st.elevation_range_m
    );
    // Elevation and grade agree: integrating the grade returns the elevation change.
    let ds = c.spacing_m();
    let g = c.grade();
    let climb: f64 = g.windows(2).map(|w| 0.5 * (w[0] + w[1]) * ds).sum();
    assert!(climb.abs() < 1e-3, "a loop climbs 0 net, found {climb}");
    for i in (0..c.sample_count() - 1).step_by(97) {
        let dz = c.z_m()[i + 1] - c.z_m()[i];
        assert!((dz / ds - 0.5 * (g[i] + g[i + 1])).abs() < 1e-4, "at {i}");
    }
    // Parts of the loop more than 150 m apart along it stay well apart (a 3.3 m wide vehicle).
    let (d, sa, sb) = c.min_clearance_m(150.0);
    assert!(d > 50.0, "clearance {d} m between stations {sa} and {sb}");
    // The seam: the last sample repeats the first; the one before is one spacing away.
    let n = c.sample_count() - 1;
    assert_eq!((c.x_m()[n], c.y_m()[n]), (c.x_m()[0], c.y_m()[0]));
    let d1 = (c.x_m()[n - 1] - c.x_m()[0]).hypot(c.y_m()[n - 1] - c.y_m()[0]);
    assert!((d1 - ds).abs() < 1e-3, "{d1}");
}

#[test]
fn reversing_munson_flips_curvature_and_grade_at_the_same_place() {
    let cw = Course::builtin("munson").expect("builds");
    let ccw = cw.reversed();
    assert_eq!(ccw.direction(), Direction::Ccw);
    assert!(ccw.is_reversed());
    assert_eq!(ccw.stats().turn_count(), 12);
    let len = cw.length_m();
    for s in [13.0, 400.5, 1234.0, 2001.25] {
        let a = cw.point_at(s);
        let b = ccw.point_at(len - s);
        assert!((a.x_m - b.x_m).abs() < 1e-9 && (a.y_m - b.y_m).abs() < 1e-9);
        assert!((a.curvature_per_m + b.curvature_per_m).abs() < 1e-12);
        assert!((a.grade + b.grade).abs() < 1e-12);
        assert!(
            // opposite headings: the wrapped difference is +pi or -pi
            (wrap_angle(a.heading_rad - b.heading_rad).abs() - PI).abs() < 1e-9,
            "at {s} m: {} vs {}",
            a.heading_rad,
            b.heading_rad
        );
    }
    let back = ccw.reversed();
    for (a, b) in back.curvature_per_m().iter().zip(cw.curvature_per_m()) {
        assert_eq!(a, b);
    }
}

#[test]
fn circle_has_constant_curvature_and_its_length() {
    let c = Course::builtin("circle-50m").expect("builds");
    assert!(c.is_closed());
    assert!((c.length_m() - 2.0 * PI * 50.0).abs() < 1e-9);
    assert!(c.curvature_per_m().iter().all(|k| (k - 0.02).abs() < 1e-12));
    for (x, y) in c.x_m().iter().zip(c.y_m()) {
        assert!((x.hypot(y - 50.0) - 50.0).abs() < 1e-9);
    }
    assert_eq!(c.stats().turn_count(), 1);
    assert_eq!(c.direction(), Direction::Ccw);
}

#[test]
fn figure_eight_touches_itself_and_needs_to_say_so() {
    let c = Course::builtin("figure-eight").expect("builds");
    assert!(c.is_closed());
    assert!(c.stats().total_turning_rad.abs() < 1e-9);
    assert_eq!(c.direction(), Direction::Neither);
    assert_eq!(c.stats().turn_count(), 2);
    assert!((c.length_m() - 4.0 * PI * 30.0).abs() < 1e-9);
    let text = std::fs::read_to_string("courses/figure-eight.toml").expect("file");
    let strict = text.replace("allow_crossings = true", "allow_crossings = false");
    let e = Course::from_toml_str("fig.toml", &strict).unwrap_err();
    assert!(matches!(e, CourseError::SelfIntersects { .. }), "{e}");
    assert!(e.to_string().contains("allow_crossings"), "{e}");
}

#[test]
fn grade_ramp_climbs_twelve_metres_at_six_percent() {
    let c = Course::builtin("grade-ramp").expect("builds");
    assert!(!c.is_closed());
    assert!((c.length_m() - 800.0).abs() < 1e-9);
    assert!((c.z_m()[c.sample_count() - 1] - 12.0).abs() < 1e-9);
    assert!((c.point_at(400.0).grade - 0.06).abs() < 1e-12);
    assert!(c.point_at(150.0).grade.abs() < 1e-12);
    assert!(c.point_at(650.0).grade.abs() < 1e-12);
    assert!((c.point_at(400.0).z_m - 6.0).abs() < 1e-9);
    assert!((c.stats().max_grade - 0.06).abs() < 1e-12);
    assert_eq!(c.stats().turn_count(), 0);
}

#[test]
fn straight_is_straight() {
    let c = Course::builtin("straight-2km").expect("builds");
    assert!(!c.is_closed());
    assert_eq!(c.sample_count(), 2001);
    assert!(c.curvature_per_m().iter().all(|&k| k == 0.0));
    assert!(c.y_m().iter().all(|&y| y.abs() < 1e-12));
    assert!(c.stats().min_radius_m.is_infinite());
    assert_eq!(c.direction(), Direction::Neither);
}

#[test]
fn double_lane_change_ends_in_lane_c_heading_straight() {
    let c = Course::builtin("double-lane-change").expect("builds");
    assert!(!c.is_closed());
    let end = c.point_at(c.length_m());
    // Lane C centre is 0.33 m left of lane A's (ISO 3888-1 via Chrono, see the file).
    assert!((end.y_m - 0.33).abs() < 1e-6, "{end:?}");
    assert!(end.heading_rad.abs() < 1e-9);
    // In lane B (between the changes) the path is 5.605 m left and straight.
    let b = c.point_at(100.0 + 15.0 + 30.0 + 12.5);
    assert!(
        (b.y_m - 5.605).abs() < 1e-6 && b.curvature_per_m.abs() < 1e-12,
        "{b:?}"
    );
    // Curvature is continuous (clothoids): no step larger than one sample's ramp.
    let k = c.curvature_per_m();
    let max_step = k
        .windows(2)
        .fold(0.0_f64, |m, w| m.max((w[1] - w[0]).abs()));
    assert!(max_step < 0.02, "{max_step}");
    assert!(c.stats().min_radius_m > 10.0 && c.stats().min_radius_m < 30.0);
}
