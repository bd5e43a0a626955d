//! A full Munson lap at 30 km/h with the PID path follower (speed-loop gains from the driver
//! file's schedule), without recording and with the Rerun file recorder at the default rate
//! (all plots as components of one `signals` entity). Target: at least 5,000x real time;
//! recording adds at most 50 %.
//!
//! Besides criterion's two timings, the bench prints the recording overhead from paired runs:
//! on this 2-vCPU machine the speed of a lap without recording flips between about 60 and 95 ms
//! from one second to the next (the two vCPUs do not run at the same speed, and which one the
//! simulation thread lands on changes), so the ratio of two timings taken 8 s apart says as much
//! about the machine as about the recorder. Each pair times a lap without and a lap with the
//! recorder back to back, in alternating order (ABBA), and the overhead is the median of the
//! pairs' ratios, with its quartiles.

use std::path::Path;
use std::time::{Duration, Instant};

use criterion::{criterion_group, criterion_main, Criterion};
use tracksim::cli::record_run::{RecordTarget, RunRecorder};
use tracksim::course::Course;
use tracksim::sim::lap::{run_lap, LapOptions};
use tracksim::vehicle::model::Vehicle;

/// Lap pairs timed for the paired overhead figure (about 6 s on this machine).
const OVERHEAD_PAIRS: usize = 32;

/// Target speed of the benchmark lap, km/h.
const SPEED_KPH: f64 = 30.0;

fn bare_lap(v: &Vehicle, course: &Course, opts: &LapOptions) -> Duration {
    let t0 = Instant::now();
    run_lap(v, course, SPEED_KPH, opts, &mut |_, _, _| {}).unwrap();
    t0.elapsed()
}

/// A lap recorded to `path` at the default rate, including opening and finishing the file.
fn recorded_lap(v: &Vehicle, course: &Course, opts: &LapOptions, path: &Path) -> Duration {
    let t0 = Instant::now();
    let target = RecordTarget {
        rrd: Some(path.to_path_buf()),
        rate_hz: tracksim::record::DEFAULT_RECORD_RATE_HZ,
        ..RecordTarget::default()
    };
    let mut rec = RunRecorder::open(&target, v, "bench", &[], true, opts.dt_s).unwrap();
    let r = run_lap(v, course, SPEED_KPH, opts, &mut |sim, s, d| {
        rec.step(sim, s, d, 0.0)
    });
    rec.finish().unwrap();
    r.unwrap();
    t0.elapsed()
}

/// The value at fraction `q` of the sorted `xs` (nearest rank).
fn quantile(xs: &[f64], q: f64) -> f64 {
    xs[((xs.len() - 1) as f64 * q).round() as usize]
}

fn paired_overhead(v: &Vehicle, course: &Course, opts: &LapOptions, path: &Path) {
    let mut ratios: Vec<f64> = (0..OVERHEAD_PAIRS)
        .map(|i| {
            let (bare, rec) = if i % 2 == 0 {
                let b = bare_lap(v, course, opts);
                (b, recorded_lap(v, course, opts, path))
            } else {
                let r = recorded_lap(v, course, opts, path);
                (bare_lap(v, course, opts), r)
            };
            rec.as_secs_f64() / bare.as_secs_f64()
        })
        .collect();
    ratios.sort_by(f64::total_cmp);
    let pct = |r: f64| (r - 1.0) * 100.0;
    eprintln!(
        "recording overhead, {OVERHEAD_PAIRS} ABBA pairs: median {:+.0} % (quartiles {:+.0} % to {:+.0} %; \
         range {:+.0} % to {:+.0} %); target +50 %",
        pct(quantile(&ratios, 0.5)),
        pct(quantile(&ratios, 0.25)),
        pct(quantile(&ratios, 0.75)),
        pct(ratios[0]),
        pct(ratios[ratios.len() - 1]),
    );
}

fn bench(c: &mut Criterion) {
    let v = Vehicle::bradley().unwrap();
    let course = Course::builtin("munson").unwrap();
    // The driver file's schedule covers 30 km/h: no relay test inside the timing.
    let opts = LapOptions::default();
    let r = run_lap(&v, &course, SPEED_KPH, &opts, &mut |_, _, _| {}).unwrap();
    eprintln!("lap: {:.1} s simulated (incl. 300 m run-in)", r.sim_time_s);
    let dir = std::env::temp_dir().join(format!("tracksim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("lap.rrd");
    let mut g = c.benchmark_group("munson_lap_30kph");
    g.sample_size(10);
    g.bench_function("no_recording", |b| {
        b.iter(|| run_lap(&v, &course, SPEED_KPH, &opts, &mut |_, _, _| {}).unwrap())
    });
    g.bench_function("rerun_recording_50hz", |b| {
        b.iter(|| recorded_lap(&v, &course, &opts, &path))
    });
    g.finish();
    paired_overhead(&v, &course, &opts, &path);
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(8)).warm_up_time(Duration::from_secs(1));
    targets = bench
}
criterion_main!(benches);
