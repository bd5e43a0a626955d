//! The paper's scripted maneuver (25 km/h, 50 m, level secondary road): radius and speed held,
//! the energy audit closes, steering costs fuel; bad requests get clear answers.

use drivers::TuningRule;
use tracksim::sim::maneuver::{run_maneuver, ManeuverError, ManeuverOptions};
use tracksim::vehicle::model::Vehicle;

fn fly(
    speed: f64,
    radius: f64,
    opts: &ManeuverOptions,
) -> Result<tracksim::sim::maneuver::ManeuverReport, ManeuverError> {
    let v = Vehicle::bradley().unwrap();
    run_maneuver(&v, speed, radius, "secondary_road", opts, &mut |_, _, _| {})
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
fn pessen_gains_put_this_cvt_speed_loop_into_a_limit_cycle() {
    // A finding, kept checked: see ManeuverOptions::default's docs.
    let opts = ManeuverOptions {
        tuning_rule: TuningRule::Pessen,
        timeout_s: 150.0,
        ..ManeuverOptions::default()
    };
    match fly(25.0, 50.0, &opts) {
        Err(ManeuverError::Infeasible(msg)) => assert!(msg.contains("Accelerate"), "{msg}"),
        other => panic!("expected the speed loop not to settle, got {other:?}"),
    }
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
    let e = run_maneuver(&v, 25.0, 50.0, "ice", &o, &mut |_, _, _| {})
        .unwrap_err()
        .to_string();
    assert!(e.contains("unknown surface `ice`"), "{e}");
}
