//! Dynamic laps with the PID path follower: Munson at every target from 15 to 50 km/h, every
//! test course, and the synthetic GPS tracks.

use tracksim::course::Course;
use tracksim::sim::lap::{run_lap, LapOptions, LapReport};
use tracksim::vehicle::model::Vehicle;

fn lap(course: &Course, kph: f64) -> LapReport {
    let v = Vehicle::bradley().unwrap();
    run_lap(&v, course, kph, &LapOptions::default(), &mut |_, _, _| {}).unwrap()
}

#[test]
fn munson_laps_complete_at_every_target_from_15_to_50_kph() {
    let c = Course::builtin("munson").unwrap();
    for kph in [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0] {
        let r = lap(&c, kph);
        assert!(r.completed, "{kph} km/h: {r:?}");
        assert!((r.distance_m - c.length_m()).abs() < 1.0);
        assert!(
            r.cross_track_max_m <= 1.0,
            "{kph} km/h: max {}",
            r.cross_track_max_m
        );
        // the limits: RMS at most 0.3 m, maximum at most 1.0 m (above)
        assert!(
            r.cross_track_rms_m <= 0.3,
            "{kph} km/h: RMS {}",
            r.cross_track_rms_m
        );
        assert!(
            r.avg_speed_kph <= kph + 0.05,
            "never above the target on average"
        );
        assert!(r.audit.closure_error.abs() < 0.005);
    }
}

#[test]
fn every_test_course_completes() {
    for name in Course::builtin_names() {
        let c = Course::builtin(name).unwrap();
        let r = lap(&c, 20.0);
        assert!(r.completed, "{name}: {r:?}");
        assert!(
            r.cross_track_max_m <= 1.0,
            "{name}: max {}",
            r.cross_track_max_m
        );
    }
}

#[test]
fn sparse_and_noisy_gps_tracks_are_driven() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/courses/gps/");
    for f in ["munson-1hz.gpx", "munson-sparse.gpx", "munson-noisy.gpx"] {
        let c = Course::load(format!("{dir}{f}")).unwrap();
        let r = lap(&c, 30.0);
        assert!(r.completed, "{f}: {r:?}");
        assert!(
            r.cross_track_max_m <= 1.0,
            "{f}: max {}",
            r.cross_track_max_m
        );
    }
}
