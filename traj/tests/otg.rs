//! The online loop: stepping, re-planning on changed input, status.

use traj::{Input, Limits, Otg, State, Status};

#[test]
fn steps_along_one_plan_when_the_state_is_fed_back() {
    let limits = Limits::new(10.0, 2.0, 4.0).with_min_acceleration(-3.0);
    let mut input = Input::position(State::default(), State::new(50.0, 0.0, 0.0), limits);
    let mut otg = Otg::new(0.01).unwrap();
    let mut calculations = 0;
    let mut cycles = 0;
    loop {
        let (status, state) = otg.update(&input).unwrap();
        calculations += otg.new_calculation() as usize;
        cycles += 1;
        assert!(state.velocity <= 10.0 + 1e-12 && state.acceleration <= 2.0 + 1e-12);
        input.current = state;
        if status == Status::Finished {
            break;
        }
        assert!(cycles < 100_000);
    }
    assert_eq!(calculations, 1);
    let duration = otg.trajectory().unwrap().duration();
    assert_eq!(cycles, (duration / 0.01).ceil() as usize);
    assert!((input.current.position - 50.0).abs() < 1e-8);
    assert!(input.current.velocity.abs() < 1e-8);
    // Finished states keep coming (the target is held: v = a = 0 here).
    let (status, state) = otg.update(&input).unwrap();
    assert_eq!(status, Status::Finished);
    assert!((state.position - 50.0).abs() < 1e-8);
}

#[test]
fn a_changed_target_triggers_a_new_plan_from_the_current_state() {
    let limits = Limits::new(10.0, 2.0, 4.0);
    let mut input = Input::velocity(State::default(), 8.0, 0.0, limits);
    let mut otg = Otg::new(0.05).unwrap();
    for _ in 0..20 {
        let (_, state) = otg.update(&input).unwrap();
        input.current = state;
    }
    let before = input.current;
    input.target = traj::Target::Velocity {
        velocity: 2.0,
        acceleration: 0.0,
    };
    let (_, state) = otg.update(&input).unwrap();
    assert!(otg.new_calculation());
    assert_eq!(otg.trajectory().unwrap().start(), before);
    // One cycle of the new plan: jerk-limited, so the acceleration moved by at most j dt.
    assert!((state.acceleration - before.acceleration).abs() <= 4.0 * 0.05 + 1e-12);
}

#[test]
fn a_measured_state_replans_every_cycle_and_still_converges() {
    // A measured state never equals the predicted one bit for bit: every cycle re-plans.
    let limits = Limits::new(5.0, 1.0, 2.0);
    let mut input = Input::velocity(State::default(), 4.0, 0.0, limits);
    let mut otg = Otg::new(0.02).unwrap();
    let mut status = Status::Working;
    for k in 0..2000 {
        let (s, state) = otg.update(&input).unwrap();
        status = s;
        assert!(otg.new_calculation());
        let noise = 1e-9 * if k % 2 == 0 { 1.0 } else { -1.0 };
        input.current = State::new(state.position, state.velocity + noise, state.acceleration);
        if status == Status::Finished {
            break;
        }
    }
    assert_eq!(status, Status::Finished);
    assert!((input.current.velocity - 4.0).abs() < 1e-6);
}

#[test]
fn an_invalid_input_is_reported_and_the_next_valid_one_replans() {
    let limits = Limits::new(5.0, 1.0, 2.0);
    let mut otg = Otg::new(0.02).unwrap();
    let bad = Input::velocity(State::default(), 9.0, 0.0, limits);
    assert!(otg.update(&bad).is_err());
    assert!(otg.trajectory().is_none());
    let good = Input::velocity(State::default(), 1.0, 0.0, limits);
    let (status, _) = otg.update(&good).unwrap();
    assert_eq!(status, Status::Working);
    assert!(otg.new_calculation());
}
