//! Seeded random suites of the position interface (ruckig's `random-3`, `random-3-high`,
//! `random-discrete-3` for one DoF, plus states outside the limits).
//!
//! Every case checks: no NaN, |jerk| <= j_max, continuity, velocity and acceleration within the
//! limits (1e-12) at phase boundaries, at velocity extrema inside phases and at random times
//! (outside the brake), the end state (1e-8 in p and v, 1e-10 in a), the brake (present exactly
//! for states outside the limits, ending inside), and that re-planning from the state at a
//! random time reproduces the remaining duration and the rest of the trajectory (optimality).
//! `TRAJ_RANDOM_CASES=5000000 cargo test -p traj --release --test random_position` runs more,
//! `TRAJ_RANDOM_SEED=1` (2, ...) other case sets.

mod common;
use common::*;
use traj::calculate;

fn run(seed: u64, n: usize, mode: Mode, scale: f64, position_sd: f64) {
    let seed = common::seed(seed);
    let mut gen = Gen::new(seed);
    let mut failures = Vec::new();
    let mut worst = 0.0f64;
    for case in 0..n {
        let input = gen.position_input(mode, scale, position_sd);
        let result = calculate(&input)
            .map_err(|e| e.to_string())
            .and_then(|traj| {
                worst = worst.max(check_case(&input, &traj, &mut gen)?);
                Ok(())
            });
        if let Err(e) = result {
            failures.push(format!("case {case}: {e}\n  input: {input:?}"));
        }
    }
    assert_no_failures(
        &format!("position {mode:?} seed {seed}"),
        n,
        worst,
        &failures,
    );
}

#[test]
fn random_inside_limits() {
    run(42, cases(100_000), Mode::Inside, 1.0, 4.0);
}

#[test]
fn random_outside_limits_with_brake() {
    run(43, cases(100_000) / 2, Mode::Outside, 1.0, 4.0);
}

#[test]
fn random_high_positions() {
    // Positions of a course (sd 1 km) with speeds up to 100 m/s.
    run(44, cases(100_000) / 4, Mode::Inside, 10.0, 1000.0);
}

#[test]
fn random_discrete_grid() {
    run(45, cases(100_000) / 2, Mode::Discrete, 1.0, 0.0);
}
