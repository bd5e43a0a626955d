//! Known-answer durations from closed-form solutions (derivations in the comments).

use traj::{calculate, Direction, Input, Limits, ProfileKind, State, Trajectory};

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b} (diff {:e})", a - b);
}

fn position(current: State, target: State, limits: Limits) -> Trajectory {
    let t = calculate(&Input::position(current, target, limits)).unwrap();
    // The integrated end of the last phase (not the snapped `Trajectory::end`).
    if let Some(last) = t.phases().last() {
        let (p, v, a, _) = last.sample(last.duration);
        close(p, target.position, 1e-8);
        close(v, target.velocity, 1e-8);
        close(a, target.acceleration, 1e-10);
    }
    t
}

fn velocity(current: State, v: f64, a: f64, limits: Limits) -> Trajectory {
    calculate(&Input::velocity(current, v, a, limits)).unwrap()
}

const REST: State = State::new(0.0, 0.0, 0.0);

#[test]
fn velocity_rest_to_speed_without_reaching_amax() {
    // Jerk +j for t1, -j for t3 with peak x: v = x²/j, so x = sqrt(j v) and t1 = t3 = sqrt(v/j):
    // T = 2 sqrt(v/j). v = 2, j = 1: T = 2 sqrt(2) (peak sqrt(2) < a_max = 10).
    let t = velocity(REST, 2.0, 0.0, Limits::new(10.0, 10.0, 1.0));
    close(t.duration(), 2.0 * 2f64.sqrt(), 1e-14);
    assert_eq!(t.phases().len(), 2);
}

#[test]
fn velocity_rest_to_speed_reaching_amax() {
    // Ramps of a_max/j each (gaining a_max²/j together), a plateau (v - a_max²/j)/a_max:
    // T = v/a_max + a_max/j. v = 5, a_max = 2, j = 4: T = 2.5 + 0.5 = 3.
    let t = velocity(REST, 5.0, 0.0, Limits::new(10.0, 2.0, 4.0));
    close(t.duration(), 3.0, 1e-14);
    assert_eq!(t.phases().len(), 3);
}

#[test]
fn velocity_braking_uses_the_separate_braking_limit() {
    // 10 -> 0 m/s with a_min = -4, j = 2: the trough sqrt(j v) = 4.47 exceeds 4, so
    // T = v/|a_min| + |a_min|/j = 2.5 + 2 = 4.5. With the symmetric limit 1 it would take 10.5.
    let lim = Limits::new(20.0, 1.0, 2.0).with_min_acceleration(-4.0);
    let t = velocity(State::new(0.0, 10.0, 0.0), 0.0, 0.0, lim);
    close(t.duration(), 4.5, 1e-14);
    assert_eq!(t.direction(), Direction::Down);
    let t = velocity(
        State::new(0.0, 10.0, 0.0),
        0.0,
        0.0,
        Limits::new(20.0, 1.0, 2.0),
    );
    close(t.duration(), 10.5, 1e-13);
}

#[test]
fn velocity_from_an_initial_acceleration() {
    // From (v, a) = (0, 1) to 1.5 m/s, j = 1: x² = j Δv + a0²/2 = 2, t1 = x - 1, t3 = x:
    // T = 2 sqrt(2) - 1.
    let t = velocity(
        State::new(0.0, 0.0, 1.0),
        1.5,
        0.0,
        Limits::new(10.0, 10.0, 1.0),
    );
    close(t.duration(), 2.0 * 2f64.sqrt() - 1.0, 1e-14);
}

#[test]
fn velocity_to_a_target_acceleration() {
    // From rest to (v, a) = (1, 1), j = 1: x² = j v + a_f²/2 = 1.5, t1 = x, t3 = x - 1:
    // T = 2 sqrt(1.5) - 1.
    let t = velocity(REST, 1.0, 1.0, Limits::new(10.0, 10.0, 1.0));
    close(t.duration(), 2.0 * 1.5f64.sqrt() - 1.0, 1e-14);
}

#[test]
fn position_rest_to_rest_without_limits() {
    // Jerk +j τ, -j 2τ, +j τ: peak velocity j τ² at the midpoint, and by symmetry the distance
    // is that times T/2 = 2τ: D = 2 j τ³, so T = 4 (D/(2j))^(1/3). D = 1, j = 1:
    // T = 4 / 2^(1/3) = 3.1748.
    let t = position(
        REST,
        State::new(1.0, 0.0, 0.0),
        Limits::new(10.0, 10.0, 1.0),
    );
    close(t.duration(), 4.0 * 0.5f64.cbrt(), 1e-12);
    assert_eq!(t.kind(), ProfileKind::NoLimit);
    // The mirror image takes as long.
    let t = position(
        REST,
        State::new(-1.0, 0.0, 0.0),
        Limits::new(10.0, 10.0, 1.0),
    );
    close(t.duration(), 4.0 * 0.5f64.cbrt(), 1e-12);
    assert_eq!(t.direction(), Direction::Down);
}

#[test]
fn position_rest_to_rest_reaching_amax() {
    // Ramps τ = a_max/j and a plateau t2: peak velocity a_max (τ + t2), duration
    // T = 2 (2τ + t2), distance (symmetric S-curves) D = a_max (τ + t2)(2τ + t2).
    // So t2² + 3τ t2 + 2τ² - D/a_max = 0, t2 = (-3τ + sqrt(τ² + 4 D/a_max))/2.
    // D = 10, a_max = j = 1 (τ = 1): t2 = (sqrt(41) - 3)/2, T = 1 + sqrt(41) = 7.4031.
    let t = position(
        REST,
        State::new(10.0, 0.0, 0.0),
        Limits::new(10.0, 1.0, 1.0),
    );
    close(t.duration(), 1.0 + 41f64.sqrt(), 1e-12);
    assert_eq!(t.kind(), ProfileKind::BothAccelerations);
}

