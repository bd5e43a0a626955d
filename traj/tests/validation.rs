//! Input validation: every rejected input yields a typed error naming the field and the value.

use traj::{calculate, Field, Input, Limits, Otg, State, TrajError, MAX_MAGNITUDE};

fn limits() -> Limits {
    Limits::new(10.0, 2.0, 4.0)
}

fn position_input() -> Input {
    Input::position(State::default(), State::new(5.0, 0.0, 0.0), limits())
}

fn err(input: &Input) -> TrajError {
    calculate(input).expect_err("input should be rejected")
}

/// Sets one field of an input.
type Mutation = fn(&mut Input);

#[test]
fn non_finite_values_name_their_field() {
    let cases: [(Mutation, Field); 6] = [
        (|i| i.current.position = f64::NAN, Field::CurrentPosition),
        (
            |i| i.current.velocity = f64::INFINITY,
            Field::CurrentVelocity,
        ),
        (
            |i| i.current.acceleration = f64::NEG_INFINITY,
            Field::CurrentAcceleration,
        ),
        (|i| i.limits.max_velocity = f64::NAN, Field::MaxVelocity),
        (
            |i| i.limits.min_acceleration = f64::NAN,
            Field::MinAcceleration,
        ),
        (|i| i.limits.max_jerk = f64::INFINITY, Field::MaxJerk),
    ];
    for (mutate, field) in cases {
        let mut input = position_input();
        mutate(&mut input);
        match err(&input) {
            TrajError::NonFinite { field: f, .. } => assert_eq!(f, field),
            e => panic!("{field}: unexpected {e}"),
        }
    }
    let mut input = position_input();
    input.target = traj::Target::Position(State::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        err(&input),
        TrajError::NonFinite {
            field: Field::TargetPosition,
            ..
        }
    ));
    let input = Input::velocity(State::default(), f64::NAN, 0.0, limits());
    assert!(matches!(
        err(&input),
        TrajError::NonFinite {
            field: Field::TargetVelocity,
            ..
        }
    ));
}

#[test]
fn too_large_values_are_rejected() {
    let mut input = position_input();
    input.current.position = 2.0 * MAX_MAGNITUDE;
    let e = err(&input);
    assert!(
        matches!(
            e,
            TrajError::TooLarge {
                field: Field::CurrentPosition,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn limits_must_have_the_right_sign() {
    for (field, value) in [
        (Field::MaxVelocity, 0.0),
        (Field::MaxAcceleration, -1.0),
        (Field::MaxJerk, 0.0),
    ] {
        let mut lim = limits();
        match field {
            Field::MaxVelocity => lim.max_velocity = value,
            Field::MaxAcceleration => lim.max_acceleration = value,
            _ => lim.max_jerk = value,
        }
        let e = lim.validate().unwrap_err();
        assert_eq!(e, TrajError::NotPositive { field, value });
        assert!(e.to_string().contains(&field.to_string()), "{e}");
    }
    let e = limits().with_min_acceleration(0.0).validate().unwrap_err();
    assert_eq!(
        e,
        TrajError::NotNegative {
            field: Field::MinAcceleration,
            value: 0.0
        }
    );
    let e = limits().with_min_velocity(0.5).validate().unwrap_err();
    assert_eq!(
        e,
        TrajError::Positive {
            field: Field::MinVelocity,
            value: 0.5
        }
    );
    // Zero is a valid min_velocity (no reversing).
    assert!(limits().with_min_velocity(0.0).validate().is_ok());
}

#[test]
fn target_outside_the_limits() {
    let input = Input::velocity(State::default(), 11.0, 0.0, limits());
    assert_eq!(
        err(&input),
        TrajError::TargetOutsideLimits {
            field: Field::TargetVelocity,
            value: 11.0,
            min: -10.0,
            max: 10.0
        }
    );
    let input = Input::position(State::default(), State::new(0.0, 0.0, -2.5), limits());
    let e = err(&input);
    assert!(matches!(
        e,
        TrajError::TargetOutsideLimits {
            field: Field::TargetAcceleration,
            ..
        }
    ));
    assert_eq!(
        e.to_string(),
        "target.acceleration = -2.5 is outside the limits [-2, 2]"
    );
}

#[test]
fn target_acceleration_that_crosses_a_velocity_limit() {
    // v = 9.9 with a = -2 (j = 4): just before, the velocity was 9.9 + 4/8 = 10.4 > 10.
    let input = Input::velocity(State::default(), 9.9, -2.0, limits());
    match err(&input) {
        TrajError::TargetAccelerationTooLarge {
            when,
            extreme_velocity,
            limit,
            ..
        } => {
            assert_eq!(when, "before");
            assert!((extreme_velocity - 10.4).abs() < 1e-12);
            assert_eq!(limit, 10.0);
        }
        e => panic!("unexpected {e}"),
    }
    // v = 9.9 with a = +2: the motion would continue to 10.4 after the target.
    let input = Input::velocity(State::default(), 9.9, 2.0, limits());
    assert!(matches!(
        err(&input),
        TrajError::TargetAccelerationTooLarge { when: "after", .. }
    ));
    // On the boundary exactly is fine: 9.5 + 4/8 = 10.
    assert!(calculate(&Input::velocity(State::default(), 9.5, -2.0, limits())).is_ok());
}

#[test]
fn current_state_outside_the_limits_is_not_an_error() {
    let input = Input::position(
        State::new(0.0, 15.0, 5.0),
        State::new(100.0, 0.0, 0.0),
        limits(),
    );
    let t = calculate(&input).unwrap();
    assert!(t.brake_duration() > 0.0);
}

#[test]
fn unreachable_target_without_reversing() {
    // min_velocity = 0 forbids moving back to a target behind.
    let lim = limits().with_min_velocity(0.0);
    let input = Input::position(State::new(1.0, 0.0, 0.0), State::new(0.0, 0.0, 0.0), lim);
    assert!(matches!(err(&input), TrajError::NoProfile { .. }));
    // Ahead it is fine.
    let input = Input::position(State::new(0.0, 0.0, 0.0), State::new(1.0, 0.0, 0.0), lim);
    assert!(calculate(&input).is_ok());
}

#[test]
fn cycle_time_must_be_positive_and_finite() {
    assert_eq!(
        Otg::new(0.0).unwrap_err(),
        TrajError::NotPositive {
            field: Field::CycleTime,
            value: 0.0
        }
    );
    assert!(matches!(
        Otg::new(f64::NAN).unwrap_err(),
        TrajError::NonFinite {
            field: Field::CycleTime,
            ..
        }
    ));
}
