//! One simulation step without recording: plant evaluation (engine, controller, transmission with
//! losses, Merritt, two drivetrain solves) plus the Adams-Bashforth update. Target: 250 ns
//! or less (4,000x real time at a 1 ms step).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use drivers::Controls;
use tracksim::sim::run::Simulation;
use tracksim::vehicle::hull::resistance::Grade;
use tracksim::vehicle::hull::surface::SurfaceKind;
use tracksim::vehicle::hull::Ground;
use tracksim::vehicle::model::Vehicle;

fn bench(c: &mut Criterion) {
    let v = Vehicle::bradley().unwrap();
    let ground = Ground {
        grade: Grade::LEVEL,
        surface: v.surface(SurfaceKind::SecondaryRoad).unwrap(),
    };
    let mut sim = Simulation::new(&v, 1e-3);
    // Bring it to a steady turning state: 25 s at part throttle, a little yoke.
    let drive = Controls {
        throttle: 0.12,
        brake: 0.0,
        steer: 0.15,
    };
    for _ in 0..25_000 {
        sim.step(drive, ground).unwrap();
    }
    c.bench_function("sim_step_turning", |b| {
        b.iter(|| {
            sim.step(black_box(drive), black_box(ground))
                .unwrap()
                .fuel_kgps
        })
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
