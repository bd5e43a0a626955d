//! Steady operating points (the dynamic model with zero accelerations) against the dynamic model
//! and the published performance figures.

use tracksim::analysis::steady::steady_point;
use tracksim::sim::maneuver::{run_maneuver, ManeuverOptions};
use tracksim::vehicle::hull::surface::SurfaceKind;
use tracksim::vehicle::model::Vehicle;

mod common;

#[test]
fn steady_straight_fuel_matches_the_dynamic_model_at_steady_speed() {
    let v = Vehicle::bradley().unwrap();
    let s = v.surface(SurfaceKind::SecondaryRoad).unwrap();
    let p = steady_point(&v, 25.0 / 3.6, 0.0, f64::INFINITY, &s);
    assert!(p.feasible, "{p:?}");
    // The maneuver's speed loop leaves a slow +-0.3 km/h swing (period ~5 s) that decays over a
    // minute; its default 10 s straight window averages two periods of it and reads 2 % low.
    // Settled for 40 s, the window averages eight periods of a smaller swing.
    let opts = ManeuverOptions {
        settle_s: 40.0,
        ..ManeuverOptions::default()
    };
    let dynamic = run_maneuver(
        &v,
        25.0,
        50.0,
        SurfaceKind::SecondaryRoad,
        &opts,
        &mut |_, _, _| {},
    )
    .unwrap();
    let rel = p.fuel_rate_lph / dynamic.fuel_rate_straight_lph - 1.0;
    assert!(
        rel.abs() < 0.01,
        "steady {} vs dynamic {} L/h",
        p.fuel_rate_lph,
        dynamic.fuel_rate_straight_lph
    );
}

#[test]
fn level_top_speed_lies_between_61_and_63_kph() {
    // The range-3 sweep end is calibrated to FM 3-22.1's 61 km/h [@cal-range3-end], so this is a consistency check
    // of the steady solver with that calibration, not an independent validation.
    let v = Vehicle::bradley().unwrap();
    let s = v.surface(SurfaceKind::DryPaved).unwrap();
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
    // FM 3-22.1: 60 % gradeability [@m2a2-gradient]. Out of sample: nothing was fitted to it.
    let v = Vehicle::bradley().unwrap();
    let s = v.surface(SurfaceKind::DryPaved).unwrap();
    let p = steady_point(&v, 5.0 / 3.6, 0.60, f64::INFINITY, &s);
    assert!(p.feasible, "{p:?}");
    assert_eq!(p.range, "1");
}

