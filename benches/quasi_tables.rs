//! Building the quasi-dynamic method's steady tables and recovery curves for the Munson course
//! (what `tracksim quasi --speeds 15,45` builds before its laps; its `tables.build_s` reports
//! the same build's wall time). Run with `cargo bench --bench quasi_tables`; on a single thread,
//! so the figure does not depend on how many cores are free.

use criterion::{criterion_group, criterion_main, Criterion};
use tracksim::course::Course;
use tracksim::quasi::QuasiModel;
use tracksim::vehicle::model::Vehicle;

/// The target speeds of the build, km/h (those of the command-line test).
const TARGETS_KPH: [f64; 2] = [15.0, 45.0];

fn bench(c: &mut Criterion) {
    let v = Vehicle::bradley().unwrap();
    let course = Course::builtin("munson").unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let mut g = c.benchmark_group("quasi");
    g.sample_size(10);
    g.bench_function("tables_munson_15_45_kph", |b| {
        b.iter(|| QuasiModel::for_targets(&v, &surface, &course, &TARGETS_KPH, 1).unwrap())
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
