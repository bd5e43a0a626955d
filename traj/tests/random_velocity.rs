//! Seeded random suites of the velocity interface (ruckig's `velocity-random-3` for one DoF):
//! the same checks as the position suites, with the position free. `TRAJ_RANDOM_CASES` and
//! `TRAJ_RANDOM_SEED` run more or other cases.

mod common;
use common::*;
use traj::{calculate, Input, ProfileKind};

fn run(seed: u64, n: usize, mode: Mode, no_reverse: bool) {
    let seed = common::seed(seed);
    let mut gen = Gen::new(seed);
    let mut failures = Vec::new();
    let mut worst = 0.0f64;
    for case in 0..n {
        let input = if no_reverse {
            // min_velocity = 0 (no reversing): every valid velocity target stays reachable.
            let mut lim = gen.limits(1.0);
            lim.min_velocity = 0.0;
            let current = gen.inside_state(&lim, 4.0);
            let target = gen.target_state(&lim, 4.0);
            Input::velocity(current, target.velocity, target.acceleration, lim)
        } else {
            gen.velocity_input(mode, 1.0, 4.0)
        };
        let result = calculate(&input)
            .map_err(|e| e.to_string())
            .and_then(|traj| {
                if traj.kind() != ProfileKind::VelocityChange {
                    return Err(format!("kind {:?}", traj.kind()));
                }
                if traj.phases().iter().filter(|p| !p.brake).count() > 3 {
                    return Err("more than three phases after the brake".into());
                }
                worst = worst.max(check_case(&input, &traj, &mut gen)?);
                Ok(())
            });
        if let Err(e) = result {
            failures.push(format!("case {case}: {e}\n  input: {input:?}"));
        }
    }
    assert_no_failures(
        &format!("velocity {mode:?} seed {seed}"),
        n,
        worst,
        &failures,
    );
}

#[test]
fn random_inside_limits() {
    run(142, cases(100_000), Mode::Inside, false);
}

#[test]
fn random_outside_limits_with_brake() {
    run(143, cases(100_000) / 2, Mode::Outside, false);
}

#[test]
fn random_discrete_grid() {
    run(144, cases(100_000) / 4, Mode::Discrete, false);
}

#[test]
fn random_without_reversing() {
    run(145, cases(100_000) / 4, Mode::Inside, true);
}