#[test]
fn an_impossible_point_says_why() {
    let v = Vehicle::bradley().unwrap();
    let s = v.surface(SurfaceKind::SecondaryRoad).unwrap();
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

/// Regression for the doubled differential stroke (steady.rs divided the stroke probe by 2 d):
/// a tight turn the dynamic maneuver holds must be a steady point with the same engine speed,
/// strokes and fuel rate.
#[test]
fn steady_tight_turn_matches_the_dynamic_maneuver_at_25_kph_16_m() {
    let v = Vehicle::bradley().unwrap();
    let s = v.surface(SurfaceKind::SecondaryRoad).unwrap();
    let p = steady_point(&v, 25.0 / 3.6, 0.0, 16.0, &s);
    assert!(p.feasible, "{p:?}");
    let mut run = Vec::new();
    let dynamic = run_maneuver(
        &v,
        25.0,
        16.0,
        SurfaceKind::SecondaryRoad,
        &ManeuverOptions::default(),
        &mut |sim, sig, _| {
            run.push((
                sim.state.t,
                sig.controls.steer,
                sig.engine_radps,
                sig.stroke,
            ))
        },
    )
    .unwrap();
    // the hold: the yoke within 3 % of its largest value; its last 10 s
    let yoke_max = run.iter().map(|r| r.1.abs()).fold(0.0, f64::max);
    let held: Vec<_> = run.iter().filter(|r| r.1.abs() > 0.97 * yoke_max).collect();
    let end = held.last().expect("a hold").0;
    let hold: Vec<(f64, [f64; 2])> = held
        .iter()
        .filter(|r| r.0 > end - 10.0)
        .map(|r| (r.2, r.3))
        .collect();
    assert!(!hold.is_empty());
    let n = hold.len() as f64;
    let rpm = hold.iter().map(|h| h.0).sum::<f64>() / n * 30.0 / std::f64::consts::PI;
    let e_l = hold.iter().map(|h| h.1[0]).sum::<f64>() / n;
    let e_r = hold.iter().map(|h| h.1[1]).sum::<f64>() / n;
    assert!(
        (p.engine_rpm / rpm - 1.0).abs() < 0.02,
        "engine steady {} vs dynamic {rpm} rpm",
        p.engine_rpm
    );
    assert!(
        (p.stroke[0] - e_l).abs() < 0.03 && (p.stroke[1] - e_r).abs() < 0.03,
        "strokes steady {:?} vs dynamic [{e_l}, {e_r}]",
        p.stroke
    );
    let rel = p.fuel_rate_lph / dynamic.fuel_rate_turn_lph - 1.0;
    assert!(
        rel.abs() < 0.02,
        "turning fuel steady {} vs dynamic {} L/h",
        p.fuel_rate_lph,
        dynamic.fuel_rate_turn_lph
    );
}

/// Closed-form kinematics (eq. 6): at a steady turn point the transmission, at the reported
/// range, engine speed and strokes, turns the sprockets at the Merritt belt speeds
/// `r S_L,R = V -+ Omega B_eff / 2`.
#[test]
fn steady_turn_strokes_give_the_merritt_belt_speeds() {
    let v = Vehicle::bradley().unwrap();
    let s = v.surface(SurfaceKind::DryPaved).unwrap();
    let dp = &v.drivetrain;
    for (kph, r) in [(10.0, 8.0), (25.0, 16.0), (25.0, 50.0), (40.0, 25.0)] {
        let p = steady_point(&v, kph / 3.6, 0.0, r, &s);
        assert!(p.feasible, "{kph} km/h R {r}: {p:?}");
        let range = v
            .transmission
            .network
            .ranges
            .iter()
            .position(|x| x.name == p.range)
            .unwrap();
        let w = p.engine_rpm * std::f64::consts::PI / 30.0;
        let g = v.transmission.sprocket_ratio(range, p.stroke).unwrap();
        let speed = kph / 3.6;
        let omega = speed / r;
        for (i, sign) in [(0usize, -1.0), (1, 1.0)] {
            let want = (speed + sign * 0.5 * omega * dp.effective_tread_m) / dp.sprocket_radius_m;
            let got = g[i] * w;
            assert!(
                (got / want - 1.0).abs() < 1e-6,
                "{kph} km/h R {r} track {i}: sprocket {got} vs Merritt {want} rad/s"
            );
        }
    }
}

/// The paper's figure 5: at the minimum radius the fuel rate is about twice the straight-ahead
/// rate at the same speed. The model gives that at the default sweep speed (40 km/h, where the
/// minimum radius is set by lateral adhesion); `DEFAULT_SWEEP_SPEED_KPH` documents the ratio at
/// other speeds (4-10x below 35 km/h) and why.
#[test]
fn figure_5_ratio_at_the_default_sweep_speed_is_about_twice() {
    use tracksim::analysis::performance::{min_radius_m, DEFAULT_SWEEP_SPEED_KPH};
    // The regime analysis of DEFAULT_SWEEP_SPEED_KPH was made on the estimate set; the
    // calibrated default's figures are in its docs too (checked below).
    let v = common::estimate_vehicle();
    for (surface, lo, hi) in [
        (SurfaceKind::DryPaved, 1.8, 2.8),
        (SurfaceKind::SecondaryRoad, 1.7, 2.5),
    ] {
        let s = v.surface(surface).unwrap();
        let speed = DEFAULT_SWEEP_SPEED_KPH / 3.6;
        let straight = steady_point(&v, speed, 0.0, f64::INFINITY, &s);
        let r_min = min_radius_m(&v, DEFAULT_SWEEP_SPEED_KPH, &s, 500.0).unwrap();
        let turn = steady_point(&v, speed, 0.0, r_min, &s);
        let ratio = turn.fuel_rate_lph / straight.fuel_rate_lph;
        assert!(
            (lo..hi).contains(&ratio),
            "{surface}: ratio {ratio} at R_min {r_min} m"
        );
        // what sets the minimum radius there: lateral adhesion, a_y = mu g
        let below = steady_point(&v, speed, 0.0, 0.99 * r_min, &s);
        assert!(
            !below.feasible
                && below
                    .reason
                    .as_deref()
                    .unwrap()
                    .contains("lateral acceleration"),
            "{surface}: {:?}",
            below.reason
        );
    }
    // The calibrated default at the same speed: R_min is set by engine power there (its 19 kW
    // accessory load and 4.46 % rolling resistance leave less for steering), and the ratio is
    // still about twice on dry paved road.
    let cal = Vehicle::bradley().unwrap();
    let s = cal.surface(SurfaceKind::DryPaved).unwrap();
    let speed = DEFAULT_SWEEP_SPEED_KPH / 3.6;
    let straight = steady_point(&cal, speed, 0.0, f64::INFINITY, &s);
    let r_min = min_radius_m(&cal, DEFAULT_SWEEP_SPEED_KPH, &s, 500.0).unwrap();
    let ratio = steady_point(&cal, speed, 0.0, r_min, &s).fuel_rate_lph / straight.fuel_rate_lph;
    assert!(
        (1.8..2.8).contains(&ratio),
        "calibrated: ratio {ratio} at R_min {r_min} m"
    );
}
