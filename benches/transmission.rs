//! One transmission evaluation: speeds from the per-range map plus the torque solve and the
//! component losses, as the step loop calls it. Target: under 100 ns.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use tracksim::vehicle::transmission::LossMode;
use tracksim::vehicle::{TransmissionFile, BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML};

fn bench(c: &mut Criterion) {
    let (_, t) = TransmissionFile::load(BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML).unwrap();
    let w = 2200.0 * std::f64::consts::PI / 30.0;
    let mut g = c.benchmark_group("transmission");
    g.bench_function("evaluate_with_losses", |b| {
        let mut k = 0u32;
        b.iter(|| {
            k = k.wrapping_add(1);
            let e = 0.1 + 1e-6 * (k & 1023) as f64;
            t.evaluate(
                black_box(2),
                black_box(w),
                black_box([e - 0.05, e + 0.05]),
                black_box([12e3, 8e3]),
            )
        })
    });
    let lossless = t.clone().with_loss_mode(LossMode::Lossless);
    g.bench_function("evaluate_lossless", |b| {
        b.iter(|| {
            lossless.evaluate(
                black_box(2),
                black_box(w),
                black_box([0.05, 0.15]),
                black_box([12e3, 8e3]),
            )
        })
    });
    g.bench_function("ratios_only", |b| {
        b.iter(|| t.ratios(black_box(2), black_box([0.05, 0.15])))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(3)).warm_up_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
