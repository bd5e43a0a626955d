//! Seeded random suite of the position interface (ruckig's `random-3` for one DoF).

mod common;
use common::*;
use traj::{calculate, Input};

fn run(seed: u64, n: usize, scale: f64, position_sd: f64, outside: bool) {
    let mut gen = Gen::new(seed);
    let mut failures = Vec::new();
    let mut worst = 0.0f64;
    for case in 0..n {
        let lim = gen.limits(scale);
        let current = if outside {
            gen.outside_state(&lim, position_sd)
        } else {
            gen.inside_state(&lim, position_sd)
        };
        let target = gen.target_state(&lim, position_sd);
        let input = Input::position(current, target, lim);
        let result = calculate(&input).map_err(|e| e.to_string()).and_then(|traj| {
            if !outside && traj.brake_duration() != 0.0 {
                return Err("brake for a state inside the limits".to_string());
            }
            check_structure(&traj, &lim, &mut gen, 4)?;
            check_end(&traj, &input.target)?;
            worst = worst.max(check_replan(&input, &traj, &mut gen)?);
            Ok(())
        });
        if let Err(e) = result {
            failures.push(format!("case {case}: {e}\n  input: {input:?}"));
        }
    }
    eprintln!("seed {seed}: {n} cases, worst re-plan duration error {worst:e}, {} failures", failures.len());
    assert!(
        failures.is_empty(),
        "{} of {n} failed, first ones:\n{}",
        failures.len(),
        failures.iter().take(8).cloned().collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn random_inside_limits() {
    run(42, cases(100_000), 1.0, 4.0, false);
}
