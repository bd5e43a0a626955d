//! Instruction counts (gungraun, callgrind) of the simulation's hot paths: 1,000 steps of a
//! turning vehicle, a Munson lap at 30 km/h without recording, and the quasi-dynamic method's
//! tables for two targets. Only the benchmark function is counted, not its setup (vehicle and
//! course parsing, the run-up to a steady state).
//!
//! Run with `scripts/bench-instructions.sh`, which installs the matching `gungraun-runner`
//! first; a plain `cargo bench --bench instructions` needs that runner on the PATH.

use std::hint::black_box;

use drivers::Controls;
use gungraun::{library_benchmark, library_benchmark_group, main};
use tracksim::course::Course;
use tracksim::quasi::QuasiModel;
use tracksim::sim::lap::{run_lap, LapOptions, LapReport};
use tracksim::sim::run::Simulation;
use tracksim::vehicle::hull::resistance::Grade;
use tracksim::vehicle::hull::surface::SurfaceKind;
use tracksim::vehicle::hull::Ground;
use tracksim::vehicle::model::Vehicle;

/// Steps counted by the step bench (divide its count by this for one step).
const STEPS: usize = 1_000;
/// Step of the step bench, s (the 1 ms of the criterion bench `step`).
const STEP_DT_S: f64 = 1e-3;
/// Steps of the run-up to a steady turn before counting (25 s at 1 ms).
const RUN_UP_STEPS: usize = 25_000;
/// Part throttle and a little yoke: a steady turn on level secondary road.
const TURNING: Controls = Controls {
    throttle: 0.12,
    brake: 0.0,
    steer: 0.15,
};
/// Target speed of the lap bench, km/h.
const LAP_KPH: f64 = 30.0;
/// Target speeds of the quasi tables bench, km/h (those of `benches/quasi_tables.rs`).
const QUASI_TARGETS_KPH: [f64; 2] = [15.0, 45.0];

/// The embedded Bradley, leaked so that a simulation borrowing it can be set up outside the
/// counted function.
fn bradley() -> &'static Vehicle {
    Box::leak(Box::new(Vehicle::bradley().expect("embedded vehicle")))
}

/// A simulation in a steady turn and the ground it drives on.
fn turning_sim() -> (Simulation<'static>, Ground) {
    let v = bradley();
    let ground = Ground {
        grade: Grade::LEVEL,
        surface: v
            .surface(SurfaceKind::SecondaryRoad)
            .expect("secondary road"),
    };
    let mut sim = Simulation::new(v, STEP_DT_S);
    for _ in 0..RUN_UP_STEPS {
        sim.step(TURNING, ground).expect("run-up step");
    }
    (sim, ground)
}

#[library_benchmark]
#[bench::turning_1000_steps(setup = turning_sim)]
fn sim_steps((mut sim, ground): (Simulation<'static>, Ground)) -> f64 {
    let mut fuel = 0.0;
    for _ in 0..STEPS {
        fuel += sim
            .step(black_box(TURNING), black_box(ground))
            .expect("step")
            .fuel_kgps;
    }
    fuel
}

/// The embedded Bradley and the built-in Munson course.
fn bradley_munson() -> (&'static Vehicle, Course) {
    (bradley(), Course::builtin("munson").expect("munson"))
}

#[library_benchmark]
#[bench::munson_30_kph(setup = bradley_munson)]
fn lap((v, course): (&'static Vehicle, Course)) -> LapReport {
    // The driver file's gain schedule covers 30 km/h: no relay test inside the count.
    run_lap(
        v,
        &course,
        black_box(LAP_KPH),
        &LapOptions::default(),
        &mut |_, _, _| {},
    )
    .expect("lap")
}

#[library_benchmark]
#[bench::munson_15_45_kph(setup = bradley_munson)]
fn quasi_tables((v, course): (&'static Vehicle, Course)) -> usize {
    let surface = v.surface(v.default_surface).expect("default surface");
    let model = QuasiModel::for_targets(v, &surface, &course, black_box(&QUASI_TARGETS_KPH), 1)
        .expect("quasi tables");
    black_box(&model);
    QUASI_TARGETS_KPH.len()
}

library_benchmark_group!(
    name = simulation;
    benchmarks = sim_steps, lap, quasi_tables
);

main!(library_benchmark_groups = simulation);
