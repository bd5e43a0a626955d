//! Recording overhead: 600,000 rows x 40 signals (a 10-minute lap at a 1 kHz step, recorded
//! undecimated) through the null recorder and the Rerun file recorder.
//!
//! The rows are generated up front (1,024 distinct rows cycled), so the loop measures the
//! recorder, not the synthetic signal generator. Per-sample cost = (rerun - null) / (rows x 40).
//! The Rerun case also prints the file size per sample once.
//!
//! ```text
//! cargo bench --bench record
//! ```

use std::time::Duration;

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use tracksim::record::synthetic::CircleRun;
use tracksim::record::{NullRecorder, Pose2, Recorder, RerunOptions, RerunRecorder, RunMeta};

/// Rows per run: 10 minutes at a 1 kHz integration step.
const ROWS: u64 = 600_000;
/// Distinct precomputed rows cycled through.
const DISTINCT_ROWS: usize = 1_024;
/// Samples per benchmark case; each Rerun sample is a full 600k-row recording.
const SAMPLES: usize = 10;
/// Measurement time per case.
const MEASURE: Duration = Duration::from_secs(30);

struct Rows {
    values: Vec<f64>,
    poses: Vec<Pose2>,
    n: usize,
    dt_s: f64,
    speed_mps: f64,
}

fn rows() -> Rows {
    let run = CircleRun {
        dt_s: 1e-3,
        ..CircleRun::default()
    };
    let n = CircleRun::signals().len();
    let mut values = vec![0.0; DISTINCT_ROWS * n];
    let mut poses = Vec::with_capacity(DISTINCT_ROWS);
    for (k, row) in values.chunks_mut(n).enumerate() {
        poses.push(run.sample(k as u64, row).2);
    }
    Rows {
        values,
        poses,
        n,
        dt_s: run.dt_s,
        speed_mps: run.speed_mps,
    }
}

fn drive(rec: &mut dyn Recorder, rows: &Rows, course: &[[f64; 3]]) {
    let meta = RunMeta {
        run_name: "bench",
        signals: CircleRun::signals(),
        course,
        course_closed: true,
        footprint: CircleRun::footprint(),
    };
    rec.begin(&meta).unwrap();
    for k in 0..ROWS {
        let i = k as usize % DISTINCT_ROWS;
        let t = k as f64 * rows.dt_s;
        rec.record(
            t,
            t * rows.speed_mps,
            rows.poses[i],
            &rows.values[i * rows.n..(i + 1) * rows.n],
        );
    }
}

fn bench(c: &mut Criterion) {
    let rows = rows();
    let course = CircleRun::default().course(720);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bench.rrd");
    let mut group = c.benchmark_group("record_600k_rows_x40");
    group
        .sample_size(SAMPLES)
        .measurement_time(MEASURE)
        .warm_up_time(Duration::from_secs(1))
        .throughput(Throughput::Elements(ROWS * rows.n as u64));
    group.bench_function("null", |b| {
        b.iter(|| {
            let mut rec: Box<dyn Recorder> = Box::new(NullRecorder);
            drive(rec.as_mut(), &rows, &course);
            rec.finish().unwrap()
        })
    });
    let mut reported = false;
    group.bench_function("rerun_file", |b| {
        b.iter(|| {
            let mut rec: Box<dyn Recorder> =
                Box::new(RerunRecorder::to_file(&path, RerunOptions::default()).unwrap());
            drive(rec.as_mut(), &rows, &course);
            let summary = rec.finish().unwrap();
            if !reported {
                let samples = (ROWS * rows.n as u64) as f64;
                eprintln!(
                    "\nrerun file: {} bytes, {:.2} B/sample, {:.1} B/row",
                    summary.bytes,
                    summary.bytes as f64 / samples,
                    summary.bytes as f64 / ROWS as f64
                );
                reported = true;
            }
            summary
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
