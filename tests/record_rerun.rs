//! The Rerun recorder end to end: a synthetic run written to a temporary `.rrd`, read back by
//! independent tools when they are installed (the Rerun CLI's `rrd verify` and the Python SDK),
//! and the failure paths (bad path, full disk, short rows, a run that never calls `finish`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::mpsc;
use std::time::Duration;

use tracksim::record::synthetic::CircleRun;
use tracksim::record::{
    EventLevel, Pose2, RecordError, Recorder, RerunOptions, RerunRecorder, RunMeta,
};

/// Course points of the synthetic circle.
const COURSE_POINTS: usize = 360;
/// How long a finish may take before the test calls it a deadlock (debug build, 2 cores).
const FINISH_TIMEOUT: Duration = Duration::from_secs(120);
/// Index of `engine/speed` in the demo signal set.
const ENGINE_SPEED: usize = 4;

fn meta(course: &[[f64; 3]]) -> RunMeta<'_> {
    RunMeta {
        run_name: "record_rerun test",
        signals: CircleRun::signals(),
        course,
        course_closed: true,
        footprint: CircleRun::footprint(),
    }
}

/// Records `rows` synthetic samples with `options`, two events and a profile; returns the
/// value of `engine/speed` at the first and last row.
fn record(rec: &mut dyn Recorder, rows: u64) -> (f64, f64) {
    let run = CircleRun::default();
    let course = run.course(COURSE_POINTS);
    rec.begin(&meta(&course)).unwrap();
    let mut v = vec![0.0; CircleRun::signals().len()];
    let (mut first, mut last) = (f64::NAN, f64::NAN);
    for k in 0..rows {
        let (t, d, pose) = run.sample(k, &mut v);
        rec.record(t, d, pose, &v);
        if k == 0 {
            first = v[ENGINE_SPEED];
        }
        last = v[ENGINE_SPEED];
    }
    rec.event(1.0, EventLevel::Info, "range 1 -> 2");
    rec.event(2.0, EventLevel::Warn, "adhesion limit");
    let dist: Vec<f64> = (0..100).map(f64::from).collect();
    let speed: Vec<f64> = dist.iter().map(|d| d * 0.1).collect();
    rec.profile("quasi", &dist, &[("vehicle/speed", &speed)])
        .unwrap();
    (first, last)
}

fn small_blocks() -> RerunOptions {
    // Several full blocks and a partial last one.
    RerunOptions {
        block_rows: 256,
        ..RerunOptions::default()
    }
}

/// The Rerun CLI shipped with the project (`../shared/tools/rerun-cli`), if present.
fn rerun_cli() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/tools/rerun-cli");
    p.exists().then_some(p)
}

/// A Python interpreter that can `import rerun`: `$RERUN_PYTHON`, the CLI's venv, or python3.
fn rerun_python() -> Option<PathBuf> {
    let mut candidates: Vec<PathBuf> = Vec::new();
    if let Ok(p) = std::env::var("RERUN_PYTHON") {
        candidates.push(p.into());
    }
    if let Ok(home) = std::env::var("HOME") {
        candidates.push(Path::new(&home).join(".cache/rerun-sdk-0.36.3/bin/python"));
    }
    candidates.push("python3".into());
    candidates.into_iter().find(|py| {
        Command::new(py)
            .args(["-c", "import rerun.experimental"])
            .output()
            .is_ok_and(|o| o.status.success())
    })
}

