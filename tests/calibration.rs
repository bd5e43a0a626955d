//! The committed calibration: `tracksim calibrate --in-place` wrote the fit into
//! vehicles/bradley-m2a2.toml and courses/munson.toml, calibration/fit-report.md is its report,
//! calibration/prior.toml the estimate set it started from, and drivers/pid-follower.toml was
//! retuned on the result. The files carry "calibrated:" next to every fitted value, hold the
//! report's fitted values (one copy of each), and still reproduce the fitted Table 1 columns with
//! today's model (so a model change that invalidates the fit is noticed).

use tracksim::calib::params::{round_sig, Doc, FileKind, PARAMS, SIGNIFICANT_DIGITS};
use tracksim::calib::{summary, Column, Prior};
use tracksim::course::Course;
use tracksim::quasi::paper::table1;
use tracksim::quasi::{quasi_table, QuasiModel, Start};
use tracksim::vehicle::model::Vehicle;

const VEHICLE: &str = tracksim::vehicle::BRADLEY_M2A2_TOML;
const COURSE: &str = include_str!("../courses/munson.toml");
const DRIVER: &str = tracksim::sim::files::driver_file::PID_FOLLOWER_TOML;
const REPORT: &str = include_str!("../calibration/fit-report.md");

/// Relative tolerance on the relay-measured gains: they are printed with 17 significant digits
/// and a rerun on the same model gives the same bits, so anything above float rounding in a
/// different build (1e-9 of the value) is a change of the model or of the relay test.
const RELAY_REL_TOL: f64 = 1e-9;

#[test]
fn calibrated_files_mark_every_fitted_value() {
    for key in ["constant_power_w", "c_rr0_pct", "c_rr_slope_pct_per_kph"] {
        let line = VEHICLE.lines().find(|l| l.starts_with(key)).unwrap();
        assert!(line.contains("# calibrated: against Table 1"), "{line}");
        assert!(
            line.contains("prior:"),
            "the estimate it replaced stays findable: {line}"
        );
    }
    for key in ["grade_scale", "radius_scale"] {
        let line = COURSE.lines().find(|l| l.starts_with(key)).unwrap();
        assert!(line.contains("# calibrated: against Table 1"), "{line}");
    }
}

#[test]
fn the_calibration_still_fits_table1_speeds_and_fuel() {
    let v = Vehicle::load("vehicles/bradley-m2a2.toml", VEHICLE).unwrap();
    let course = Course::from_toml_str("courses/munson.toml", COURSE).unwrap();
    let surface = v.surface(v.default_surface).unwrap();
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
    let d =
        tracksim::sim::files::driver_file::DriverFile::parse("drivers/pid-follower.toml", DRIVER)
            .unwrap();
    let v = Vehicle::load("vehicles/bradley-m2a2.toml", VEHICLE).unwrap();
    let speeds: Vec<f64> = d.schedule.iter().map(|p| p.speed_kph).collect();
    assert_eq!(speeds, [15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0]);
    let dt = tracksim::sim::relay::RELAY_STEP_S;
    let measured = tracksim::analysis::tune::tune_schedule(&v, &speeds, dt, 2).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= RELAY_REL_TOL * b.abs();
    for (m, f) in measured.iter().zip(&d.schedule) {
        assert!(
            close(m.ku, f.ku) && close(m.tu, f.tu) && close(m.bias_throttle, f.bias_throttle),
            "{} km/h: measured {:?}, file {:?}",
            f.speed_kph,
            (m.ku, m.tu, m.bias_throttle),
            (f.ku, f.tu, f.bias_throttle)
        );
    }
}

/// The fit report's `initial` and `fitted` columns for parameter `name`.
fn report_row(name: &str) -> (f64, f64) {
    let row = REPORT
        .lines()
        .find(|l| l.starts_with(&format!("| {name} |")))
        .unwrap_or_else(|| panic!("the fit report has a row for {name}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    (cells[4].parse().unwrap(), cells[5].parse().unwrap())
}

#[test]
fn the_embedded_vehicle_and_course_hold_the_fit_reports_values_and_the_report_starts_at_the_prior()
{
    // One copy of each fact: the calibrated values live in vehicles/ and courses/ only, the
    // estimates in calibration/prior.toml only; the fit report says both, and must agree with
    // them (to the digits the report and the files keep).
    let vd = Doc::parse("vehicles/bradley-m2a2.toml", VEHICLE).unwrap();
    let cd = Doc::parse("courses/munson.toml", COURSE).unwrap();
    let prior = Prior::embedded();
    for (i, p) in PARAMS.iter().enumerate() {
        let (initial, fitted) = report_row(p.name);
        let in_file = match p.file {
            FileKind::Vehicle => vd.get(p.key, f64::NAN),
            FileKind::Course => cd.get(p.key, f64::NAN),
        }
        .unwrap();
        assert_eq!(
            in_file,
            round_sig(fitted, SIGNIFICANT_DIGITS),
            "{}: file {in_file}, report {fitted}",
            p.name
        );
        assert!(
            (initial - prior.values[i]).abs() <= 5e-5 * prior.values[i].abs().max(1.0),
            "{}: report starts at {initial}, prior.toml says {}",
            p.name,
            prior.values[i]
        );
    }
    // the driver file was tuned on that vehicle, at the Table 1 speeds with the default rule
    assert!(
        DRIVER.contains("tracksim tune --speeds 15,20,25,30,35,40,45,50 --rule no-overshoot"),
        "{DRIVER}"
    );
}
