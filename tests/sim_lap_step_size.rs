//! The step-size study behind the laps' default step (`sim::lap::LAP_STEP_S`): Munson laps at
//! that step against the same laps at 2 ms (the step laps took before, itself within 0.07 % of
//! 1 ms in fuel). Fuel may move by at most 0.2 % and the cross-track RMS and maximum by at most
//! 5 %; measured: 0.12 % fuel at 50 km/h, 0.02 % at 30, cross-track within 1.2 %.

use tracksim::course::Course;
use tracksim::sim::lap::{run_lap, LapOptions, LapReport, LAP_STEP_S};
use tracksim::vehicle::model::Vehicle;

/// The reference step, s.
const REFERENCE_STEP_S: f64 = 2e-3;
/// Largest relative change of a lap's fuel between the two steps.
const FUEL_TOL: f64 = 2e-3;
/// Largest relative change of its cross-track RMS and maximum.
const CROSS_TRACK_TOL: f64 = 0.05;

#[test]
fn munson_laps_at_the_default_step_match_the_2_ms_laps() {
    let v = Vehicle::bradley().unwrap();
    let c = Course::builtin("munson").unwrap();
    let lap = |kph: f64, dt: f64| -> LapReport {
        let opts = LapOptions {
            dt_s: dt,
            ..LapOptions::default()
        };
        run_lap(&v, &c, kph, &opts, &mut |_, _, _| {}).unwrap()
    };
    for kph in [30.0, 50.0] {
        let (a, b) = (lap(kph, LAP_STEP_S), lap(kph, REFERENCE_STEP_S));
        assert!(a.completed && b.completed);
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        assert!(
            rel(a.fuel_l, b.fuel_l) < FUEL_TOL,
            "{kph} km/h: fuel {} L at {LAP_STEP_S} s, {} L at 2 ms",
            a.fuel_l,
            b.fuel_l
        );
        assert!(
            rel(a.cross_track_rms_m, b.cross_track_rms_m) < CROSS_TRACK_TOL,
            "{kph} km/h: cross-track RMS {} vs {}",
            a.cross_track_rms_m,
            b.cross_track_rms_m
        );
        assert!(
            rel(a.cross_track_max_m, b.cross_track_max_m) < CROSS_TRACK_TOL,
            "{kph} km/h: cross-track max {} vs {}",
            a.cross_track_max_m,
            b.cross_track_max_m
        );
    }
}
