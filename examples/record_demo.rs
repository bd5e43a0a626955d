//! Records the synthetic circle run (40 signals, a look-ahead point, events and a per-metre
//! profile) so the recording machinery can be checked with the real Rerun tools.
//!
//! ```text
//! cargo run --release --example record_demo -- [OUT.rrd] [ROWS] [--csv OUT.csv] [--null] [--connect URL] [--distance]
//! pip install rerun-sdk==0.36.3   # the viewer and CLI matching the Rerun SDK crates (re_sdk 0.36.3)
//! rerun rrd verify OUT.rrd
//! rerun OUT.rrd
//! ```
//! Defaults: `record_demo.rrd`, 15,000 rows (five minutes at 50 Hz). It prints the wall time
//! of the recording loop plus `finish`, the time per row and the file size per row.

use std::time::Instant;

use tracksim::record::synthetic::CircleRun;
use tracksim::record::{
    CsvRecorder, EventLevel, NullRecorder, OpenOn, Recorder, RerunOptions, RerunRecorder, RunMeta,
};

/// Course points drawn for the demo circle.
const COURSE_POINTS: usize = 720;
/// Rows recorded when no count is given: 5 min at 50 Hz.
const DEFAULT_ROWS: u64 = 15_000;
/// Elevation exaggeration for the 3-D view of the demo (an 8 m hill on a 400 m circle).
const DEMO_EXAGGERATION: f64 = 5.0;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let flag = |name: &str| {
        args.iter()
            .position(|a| a == name)
            .and_then(|i| args.get(i + 1).cloned())
    };
    let positional: Vec<&String> = args
        .iter()
        .enumerate()
        .filter(|(i, a)| {
            !a.starts_with("--")
                && (*i == 0 || !matches!(args[i - 1].as_str(), "--csv" | "--connect"))
        })
        .map(|(_, a)| a)
        .collect();
    let out = positional
        .first()
        .map(|s| s.to_string())
        .unwrap_or_else(|| "record_demo.rrd".into());
    let rows: u64 = match positional.get(1) {
        Some(s) => s.parse()?,
        None => DEFAULT_ROWS,
    };

    let options = RerunOptions {
        elevation_exaggeration: DEMO_EXAGGERATION,
        open_on: if args.iter().any(|a| a == "--distance") {
            OpenOn::Distance
        } else {
            OpenOn::SimTime
        },
        ..RerunOptions::default()
    };
    let (mut rec, what): (Box<dyn Recorder>, String) = if args.iter().any(|a| a == "--null") {
        (Box::new(NullRecorder), "null".into())
    } else if let Some(path) = flag("--csv") {
        (Box::new(CsvRecorder::create(&path)?), path)
    } else if let Some(url) = flag("--connect") {
        let live = RerunOptions {
            elevation_exaggeration: DEMO_EXAGGERATION,
            ..RerunOptions::live()
        };
        (Box::new(RerunRecorder::connect(&url, live)?), url)
    } else {
        (
            Box::new(RerunRecorder::to_file(&out, options)?),
            out.clone(),
        )
    };

    let run = CircleRun::default();
    let course = run.course(COURSE_POINTS);
    let meta = RunMeta {
        run_name: "record_demo circle",
        signals: CircleRun::signals(),
        course: &course,
        course_closed: true,
        footprint: CircleRun::footprint(),
    };
    let mut values = vec![0.0; meta.signals.len()];

    let start = Instant::now();
    rec.begin(&meta)?;
    let mut range = 1;
    for k in 0..rows {
        let (t, d, pose) = run.sample(k, &mut values);
        rec.record(t, d, pose, &values);
        // A fake range shift every 30 s of simulated time.
        if k > 0 && k % 1500 == 0 {
            let next = range % 3 + 1;
            rec.event(t, EventLevel::Info, &format!("range {range} -> {next}"));
            range = next;
        }
    }
    rec.event(rows as f64 * run.dt_s, EventLevel::Warn, "demo run ended");
    // A per-metre "quasi-dynamic" profile of speed over the first lap.
    let lap_m = std::f64::consts::TAU * run.radius_m;
    let dist: Vec<f64> = (0..lap_m as usize).map(|m| m as f64).collect();
    let speed: Vec<f64> = dist.iter().map(|d| 0.5 + 0.5 * (d / 50.0).sin()).collect();
    rec.profile("quasi", &dist, &[("vehicle/speed", &speed)])?;
    let summary = rec.finish()?;
    let secs = start.elapsed().as_secs_f64();

    let samples = rows * meta.signals.len() as u64;
    println!("recorder      {what}");
    println!("rows          {rows} x {} signals", meta.signals.len());
    println!("wall time     {secs:.3} s (begin + record + finish)");
    println!("per row       {:.1} ns", secs * 1e9 / rows as f64);
    println!("per sample    {:.1} ns", secs * 1e9 / samples as f64);
    println!("files         {:?}", summary.files);
    println!(
        "bytes         {} ({:.2} B/row, {:.2} B/sample)",
        summary.bytes,
        summary.bytes as f64 / rows as f64,
        summary.bytes as f64 / samples as f64
    );
    Ok(())
}
