//! Steady operating points (the dynamic model with zero accelerations) against the dynamic model
//! and the published performance figures.

use tracksim::sim::maneuver::{run_maneuver, ManeuverOptions};
use tracksim::sim::steady::steady_point;
use tracksim::vehicle::model::Vehicle;

#[test]
fn steady_straight_fuel_matches_the_dynamic_model_at_steady_speed() {
    let v = Vehicle::bradley().unwrap();
    let s = v.surface("secondary_road").unwrap();
    let p = steady_point(&v, 25.0 / 3.6, 0.0, f64::INFINITY, &s);
    assert!(p.feasible, "{p:?}");
    let dynamic = run_maneuver(
        &v,
        25.0,
        50.0,
        "secondary_road",
        &ManeuverOptions::default(),
        &mut |_, _, _| {},
    )
    .unwrap();
    let rel = p.fuel_rate_lph / dynamic.fuel_rate_straight_lph - 1.0;
    assert!(
        rel.abs() < 0.02,
        "steady {} vs dynamic {} L/h",
        p.fuel_rate_lph,
        dynamic.fuel_rate_straight_lph
    );
}

#[test]
fn level_top_speed_lies_between_61_and_63_kph() {
    // The range-3 sweep end is calibrated to FM 3-22.1's 61 km/h, so this is a consistency check
    // of the steady solver with that calibration, not an independent validation.
    let v = Vehicle::bradley().unwrap();
    let s = v.surface("dry_paved").unwrap();
    assert!(steady_point(&v, 61.0 / 3.6, 0.0, f64::INFINITY, &s).feasible);
    let p = steady_point(&v, 63.0 / 3.6, 0.0, f64::INFINITY, &s);
    assert!(
        !p.feasible
            && p.reason
                .as_deref()
                .unwrap_or("")
                .contains("not enough power"),
        "{p:?}"
    );
}

#[test]
fn climbs_a_60_percent_grade() {
    // FM 3-22.1: 60 % gradeability. Out of sample: nothing was fitted to it.
    let v = Vehicle::bradley().unwrap();
    let s = v.surface("dry_paved").unwrap();
    let p = steady_point(&v, 5.0 / 3.6, 0.60, f64::INFINITY, &s);
    assert!(p.feasible, "{p:?}");
    assert_eq!(p.range, "1");
}

#[test]
fn an_impossible_point_says_why() {
    let v = Vehicle::bradley().unwrap();
    let s = v.surface("secondary_road").unwrap();
    for (kph, grade, r) in [
        (25.0, 0.0, 3.0),
        (90.0, 0.0, f64::INFINITY),
        (-1.0, 0.0, 50.0),
    ] {
        let p = steady_point(&v, kph / 3.6, grade, r, &s);
        assert!(!p.feasible);
        assert!(!p.reason.unwrap_or_default().is_empty());
    }
}
