//! Mean time per calculation over a fixed seeded set of random inputs: limits uniform in
//! [0.1, 10) (directional braking limit half of the time), states and targets uniform within
//! the limits, positions uniform in [-10, 10) m.
//!
//! `cargo bench -p traj` (short measurement times, see `config`).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;
use traj::{calculate, Input, Limits, State};

/// Number of distinct inputs cycled through (large enough to mix all profile cases).
const INPUTS: usize = 4096;

fn limits(rng: &mut ChaCha8Rng) -> Limits {
    let mut lim = Limits::new(
        rng.random_range(0.1..10.0),
        rng.random_range(0.1..10.0),
        rng.random_range(0.1..10.0),
    );
    if rng.random_bool(0.5) {
        lim.min_acceleration = -rng.random_range(0.1..10.0);
    }
    lim
}

/// A state from which (or at which) the limits hold: `v ± a²/(2j)` within the velocity limits.
fn state(rng: &mut ChaCha8Rng, lim: &Limits) -> State {
    loop {
        let a = rng.random_range(lim.min_acceleration..lim.max_acceleration);
        let swing = a * a / (2.0 * lim.max_jerk);
        let (lo, hi) = (lim.min_velocity + swing, lim.max_velocity - swing);
        if lo < hi {
            let v = rng.random_range(lo..hi);
            return State::new(rng.random_range(-10.0..10.0), v, a);
        }
    }
}

fn inputs(seed: u64, position: bool) -> Vec<Input> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..INPUTS)
        .map(|_| {
            let lim = limits(&mut rng);
            let current = state(&mut rng, &lim);
            let target = state(&mut rng, &lim);
            if position {
                Input::position(current, target, lim)
            } else {
                Input::velocity(current, target.velocity, target.acceleration, lim)
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    for (name, position) in [("position interface", true), ("velocity interface", false)] {
        let set = inputs(7, position);
        assert!(set.iter().all(|i| calculate(i).is_ok()));
        let mut k = 0;
        c.bench_function(&format!("calculate, {name}"), |b| {
            b.iter(|| {
                k = (k + 1) % INPUTS;
                calculate(black_box(&set[k]))
            })
        });
    }
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(3))
        .sample_size(50)
}

criterion_group! {
    name = benches;
    config = config();
    targets = bench
}
criterion_main!(benches);
