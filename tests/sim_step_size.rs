//! The step-size convergence study behind the default 2 ms step (ManeuverOptions::default):
//! the same maneuver with the same speed-loop gains at 4, 2 and 1 ms, settled 40 s on the
//! straight so the speed loop's start-up swing has died out before the straight window.

use tracksim::sim::maneuver::{run_maneuver, ManeuverOptions, ManeuverReport};
use tracksim::vehicle::hull::surface::SurfaceKind;
use tracksim::vehicle::model::Vehicle;

#[test]
fn the_maneuver_converges_with_the_step_size() {
    let v = Vehicle::bradley().unwrap();
    let fly = |opts: &ManeuverOptions| -> ManeuverReport {
        run_maneuver(
            &v,
            25.0,
            50.0,
            SurfaceKind::SecondaryRoad,
            opts,
            &mut |_, _, _| {},
        )
        .unwrap()
    };
    let settled = ManeuverOptions {
        settle_s: 40.0,
        ..ManeuverOptions::default()
    };
    let base = fly(&settled);
    let at = |dt: f64| {
        fly(&ManeuverOptions {
            dt_s: dt,
            speed_loop: Some(base.speed_loop),
            ..settled
        })
    };
    let (r4, r2, r1) = (at(4e-3), at(2e-3), at(1e-3));
    for (a, b) in [(&r4, &r2), (&r2, &r1)] {
        // On the calibrated vehicle the turning fuel moves by 1e-4 % between 4, 2 and 1 ms and the
        // straight by 2.5e-3 % and 1.1e-3 %. The bounds are those of the estimate set, whose
        // speed loop keeps a residual swing (period ~4.7 s, +-0.3 km/h) in the hold window: 0.07 %
        // and 0.14 % turning, 0.03 % and 0.01 % straight.
        assert!((a.fuel_rate_turn_lph / b.fuel_rate_turn_lph - 1.0).abs() < 2e-3);
        assert!((a.fuel_rate_straight_lph / b.fuel_rate_straight_lph - 1.0).abs() < 1e-3);
        assert!((a.achieved_radius_m - b.achieved_radius_m).abs() < 0.05);
    }
    // the energy audit closes better as the step shrinks (third-order integrator)
    assert!(r1.audit.closure_error.abs() < r4.audit.closure_error.abs());
    assert!(r2.audit.closure_error.abs() < 1e-3);
}
