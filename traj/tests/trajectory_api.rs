//! Sampling, phase list and position extrema of a `Trajectory`.

use traj::{calculate, Input, Limits, State};

fn close(a: f64, b: f64, tol: f64) {
    assert!((a - b).abs() <= tol, "{a} vs {b}");
}

#[test]
fn before_start_returns_the_start_state() {
    let start = State::new(1.0, 2.0, 0.5);
    let t = calculate(&Input::velocity(
        start,
        0.0,
        0.0,
        Limits::new(5.0, 2.0, 1.0),
    ))
    .unwrap();
    assert_eq!(t.at_time(-1.0), (1.0, 2.0, 0.5, 0.0));
    assert_eq!(t.start(), start);
}

#[test]
fn after_the_end_the_target_is_extrapolated_at_constant_acceleration() {
    // Target (v, a) = (1, 1): after the end, v grows by 1 m/s per second with zero jerk.
    let t = calculate(&Input::velocity(
        State::default(),
        1.0,
        1.0,
        Limits::new(10.0, 10.0, 1.0),
    ))
    .unwrap();
    let end = t.end();
    let (p, v, a, j) = t.at_time(t.duration() + 2.0);
    close(v, 1.0 + 2.0, 1e-12);
    close(a, 1.0, 0.0);
    close(p, end.position + 2.0 + 2.0, 1e-12);
    assert_eq!(j, 0.0);
}

#[test]
fn phases_tile_the_duration_and_are_continuous() {
    let input = Input::position(
        State::new(0.0, 3.0, -1.0),
        State::new(20.0, 0.0, 0.0),
        Limits::new(4.0, 2.0, 3.0),
    );
    let t = calculate(&input).unwrap();
    let mut time = 0.0;
    for ph in t.phases() {
        close(ph.start_time, time, 1e-12);
        let (p, v, a, j) = t.at_time(ph.start_time + 0.5 * ph.duration);
        let (q, w, b, k) = ph.sample(0.5 * ph.duration);
        close(p, q, 1e-12);
        close(v, w, 1e-12);
        close(a, b, 1e-12);
        assert_eq!(j, k);
        time += ph.duration;
    }
    close(time, t.duration(), 1e-12);
}

#[test]
fn position_extrema_match_dense_sampling() {
    // Moving forward at 5 m/s towards a stop 1 m ahead: the trajectory overshoots and comes
    // back, so the maximum lies inside the trajectory.
    let input = Input::position(
        State::new(0.0, 5.0, 0.0),
        State::new(1.0, 0.0, 0.0),
        Limits::new(6.0, 3.0, 5.0),
    );
    let t = calculate(&input).unwrap();
    let ext = t.position_extrema();
    let n = 100_000;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..=n {
        let p = t.state_at(t.duration() * k as f64 / n as f64).position;
        lo = lo.min(p);
        hi = hi.max(p);
    }
    assert!(ext.max > 1.5, "overshoot expected, max {}", ext.max);
    assert!(
        ext.max >= hi - 1e-12 && ext.max - hi < 1e-6,
        "{} vs {hi}",
        ext.max
    );
    assert!(
        ext.min <= lo + 1e-12 && lo - ext.min < 1e-6,
        "{} vs {lo}",
        ext.min
    );
    close(t.state_at(ext.time_of_max).velocity, 0.0, 1e-9);
}