#[test]
fn position_rest_to_rest_reaching_vmax() {
    // Velocity changes 0 -> v_max -> 0 of T_r = 2 sqrt(v_max/j) each (peak sqrt(j v_max) = 1
    // < a_max), covering v_max T_r together; the cruise covers the rest:
    // T = 2 T_r + (D - v_max T_r)/v_max = T_r + D/v_max. v_max = 1, j = 1, D = 10: T = 12.
    let t = position(
        REST,
        State::new(10.0, 0.0, 0.0),
        Limits::new(1.0, 10.0, 1.0),
    );
    close(t.duration(), 12.0, 1e-12);
    assert_eq!(t.kind(), ProfileKind::Cruise);
}

#[test]
fn position_rest_to_rest_reaching_all_limits_with_separate_braking() {
    // Rise to v_max with plateau: T_r = v_max/a_max + a_max/j; fall with the braking limit:
    // T_f = v_max/|a_min| + |a_min|/j (both peaks sqrt(j v_max) = 4.47 exceed the limits).
    // Each S-curve covers v_max T/2, so T = (T_r + T_f)/2 + D/v_max.
    // v_max = 10, a_max = 2, a_min = -4, j = 2, D = 200: T_r = 6, T_f = 4.5, T = 25.25.
    let lim = Limits::new(10.0, 2.0, 2.0).with_min_acceleration(-4.0);
    let t = position(REST, State::new(200.0, 0.0, 0.0), lim);
    close(t.duration(), 25.25, 1e-12);
    assert_eq!(t.phases().len(), 7);
    let ext = t.position_extrema();
    close(ext.max, 200.0, 1e-9);
    close(ext.min, 0.0, 1e-12);
}

#[test]
fn position_target_on_the_velocity_profile() {
    // The velocity change 0 -> 2 m/s (j = 1) takes 2 sqrt(2) and covers v T/2 = 2 sqrt(2); a
    // position target exactly there is reached by that velocity change alone.
    let d = 2.0 * 2f64.sqrt();
    let t = position(REST, State::new(d, 2.0, 0.0), Limits::new(10.0, 10.0, 1.0));
    close(t.duration(), d, 1e-12);
    assert_eq!(t.kind(), ProfileKind::VelocityChange);
}

#[test]
fn already_at_the_target() {
    let s = State::new(3.0, 1.0, 0.0);
    let t = position(s, s, Limits::new(2.0, 1.0, 1.0));
    assert_eq!(t.duration(), 0.0);
    assert!(t.phases().is_empty());
    // After the end: constant velocity.
    close(t.state_at(2.0).position, 5.0, 1e-15);
}

#[test]
fn overspeed_brake_then_release_is_the_velocity_optimum() {
    // v = 13 > v_max = 10, a = 0, a_max = j = 1. Brake: the trough -sqrt(j (v - v_max)) =
    // -1.73 exceeds a_min = -1, so -j for 1 s, hold -1 until v = v_max + 1/2 (2 s); the profile
    // then releases (+j, 1 s) onto (10, 0). Total 4 s = (13 - 10)/1 + 1/1, the time-optimal
    // velocity change 13 -> 10; all of it is above v_max, so all of it counts as brake.
    let t = velocity(
        State::new(0.0, 13.0, 0.0),
        10.0,
        0.0,
        Limits::new(10.0, 1.0, 1.0),
    );
    close(t.duration(), 4.0, 1e-14);
    close(t.brake_duration(), 4.0, 1e-14);
    assert!(t.phases().iter().all(|p| p.brake));
    // To a lower target the profile keeps braking instead of releasing at v_max:
    // 13 -> 5 takes 8/1 + 1 = 9 s, the brake part ends where v passes 10 (after 3.5 s:
    // 1 s ramp losing 0.5, then 2.5 s at -1).
    let t = velocity(
        State::new(0.0, 13.0, 0.0),
        5.0,
        0.0,
        Limits::new(10.0, 1.0, 1.0),
    );
    close(t.duration(), 9.0, 1e-13);
    close(t.brake_duration(), 3.5, 1e-13);
}

#[test]
fn excess_acceleration_is_ramped_down_first() {
    // a = 3 > a_max = 1 at rest, j = 1: brake -j for 2 s, gaining (3 + 1)/2 * 2 = 4 m/s. Then
    // the velocity change from (4, 1) to 10 m/s: x² = j Δv + a0²/2 = 6.5 puts the peak beyond
    // a_max, so hold a_max for t2 = (6 - (2 a_max² - a0²)/(2j))/a_max = 5.5 s and ramp down
    // for 1 s. T = 2 + 5.5 + 1 = 8.5 s.
    let lim = Limits::new(100.0, 1.0, 1.0);
    let t = velocity(State::new(0.0, 0.0, 3.0), 10.0, 0.0, lim);
    close(t.brake_duration(), 2.0, 1e-14);
    let s = t.state_at(2.0);
    close(s.velocity, 4.0, 1e-14);
    close(s.acceleration, 1.0, 1e-14);
    close(t.duration(), 8.5, 1e-13);
}