#[test]
fn synthetic_run_writes_a_readable_rrd() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.rrd");
    let rows = 1_000;
    let mut rec: Box<dyn Recorder> =
        Box::new(RerunRecorder::to_file(&path, small_blocks()).unwrap());
    let (first, last) = record(rec.as_mut(), rows);
    let summary = rec.finish().unwrap();

    assert_eq!(summary.rows, rows);
    assert_eq!(summary.events, 2);
    assert_eq!(summary.profiles, 1);
    assert_eq!(summary.files, vec![path.clone()]);
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(summary.bytes, bytes.len() as u64);
    // Every scalar costs bytes: a file far smaller than one byte per sample lost data.
    assert!(bytes.len() as u64 > rows * 40, "{} bytes", bytes.len());
    assert_eq!(&bytes[..4], b"RRF2", "Rerun stream header");
    // fourcc, version, then the encoding options: compression off (0; LZ4 is 1), protobuf
    assert_eq!(bytes[8], 0, "written uncompressed (record::rerun::sink)");

    match rerun_cli() {
        Some(cli) => {
            let out = Command::new(&cli)
                .args(["rrd", "verify"])
                .arg(&path)
                .output()
                .unwrap();
            let text = String::from_utf8_lossy(&out.stdout).to_string()
                + &String::from_utf8_lossy(&out.stderr);
            assert!(out.status.success(), "rrd verify failed: {text}");
            let stats = Command::new(&cli)
                .args(["rrd", "stats"])
                .arg(&path)
                .output()
                .unwrap();
            let stats = String::from_utf8_lossy(&stats.stdout);
            assert!(
                stats.contains("StoreId(Blueprint"),
                "no blueprint store in\n{stats}"
            );
        }
        None => eprintln!("skipped rrd verify: ../shared/tools/rerun-cli not found"),
    }

    let Some(py) = rerun_python() else {
        eprintln!(
            "skipped Python read-back: no interpreter with the `rerun` package (set RERUN_PYTHON)"
        );
        return;
    };
    let script = r#"
import sys, json
from rerun.experimental import RrdReader
rows = {}
values = []
reader = RrdReader(sys.argv[1])
for chunk in reader.stream():
    rb = chunk.to_record_batch()
    e = str(chunk.entity_path)
    rows[e] = rows.get(e, 0) + rb.num_rows
    # Every plot is a component of /signals; engine speed is alone in its plot (the only rpm
    # signal of the engine), so the component is named by its path and holds one instance.
    if e == "/signals" and "engine/speed" in rb.schema.names and "sim_time" in rb.schema.names:
        t = rb.column("sim_time").to_pylist()
        v = rb.column("engine/speed").to_pylist()
        values += [(tt.total_seconds() if hasattr(tt, "total_seconds") else tt, vv[0]) for tt, vv in zip(t, v)]
values.sort()
# The plot components of /signals, and the components the blueprint's views map onto.
plotted = set()
for chunk in reader.stream():
    if str(chunk.entity_path) == "/signals":
        plotted |= {n for n in chunk.to_record_batch().schema.names if "/" in n}
mapped = []
for chunk in reader.stream(store=reader.blueprints()[0]):
    rb = chunk.to_record_batch()
    for n in rb.schema.names:
        if n.endswith("component_map"):
            for row in rb.column(n).to_pylist():
                mapped += [m["source_component"] for m in row if m["target"] == "Scalars:scalars"]
print(json.dumps({"rows": rows, "first": repr(values[0][1]), "last": repr(values[-1][1]), "n": len(values),
                  "plotted": sorted(plotted), "mapped": sorted(mapped)}))
"#;
    let out = Command::new(&py)
        .args(["-c", script])
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "python: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["n"], rows, "{report}");
    let parse = |k: &str| report[k].as_str().unwrap().parse::<f64>().unwrap();
    assert_eq!(parse("first").to_bits(), first.to_bits(), "{report}");
    assert_eq!(parse("last").to_bits(), last.to_bits(), "{report}");
    assert_eq!(
        report["rows"]["/world/vehicle"], rows,
        "one pose per row: {report}"
    );
    assert_eq!(report["rows"]["/map/vehicle"], rows, "{report}");
    assert_eq!(report["rows"]["/events"], 2, "{report}");
    assert_eq!(
        report["rows"]["/signals"], rows,
        "one signals row per sample: {report}"
    );
    // Each plot view maps its visualizer onto exactly one plot component, and every plot
    // component has one view: a component nobody maps would be recorded but never drawn.
    let plotted = report["plotted"].as_array().unwrap();
    assert!(plotted.len() > 5, "{report}");
    assert_eq!(report["mapped"], report["plotted"], "{report}");
    // 100 profile points plus the style row at the first point.
    assert_eq!(report["rows"]["/vehicle/speed/quasi"], 101, "{report}");
}

