//! Import paths and bad input: each bad case gets a clear `CourseError` naming the file and the
//! line, point or key, never a panic.

use drivers::path::PathPreview;
use std::f64::consts::PI;
use tracksim::course::{Closure, Course, CourseError, ImportOptions, PointRef};
use tracksim::validate::SpecError;

const HEADER: &str = "easting_m,northing_m,elevation_m\n";

fn csv(body: &str) -> Result<Course, CourseError> {
    Course::from_csv_str(
        "t.csv",
        &format!("# test\n{HEADER}{body}"),
        &ImportOptions::default(),
    )
}

/// A CSV of a circle of radius `r` with `n` points (closed, last point not repeated).
fn circle_csv(r: f64, n: usize) -> String {
    let mut s = String::new();
    for k in 0..n {
        let a = k as f64 / n as f64 * 2.0 * PI;
        s.push_str(&format!("{:.4},{:.4},0\n", r * a.sin(), r - r * a.cos()));
    }
    s
}

fn gpx(body: &str) -> Result<Course, CourseError> {
    let text =
        format!("<?xml version=\"1.0\"?>\n<gpx version=\"1.1\" creator=\"t\">\n{body}</gpx>\n");
    Course::from_gpx_str("t.gpx", &text, &ImportOptions::default())
}

fn trkpts(pts: &[(f64, f64)]) -> String {
    let mut s = String::from("<trk><trkseg>\n");
    for (la, lo) in pts {
        s.push_str(&format!(
            "<trkpt lat=\"{la}\" lon=\"{lo}\"><ele>5</ele></trkpt>\n"
        ));
    }
    s.push_str("</trkseg></trk>\n");
    s
}

/// Points along a line east from (39.47 N, 76.13 W), about 8.6 m apart.
fn line_pts(n: usize) -> Vec<(f64, f64)> {
    (0..n).map(|i| (39.47, -76.13 + i as f64 * 1e-4)).collect()
}

#[test]
fn csv_circle_imports_closed_with_its_curvature() {
    let c = csv(&circle_csv(50.0, 63)).expect("imports");
    assert!(matches!(c.closure(), Closure::Detected { .. }));
    assert!(
        (c.length_m() - 2.0 * PI * 50.0).abs() < 0.5,
        "{}",
        c.length_m()
    );
    let worst = c
        .curvature_per_m()
        .iter()
        .fold(0.0_f64, |m, k| m.max((k - 0.02).abs()));
    assert!(worst < 1e-3, "{worst}");
    assert_eq!(c.source(), "test");
    assert_eq!(c.name(), "t");
}

#[test]
fn csv_of_a_designed_course_round_trips() {
    // The double lane change written at its 1 m samples imports back to the same centreline.
    let d = Course::builtin("double-lane-change").expect("builtin");
    let mut body = String::new();
    for i in 0..d.sample_count() {
        body.push_str(&format!("{},{},{}\n", d.x_m()[i], d.y_m()[i], d.z_m()[i]));
    }
    let c = csv(&body).expect("imports");
    assert!(!c.is_closed());
    assert!((c.length_m() - d.length_m()).abs() < 0.05);
    let mut worst: f64 = 0.0;
    for s in (20..(d.length_m() as usize - 20)).step_by(2) {
        let (a, b) = (c.point_at(s as f64), d.point_at(s as f64));
        worst = worst.max((a.curvature_per_m - b.curvature_per_m).abs());
        assert!(
            (a.y_m - b.y_m).abs() < 0.05,
            "at {s}: {} vs {}",
            a.y_m,
            b.y_m
        );
    }
    assert!(worst < 0.01, "{worst}");
}

#[test]
fn declared_closure_and_direction_option() {
    let text = format!("# closed: false\n{HEADER}{}", circle_csv(50.0, 63));
    let c = Course::from_csv_str("t.csv", &text, &ImportOptions::default()).expect("imports");
    assert_eq!(c.closure(), Closure::Open);
    let opts = ImportOptions {
        closed: Some(true),
        ..ImportOptions::default()
    };
    let c = Course::from_csv_str("t.csv", &text, &opts).expect("imports");
    assert_eq!(c.closure(), Closure::Declared);
    let r = c.reversed();
    assert!(r.curvature_per_m().iter().all(|&k| (k + 0.02).abs() < 1e-3));
}

