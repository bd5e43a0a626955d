//! The paper's scripted maneuver (25 km/h, 50 m, level secondary road): radius and speed held,
//! the energy audit closes, steering costs fuel; bad requests get clear answers.

use drivers::TuningRule;
use tracksim::sim::maneuver::{run_maneuver, ManeuverError, ManeuverOptions};
use tracksim::vehicle::hull::surface::SurfaceKind;
use tracksim::vehicle::model::Vehicle;

mod common;

fn fly(
    speed: f64,
    radius: f64,
    opts: &ManeuverOptions,
) -> Result<tracksim::sim::maneuver::ManeuverReport, ManeuverError> {
    let v = Vehicle::bradley().unwrap();
    run_maneuver(
        &v,
        speed,
        radius,
        SurfaceKind::SecondaryRoad,
        opts,
        &mut |_, _, _| {},
    )
}

#[test]
fn the_25_kph_50_m_maneuver_holds_radius_and_speed_and_its_energy_audit_closes() {
    let r = fly(25.0, 50.0, &ManeuverOptions::default()).unwrap();
    assert!(
        (r.achieved_radius_m / 50.0 - 1.0).abs() < 0.02,
        "radius {}",
        r.achieved_radius_m
    );
    assert!(
        (r.steady_speed_kph - 25.0).abs() < 0.5,
        "speed {}",
        r.steady_speed_kph
    );
    assert!(r.audit.closure_error.abs() < 0.005, "audit {:?}", r.audit);
    assert!(
        r.fuel_rate_turn_lph > r.fuel_rate_straight_lph,
        "steering costs fuel: {r:?}"
    );
    assert!(r.audit.steering_moment_j > 0.0 && r.audit.track_slip_j > 0.0);
    assert_eq!(r.adhesion_exceeded_steps, 0);
}

#[test]
fn pessen_gains_limit_cycle_on_the_estimate_set_and_settle_on_the_calibrated_vehicle() {
    // A finding, kept checked: see ManeuverOptions::default's docs. On the estimate set the
    // Pessen gains put the speed loop into a slow limit cycle and the maneuver never settles;
    // the calibrated vehicle (rolling resistance 4.46 % instead of 2.6 % + 0.03 %/(km/h), a
    // 19 kW accessory load instead of 5 kW) is better damped by its own drag and settles.
    let opts = ManeuverOptions {
        tuning_rule: TuningRule::Pessen,
        timeout_s: 150.0,
        ..ManeuverOptions::default()
    };
    let estimates = common::estimate_vehicle();
    match run_maneuver(
        &estimates,
        25.0,
        50.0,
        SurfaceKind::SecondaryRoad,
        &opts,
        &mut |_, _, _| {},
    ) {
        Err(ManeuverError::Infeasible(msg)) => assert!(msg.contains("Accelerate"), "{msg}"),
        other => panic!("expected the speed loop not to settle, got {other:?}"),
    }
    let r = fly(25.0, 50.0, &opts).expect("the calibrated vehicle settles with Pessen gains");
    assert!((r.steady_speed_kph - 25.0).abs() < 0.5, "{r:?}");
}

#[test]
fn bad_requests_get_clear_answers() {
    let o = ManeuverOptions::default();
    for (s, r) in [(25.0, 0.0), (25.0, -5.0), (-3.0, 50.0), (f64::NAN, 50.0)] {
        let e = fly(s, r, &o).unwrap_err().to_string();
        assert!(e.contains("must be a positive"), "{e}");
    }
    let e = fly(90.0, 50.0, &o).unwrap_err().to_string();
    assert!(e.contains("90 km/h"), "{e}");
    let e = fly(25.0, 2.0, &o).unwrap_err().to_string();
    assert!(
        e.contains("not reachable") && e.contains("tightest radius"),
        "{e}"
    );
    let v = Vehicle::bradley().unwrap();
    let e = v.surface_named("ice").unwrap_err().to_string();
    assert!(e.contains("unknown surface `ice`"), "{e}");
}
