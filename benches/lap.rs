//! A full Munson lap at 30 km/h with the PID path follower (speed-loop gains from the driver
//! file's schedule), without recording and with the default-rate CSV-free null path vs the
//! Rerun file recorder (all plots as components of one `signals` entity). Issue target: at
//! least 5,000x real time; recording adds at most 50 %.

use criterion::{criterion_group, criterion_main, Criterion};
use tracksim::cli::record_run::{RecordTarget, RunRecorder};
use tracksim::course::Course;
use tracksim::sim::lap::{run_lap, LapOptions};
use tracksim::vehicle::model::Vehicle;

fn bench(c: &mut Criterion) {
    let v = Vehicle::bradley().unwrap();
    let course = Course::builtin("munson").unwrap();
    // The driver file's schedule covers 30 km/h: no relay test inside the timing.
    let opts = LapOptions::default();
    let r = run_lap(&v, &course, 30.0, &opts, &mut |_, _, _| {}).unwrap();
    eprintln!("lap: {:.1} s simulated (incl. 300 m run-in)", r.sim_time_s);
    let mut g = c.benchmark_group("munson_lap_30kph");
    g.sample_size(10);
    g.bench_function("no_recording", |b| {
        b.iter(|| run_lap(&v, &course, 30.0, &opts, &mut |_, _, _| {}).unwrap())
    });
    let dir = std::env::temp_dir().join(format!("tracksim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lap.rrd");
    g.bench_function("rerun_recording_50hz", |b| {
        b.iter(|| {
            let target = RecordTarget {
                rrd: Some(path.clone()),
                rate_hz: tracksim::record::DEFAULT_RECORD_RATE_HZ,
                ..RecordTarget::default()
            };
            let mut rec = RunRecorder::open(&target, &v, "bench", &[], true, opts.dt_s).unwrap();
            let r = run_lap(&v, &course, 30.0, &opts, &mut |sim, s, d| {
                rec.step(sim, s, d, 0.0)
            });
            rec.finish().unwrap();
            r.unwrap()
        })
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(std::time::Duration::from_secs(8)).warm_up_time(std::time::Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