#[test]
fn load_chooses_the_format_by_extension() {
    assert!(Course::load("courses/munson.toml")
        .expect("toml")
        .is_closed());
    assert!(Course::load("courses/gps/munson-sparse.gpx")
        .expect("gpx")
        .is_closed());
    let e = Course::load("courses/munson.txt").unwrap_err();
    assert!(matches!(e, CourseError::UnknownFormat { .. }), "{e}");
    let e = Course::load("courses/missing.csv").unwrap_err();
    assert!(matches!(e, CourseError::Io { .. }), "{e}");
    assert!(e.to_string().contains("courses/missing.csv"));
}

// ---- bad input, one test per case ----

#[test]
fn empty_csv_file() {
    let e = Course::from_csv_str("e.csv", "", &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, CourseError::Empty { .. }), "{e}");
    assert!(e.to_string().starts_with("e.csv:"), "{e}");
    // A header and comments but no points is empty too.
    let e = Course::from_csv_str(
        "e.csv",
        &format!("# x\n{HEADER}"),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(matches!(e, CourseError::Empty { .. }), "{e}");
}

#[test]
fn empty_gpx_track() {
    let e = gpx("<trk><trkseg></trkseg></trk>\n").unwrap_err();
    assert!(matches!(e, CourseError::NoTrack { .. }), "{e}");
}

#[test]
fn one_point() {
    let e = csv("1,2,3\n").unwrap_err();
    assert!(
        matches!(e, CourseError::TooFewPoints { found: 1, .. }),
        "{e}"
    );
}

#[test]
fn repeated_points_are_dropped() {
    // Every point twice: same course as once.
    let once = circle_csv(50.0, 63);
    let twice: String = once.lines().flat_map(|l| [l, "\n", l, "\n"]).collect();
    let a = csv(&once).expect("once");
    let b = csv(&twice).expect("twice");
    assert_eq!(a.sample_count(), b.sample_count());
    for (x, y) in a.x_m().iter().zip(b.x_m()) {
        assert!((x - y).abs() < 1e-6);
    }
}

