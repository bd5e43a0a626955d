//! The committed calibration (calibration/, written by `tracksim calibrate`): its files load,
//! carry "calibrated:" next to every fitted value, and still reproduce the fitted Table 1
//! columns with today's model (so a model change that invalidates the fit is noticed).

use tracksim::calib::{summary, Column};
use tracksim::course::Course;
use tracksim::quasi::paper::table1;
use tracksim::quasi::{quasi_table, QuasiModel, Start};
use tracksim::vehicle::model::Vehicle;

const VEHICLE: &str = include_str!("../calibration/bradley-m2a2.toml");
const COURSE: &str = include_str!("../calibration/munson.toml");

#[test]
fn calibrated_files_mark_every_fitted_value() {
    for key in ["constant_power_w", "c_rr0_pct", "c_rr_slope_pct_per_kph"] {
        let line = VEHICLE.lines().find(|l| l.starts_with(key)).unwrap();
        assert!(line.contains("# calibrated: against Table 1"), "{line}");
        assert!(
            line.contains("prior:"),
            "the estimate it replaced stays readable: {line}"
        );
    }
    for key in ["grade_scale", "radius_scale"] {
        let line = COURSE.lines().find(|l| l.starts_with(key)).unwrap();
        assert!(line.contains("# calibrated: against Table 1"), "{line}");
    }
}

#[test]
fn the_calibration_still_fits_table1_speeds_and_fuel() {
    let v = Vehicle::load("calibration/bradley-m2a2.toml", VEHICLE).unwrap();
    let course = Course::from_toml_str("calibration/munson.toml", COURSE).unwrap();
    let surface = v.surface(&v.default_surface).unwrap();
    let paper = table1();
    let targets: Vec<f64> = paper.iter().map(|r| r.target_kph).collect();
    let m = QuasiModel::for_targets(&v, &surface, &course, &targets, 2).unwrap();
    let t = quasi_table(&m, &course, &targets, Start::Standing).unwrap();
    let e = summary(&t.rows, &paper);
    // fitted columns: the 2 % target on both average speeds is met
    assert!(e.no_steer_speed_max_pct < 2.0, "{e:?}");
    assert!(e.steer_speed_max_pct < 2.0, "{e:?}");
    // fitted W/O-steer fuel: 4.4 % at the fit, above the 3 % target; guard against regressions
    assert!(e.no_steer_fuel_max_pct < 5.0, "{e:?}");
    let fuel = tracksim::calib::fit::column_errors(&t.rows, &paper, Column::NoSteerFuel);
    let rms = (fuel.iter().map(|x| x * x).sum::<f64>() / fuel.len() as f64).sqrt();
    assert!(rms < 0.03, "W/O-steer fuel RMS error {rms}");
}

#[test]
fn the_calibrated_driver_file_holds_the_relay_tests_of_the_calibrated_vehicle() {
    // The speed-loop gains depend on the resistances and the accessory load the fit changed, so
    // `tracksim calibrate` reruns the relay tests on the calibrated vehicle; the committed file
    // must still be what they measure (a model change that moves them is noticed here).
    let text = include_str!("../calibration/pid-follower.toml");
    let d =
        tracksim::sim::files::driver_file::DriverFile::parse("calibration/pid-follower.toml", text)
            .unwrap();
    let v = Vehicle::load("calibration/bradley-m2a2.toml", VEHICLE).unwrap();
    let speeds: Vec<f64> = d.schedule.iter().map(|p| p.speed_kph).collect();
    assert_eq!(speeds, [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0]);
    let dt = tracksim::sim::lap::LapOptions::default().dt_s;
    let measured = tracksim::analysis::tune::tune_schedule(&v, &speeds, dt, 2).unwrap();
    for (m, f) in measured.iter().zip(&d.schedule) {
        assert_eq!(
            (m.ku, m.tu, m.bias_throttle),
            (f.ku, f.tu, f.bias_throttle),
            "{} km/h",
            f.speed_kph
        );
    }
}

#[test]
fn the_embedded_vehicle_course_and_driver_are_the_committed_calibration() {
    // `tracksim calibrate --in-place` wrote the fit into vehicles/ and courses/, and the driver
    // file was retuned on the result (`tracksim tune`, same speeds and rule): the defaults a
    // bare run uses are the calibration, not a copy that can drift from it.
    assert_eq!(
        tracksim::vehicle::BRADLEY_M2A2_TOML,
        VEHICLE,
        "vehicles/bradley-m2a2.toml differs from calibration/bradley-m2a2.toml"
    );
    assert_eq!(
        include_str!("../courses/munson.toml"),
        COURSE,
        "courses/munson.toml differs from calibration/munson.toml"
    );
    // the driver files differ only in the tune command of their header (`--vehicle FILE`)
    let body = |t: &'static str| -> Vec<&'static str> {
        t.lines()
            .filter(|l| !l.starts_with("#   tracksim"))
            .collect()
    };
    assert_eq!(
        body(tracksim::sim::files::driver_file::PID_FOLLOWER_TOML),
        body(include_str!("../calibration/pid-follower.toml"))
    );
}
