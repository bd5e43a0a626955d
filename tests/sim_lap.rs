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

/// Regression: Munson at 30 km/h used 132.7 L/100 km between 110.3 at 25 and 113.8 at 35. The
/// speed-loop gains came from a level-ground relay test that saw only the top-ratio (governor)
/// regime (Ku 7.4); on the loop's climbs the ratio loop is active with a 4x lower ultimate gain,
/// and the too-high gains drove a throttle/brake limit cycle. Tuning now keeps the least Ku over
/// level and mild climbs (`tune::robust_speed_loop_gains`).
#[test]
fn no_fuel_bump_at_30_kph_from_a_speed_loop_limit_cycle() {
    let c = Course::builtin("munson").unwrap();
    let v = Vehicle::bradley().unwrap();
    let mut fuel = Vec::new();
    for kph in [25.0, 30.0, 35.0] {
        let r = run_lap(&v, &c, kph, &LapOptions::default(), &mut |_, _, _| {}).unwrap();
        // The driver changes pedals before turns and at the hill (a handful a lap); the limit
        // cycle swung between throttle and brake every few seconds all lap. (The share of steps
        // braking is no measure on the calibrated course: its hill descends at up to 20 %, and
        // holding 25 km/h there takes the brake on about a tenth of the lap.)
        assert!(
            r.pedal_crossings < 30,
            "{kph} km/h: {} throttle/brake crossings",
            r.pedal_crossings
        );
        fuel.push(r.fuel_l_per_100km);
    }
    assert!(
        fuel[1] <= 1.05 * fuel[0].max(fuel[2]),
        "L/100 km at 25/30/35 km/h: {fuel:?}"
    );
}

/// Throttle/brake crossings over the measured lap (`LapReport::pedal_crossings`, counted at
/// every driver update: the 50 Hz recording would alias a chatter at the driver's 50 Hz Nyquist
/// rate into a steady brake).
fn pedal_crossings(v: &Vehicle, course: &Course, kph: f64, opts: &LapOptions) -> usize {
    let r = run_lap(v, course, kph, opts, &mut |_, _, _| {}).unwrap();
    assert!(r.completed, "{kph} km/h: {r:?}");
    r.pedal_crossings
}

/// Regression: with an unfiltered derivative, the speed loop's D term had a gain of `Td / dt` =
/// 38 Kp at the driver's 50 Hz Nyquist rate against an instantaneous brake, and on the Munson
/// descents at 45-50 km/h the pedals alternated full throttle / brake every 10 ms (840 and 6,000
/// crossings over a 45 km/h run, run-in included, on the embedded and the calibrated set; 210 in
/// the embedded set's measured 50 km/h lap; 1.1 L of a 5 L calibrated lap in the brakes). The
/// filtered derivative (`drivers::pid`, N = 10) leaves a handful of deliberate crossings.
#[test]
fn the_speed_loop_does_not_chatter_between_throttle_and_brake_on_descents() {
    const MAX_CROSSINGS: usize = 50;
    let v = Vehicle::bradley().unwrap();
    let munson = Course::builtin("munson").unwrap();
    for kph in [45.0, 50.0] {
        let n = pedal_crossings(&v, &munson, kph, &LapOptions::default());
        assert!(n < MAX_CROSSINGS, "embedded set, {kph} km/h: {n} crossings");
    }
    let root = env!("CARGO_MANIFEST_DIR");
    let text = std::fs::read_to_string(format!("{root}/vehicles/bradley-m2a2.toml")).unwrap();
    let cal = Vehicle::load("vehicles/bradley-m2a2.toml", &text).unwrap();
    let course = Course::load(format!("{root}/courses/munson.toml")).unwrap();
    let driver = tracksim::sim::files::driver_file::DriverFile::load(format!(
        "{root}/drivers/pid-follower.toml"
    ))
    .unwrap();
    let opts = LapOptions {
        driver: std::sync::Arc::new(driver),
        ..LapOptions::default()
    };
    let n = pedal_crossings(&cal, &course, 45.0, &opts);
    assert!(n < MAX_CROSSINGS, "calibrated set, 45 km/h: {n} crossings");
}