#[test]
fn all_points_coincide() {
    let e = csv("5,5,1\n5,5,1\n5,5,2\n5,5,1\n").unwrap_err();
    match &e {
        CourseError::AllPointsCoincide { count, x_m, .. } => {
            assert_eq!((*count, *x_m), (4, 5.0));
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("coincide"), "{e}");
}

#[test]
fn nan_field_names_its_line_and_column() {
    let e = csv("0,0,0\n1,0,0\n2,NaN,0\n3,0,0\n").unwrap_err();
    match &e {
        CourseError::BadNumber { at, field, .. } => {
            assert_eq!(*at, PointRef::Line(5));
            assert_eq!(field, "northing_m");
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().starts_with("t.csv: line 5:"), "{e}");
}

#[test]
fn non_numeric_field_names_its_line() {
    let e = csv("0,0,0\n1,0,0\n# a comment\n2,0,high\n").unwrap_err();
    match &e {
        CourseError::BadNumber {
            at, field, value, ..
        } => {
            assert_eq!(*at, PointRef::Line(6));
            assert_eq!((field.as_str(), value.as_str()), ("elevation_m", "high"));
        }
        other => panic!("{other}"),
    }
}

#[test]
fn short_record_names_its_line() {
    let e = csv("0,0,0\n1,0\n").unwrap_err();
    match &e {
        CourseError::Csv { at, message, .. } => {
            assert_eq!(*at, PointRef::Line(4));
            assert!(message.contains("expected 3 fields"), "{message}");
        }
        other => panic!("{other}"),
    }
}

#[test]
fn missing_header() {
    let e = Course::from_csv_str(
        "h.csv",
        "# src\n0,0,0\n1,0,0\n2,0,0\n",
        &ImportOptions::default(),
    )
    .unwrap_err();
    match &e {
        CourseError::MissingHeader { at, found, .. } => {
            assert_eq!(*at, PointRef::Line(2));
            assert_eq!(found, "0,0,0");
        }
        other => panic!("{other}"),
    }
    assert!(
        e.to_string().contains("easting_m,northing_m,elevation_m"),
        "{e}"
    );
}

#[test]
fn latitude_out_of_range_names_the_point_and_line() {
    let mut pts = line_pts(5);
    pts[3].0 = 91.5;
    let e = gpx(&trkpts(&pts)).unwrap_err();
    match &e {
        CourseError::LatitudeOutOfRange { at, value, .. } => {
            assert_eq!(*value, 91.5);
            assert_eq!(
                *at,
                PointRef::TrackPoint {
                    index: 3,
                    line: Some(7)
                }
            );
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("track point 3 (line 7)"), "{e}");
}

#[test]
fn gpx_non_numeric_longitude() {
    let text = trkpts(&line_pts(4)).replacen("lon=\"-76.13\"", "lon=\"west\"", 1);
    assert!(text.contains("west"));
    let e = gpx(&text).unwrap_err();
    assert!(
        matches!(&e, CourseError::BadNumber { field, .. } if field == "longitude"),
        "{e}"
    );
}

#[test]
fn gpx_without_a_track() {
    let e = gpx("<wpt lat=\"39.47\" lon=\"-76.13\"></wpt>\n").unwrap_err();
    match &e {
        CourseError::NoTrack { waypoints, .. } => assert_eq!(*waypoints, 1),
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("no track"), "{e}");
}

#[test]
fn gpx_malformed_xml_names_the_line() {
    let text = "<?xml version=\"1.0\"?>\n<gpx version=\"1.1\">\n<trk><trkseg>\n<trkpt lat=\"1\" lon=\"2\"></trkseg>\n</gpx>\n";
    let e = Course::from_gpx_str("m.gpx", text, &ImportOptions::default()).unwrap_err();
    match &e {
        CourseError::Gpx { at, .. } => assert_eq!(*at, Some(PointRef::Line(4))),
        other => panic!("{other}"),
    }
}

#[test]
fn gpx_partly_missing_elevation() {
    let text = trkpts(&line_pts(5)).replacen("<ele>5</ele>", "", 1);
    let e = gpx(&text).unwrap_err();
    assert!(
        matches!(
            &e,
            CourseError::MissingElevation {
                at: PointRef::TrackPoint { index: 0, .. },
                ..
            }
        ),
        "{e}"
    );
    // None at all is a level course.
    let level = gpx(&trkpts(&line_pts(6)).replace("<ele>5</ele>", "")).expect("level");
    assert!(level.z_m().iter().all(|&z| z == 0.0));
    assert!(level.source().contains("level"));
}

#[test]
fn course_that_folds_back_on_itself() {
    // 200 m east, then straight back west 100 m, 1 m to the side.
    let mut body = String::new();
    for i in 0..=20 {
        body.push_str(&format!("{},0,0\n", i * 10));
    }
    for i in (10..20).rev() {
        body.push_str(&format!("{},1,0\n", i * 10));
    }
    let e = csv(&body).unwrap_err();
    match &e {
        CourseError::FoldsBack { at, angle_deg, .. } => {
            assert_eq!(*at, PointRef::Line(23), "the point at x = 200 m");
            assert!(*angle_deg > 170.0);
        }
        other => panic!("{other}"),
    }
}

#[test]
fn course_that_crosses_itself() {
    // A loop shaped like the letter alpha: east, then up and back across the first leg.
    let mut pts: Vec<(f64, f64)> = (0..=20).map(|i| (i as f64 * 10.0, 0.0)).collect();
    for k in 1..=24 {
        let a = k as f64 / 24.0 * 1.5 * PI;
        pts.push((200.0 + 50.0 * a.sin(), 50.0 - 50.0 * a.cos()));
    }
    let (x0, y0) = *pts.last().expect("pts");
    for k in 1..=15 {
        pts.push((x0, y0 - k as f64 * 10.0));
    }
    let body: String = pts.iter().map(|(x, y)| format!("{x},{y},0\n")).collect();
    let e = csv(&body).unwrap_err();
    match &e {
        CourseError::SelfIntersects {
            at_a, at_b, x_m, ..
        } => {
            assert!(matches!(at_a, PointRef::Line(_)) && matches!(at_b, PointRef::Line(_)));
            assert!((x_m - 150.0).abs() < 2.0, "crossing at x {x_m}");
        }
        other => panic!("{other}"),
    }
    assert!(e.to_string().contains("crosses itself"), "{e}");
    // The same points are accepted when crossings are allowed.
    let opts = ImportOptions {
        allow_crossings: true,
        ..ImportOptions::default()
    };
    assert!(Course::from_csv_str("t.csv", &format!("{HEADER}{body}"), &opts).is_ok());
}

// ---- segment spec (TOML) errors name the key ----

fn toml_err(text: &str) -> SpecError {
    match Course::from_toml_str("s.toml", text).unwrap_err() {
        CourseError::Spec(e) => e,
        other => panic!("{other}"),
    }
}

fn invalid_key(e: &SpecError) -> &str {
    match e {
        SpecError::Invalid { key, .. } => key,
        SpecError::Parse { message, .. } => panic!("parse error: {message}"),
    }
}

const HEAD: &str = "name = \"x\"\nsource = \"test\"\nclosed = false\n";

#[test]
fn toml_negative_radius_names_the_key() {
    let e = toml_err(&format!(
        "{HEAD}[[segment]]\ntype = \"straight\"\nlength_m = 10.0\n[[segment]]\ntype = \"arc\"\nradius_m = -5.0\nangle_deg = 90.0\n"
    ));
    assert_eq!(invalid_key(&e), "segment[1].radius_m");
    assert!(
        e.to_string()
            .starts_with("s.toml: key `segment[1].radius_m`"),
        "{e}"
    );
}

#[test]
fn toml_unknown_segment_type() {
    let e = toml_err(&format!(
        "{HEAD}[[segment]]\ntype = \"spiral\"\nlength_m = 1.0\n"
    ));
    assert_eq!(invalid_key(&e), "segment[0].type");
}

#[test]
fn toml_key_that_does_not_apply() {
    let e = toml_err(&format!(
        "{HEAD}[[segment]]\ntype = \"straight\"\nlength_m = 10.0\nradius_m = 4.0\n"
    ));
    assert_eq!(invalid_key(&e), "segment[0].radius_m");
}

#[test]
fn toml_misspelt_key_is_a_parse_error_with_its_line() {
    let e = toml_err(&format!(
        "{HEAD}[[segment]]\ntype = \"straight\"\nlenght_m = 10.0\n"
    ));
    match &e {
        SpecError::Parse { message, .. } => {
            assert!(
                message.contains("lenght_m") && message.contains("line 6"),
                "{message}"
            );
        }
        other => panic!("{other}"),
    }
}

#[test]
fn toml_loop_that_does_not_close() {
    let e = toml_err(
        "name = \"x\"\nsource = \"t\"\nclosed = true\n[[segment]]\ntype = \"arc\"\nradius_m = 50.0\nangle_deg = 350.0\n",
    );
    assert_eq!(invalid_key(&e), "closed");
    assert!(e.to_string().contains("from the start"), "{e}");
}

#[test]
fn toml_closure_solve_with_unknown_straight() {
    let e = toml_err(
        "name = \"x\"\nsource = \"t\"\nclosed = true\n[closure]\nsolve = [\"S9\"]\n[[segment]]\nname = \"S1\"\ntype = \"straight\"\nlength_m = 10.0\n",
    );
    assert_eq!(invalid_key(&e), "closure.solve");
    assert!(e.to_string().contains("S9"), "{e}");
}

#[test]
fn toml_clothoid_longer_than_its_turn() {
    let e = toml_err(&format!(
        "{HEAD}[[segment]]\ntype = \"turn\"\nradius_m = 40.0\nangle_deg = 10.0\nclothoid_m = 20.0\n"
    ));
    assert_eq!(invalid_key(&e), "segment[0].clothoid_m");
}

#[test]
fn toml_grades_and_elevation_table_together() {
    let e = toml_err(&format!(
        "{HEAD}[[segment]]\ntype = \"straight\"\nlength_m = 10.0\ngrade_pct = 2.0\n[elevation]\nprofile = [[0.0, 0.0], [10.0, 1.0]]\n"
    ));
    assert_eq!(invalid_key(&e), "segment[0].grade_pct");
}

#[test]
fn toml_loop_that_climbs_net() {
    let e = toml_err(
        "name = \"x\"\nsource = \"t\"\nclosed = true\n[[segment]]\ntype = \"arc\"\nradius_m = 50.0\nangle_deg = 360.0\ngrade_pct = 1.0\n",
    );
    assert_eq!(invalid_key(&e), "elevation");
}

#[test]
fn toml_drive_direction_on_a_figure_eight() {
    let text = std::fs::read_to_string("courses/figure-eight.toml").expect("file");
    let e = toml_err(&text.replace("closed = true", "closed = true\ndrive_direction = \"cw\""));
    assert_eq!(invalid_key(&e), "drive_direction");
}

#[test]
fn stray_point_far_away_is_too_long_not_a_memory_blow_up() {
    let e = csv("0,0,0\n10,0,0\n2000000,0,0\n20,0,0\n").unwrap_err();
    assert!(matches!(e, CourseError::TooLong { .. }), "{e}");
    let e = toml_err_or_course(&format!(
        "{HEAD}[[segment]]\ntype = \"arc\"\nradius_m = 1e300\nangle_deg = 90.0\n"
    ));
    assert!(matches!(e, CourseError::TooLong { .. }), "{e}");
}

fn toml_err_or_course(text: &str) -> CourseError {
    Course::from_toml_str("s.toml", text).unwrap_err()
}