/// Regression: `finish` once deadlocked when every block came back to a full return pool.
#[test]
fn finish_returns_when_every_block_comes_back() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tiny-blocks.rrd");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let options = RerunOptions {
            block_rows: 4,
            blocks_in_flight: 1,
            ..RerunOptions::default()
        };
        let mut rec: Box<dyn Recorder> = Box::new(RerunRecorder::to_file(&path, options).unwrap());
        record(rec.as_mut(), 203);
        tx.send(rec.finish().map(|s| s.rows)).unwrap();
    });
    let rows = rx
        .recv_timeout(FINISH_TIMEOUT)
        .expect("finish did not return: writer deadlock");
    assert_eq!(rows.unwrap(), 203);
}

#[test]
fn bad_path_error_names_the_path() {
    let path = "/nonexistent-tracksim-dir/run.rrd";
    let err = RerunRecorder::to_file(path, RerunOptions::default())
        .err()
        .unwrap();
    assert!(matches!(err, RecordError::Create { .. }), "{err}");
    assert!(err.to_string().contains(path), "{err}");
}

#[test]
fn full_disk_error_names_the_path() {
    if !Path::new("/dev/full").exists() {
        eprintln!("skipped: /dev/full not available");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("full.rrd");
    std::os::unix::fs::symlink("/dev/full", &path).unwrap();
    let err = match RerunRecorder::to_file(&path, small_blocks()) {
        Err(e) => e,
        Ok(rec) => {
            let mut rec: Box<dyn Recorder> = Box::new(rec);
            record(rec.as_mut(), 2_000);
            rec.finish().unwrap_err()
        }
    };
    eprintln!("full disk: {err}");
    assert!(err.to_string().contains(&*path.to_string_lossy()), "{err}");
}

#[test]
fn short_row_is_reported_at_finish() {
    let dir = tempfile::tempdir().unwrap();
    let mut rec: Box<dyn Recorder> =
        Box::new(RerunRecorder::to_file(dir.path().join("short.rrd"), small_blocks()).unwrap());
    let course = CircleRun::default().course(COURSE_POINTS);
    rec.begin(&meta(&course)).unwrap();
    rec.record(0.5, 0.0, Pose2::default(), &[1.0, 2.0]);
    let err = rec.finish().unwrap_err();
    assert!(
        matches!(
            err,
            RecordError::RowLength {
                expected: 40,
                got: 2,
                ..
            }
        ),
        "{err}"
    );
}

#[test]
fn dropping_without_finish_keeps_what_was_recorded() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("dropped.rrd");
    let finished = dir.path().join("finished.rrd");
    {
        let mut rec = RerunRecorder::to_file(&path, small_blocks()).unwrap();
        record(&mut rec, 600);
        // Dropped here, as on an early return or a panic in the run.
    }
    let mut rec: Box<dyn Recorder> =
        Box::new(RerunRecorder::to_file(&finished, small_blocks()).unwrap());
    record(rec.as_mut(), 600);
    let done = rec.finish().unwrap().bytes as f64;
    let dropped = std::fs::metadata(&path).unwrap().len() as f64;
    // Same data; sizes differ only by random ids and compression noise.
    assert!(
        (dropped - done).abs() < 0.05 * done,
        "dropped {dropped} vs finished {done}"
    );
    if let Some(cli) = rerun_cli() {
        let ok = Command::new(cli)
            .args(["rrd", "verify"])
            .arg(&path)
            .status()
            .unwrap();
        assert!(ok.success(), "dropped recording does not verify");
    }
}

#[test]
fn bad_viewer_url_names_the_url() {
    let err = RerunRecorder::connect("not a url", RerunOptions::live())
        .err()
        .unwrap();
    assert!(matches!(err, RecordError::Viewer { .. }), "{err}");
    assert!(err.to_string().contains("not a url"), "{err}");
}

#[test]
fn no_viewer_listening_is_an_error_not_a_hang() {
    // Port 1 on localhost: nothing listens there.
    let url = "rerun+http://127.0.0.1:1/proxy";
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        tx.send(RerunRecorder::connect(url, RerunOptions::live()).map(|_| ()))
            .unwrap();
    });
    let result = rx
        .recv_timeout(FINISH_TIMEOUT)
        .expect("connect hung without a viewer");
    let err = result.unwrap_err();
    assert!(err.to_string().contains(url), "{err}");
    assert!(err.to_string().contains("no viewer listens"), "{err}");
}
