//! The Rerun recorder end to end: a synthetic run written to a temporary `.rrd`, read back by
//! independent tools (the Rerun CLI's `rrd verify` and the Python SDK, installed by the test
//! when missing), its plot names, legends and time axes checked in the blueprint, and the
//! failure paths (bad path, full disk, short rows, a run that never calls `finish`).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::{mpsc, OnceLock};
use std::time::Duration;

use tracksim::record::synthetic::CircleRun;
use tracksim::record::{
    write_memory_recordings, EventLevel, MemoryLayout, OpenOn, Pose2, RecordError, Recorder,
    RerunOptions, RerunRecorder, RunMeta,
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

/// The Rerun Python SDK the recordings are written for (it matches the `re_sdk` crate, 0.36.3).
const RERUN_SDK_VERSION: &str = "0.36.3";

/// A Python interpreter with the Rerun SDK at [`RERUN_SDK_VERSION`], which also runs the Rerun
/// CLI (`python -m rerun_cli`): `$RERUN_PYTHON`, else `python3` when it has that version, else
/// a virtual environment this test makes once in the build's scratch folder with
/// `pip install rerun-sdk==0.36.3`. `None` (the caller skips, saying why) when none of these
/// works, e.g. without Python or network.
fn rerun_python() -> Option<PathBuf> {
    static PYTHON: OnceLock<Option<PathBuf>> = OnceLock::new();
    PYTHON.get_or_init(find_or_install_rerun_sdk).clone()
}

fn has_rerun_sdk(py: &Path) -> bool {
    Command::new(py)
        .args([
            "-c",
            "import sys, rerun, rerun.experimental; sys.exit(rerun.__version__ != sys.argv[1])",
            RERUN_SDK_VERSION,
        ])
        .output()
        .is_ok_and(|o| o.status.success())
}

fn find_or_install_rerun_sdk() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("RERUN_PYTHON") {
        let p = PathBuf::from(p);
        if has_rerun_sdk(&p) {
            return Some(p);
        }
        eprintln!(
            "RERUN_PYTHON={} has no rerun-sdk {RERUN_SDK_VERSION}",
            p.display()
        );
    }
    if has_rerun_sdk(Path::new("python3")) {
        return Some("python3".into());
    }
    let venv =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("rerun-sdk-{RERUN_SDK_VERSION}"));
    let py = venv.join("bin/python");
    if has_rerun_sdk(&py) {
        return Some(py);
    }
    // Built beside and renamed, so an interrupted install is never taken for a finished one.
    let partial = venv.with_extension(format!("partial-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&partial);
    eprintln!(
        "installing rerun-sdk=={RERUN_SDK_VERSION} into {}",
        venv.display()
    );
    let made = Command::new("python3")
        .arg("-m")
        .arg("venv")
        .arg(&partial)
        .status()
        .is_ok_and(|s| s.success())
        && Command::new(partial.join("bin/python"))
            .args(["-m", "pip", "install", "--quiet", "--timeout", "60"])
            .arg(format!("rerun-sdk=={RERUN_SDK_VERSION}"))
            .status()
            .is_ok_and(|s| s.success());
    if !made {
        eprintln!(
            "could not install rerun-sdk=={RERUN_SDK_VERSION} (no python3 -m venv, or no network)"
        );
        let _ = std::fs::remove_dir_all(&partial);
        return None;
    }
    if std::fs::rename(&partial, &venv).is_err() {
        // Another test process finished first; use its environment.
        let _ = std::fs::remove_dir_all(&partial);
    }
    has_rerun_sdk(&py).then_some(py)
}

/// Runs the Rerun CLI of `py`'s SDK with `args` on `path`.
fn rerun_cli(py: &Path, args: &[&str], path: &Path) -> std::process::Output {
    Command::new(py)
        .args(["-m", "rerun_cli"])
        .args(args)
        .arg(path)
        .output()
        .unwrap()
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

    let Some(py) = rerun_python() else {
        eprintln!(
            "skipped rrd verify and Python read-back: no rerun-sdk {RERUN_SDK_VERSION} \
             (set RERUN_PYTHON to an interpreter that has it)"
        );
        return;
    };
    let out = rerun_cli(&py, &["rrd", "verify"], &path);
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "rrd verify failed: {text}");
    let stats = rerun_cli(&py, &["rrd", "stats"], &path);
    let stats = String::from_utf8_lossy(&stats.stdout);
    assert!(
        stats.contains("StoreId(Blueprint"),
        "no blueprint store in\n{stats}"
    );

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
# Per visualizer: the component it draws and its legend (series names); per view: its class;
# per time-axis property: its view, link and the kind of each end of its range.
source, legend, views, axes = {}, {}, {}, {}
def kinds(union):
    names = {union.type.type_codes[i]: union.type.field(i).name for i in range(union.type.num_fields)}
    return [names[c] for c in union.type_codes.to_pylist()]
for chunk in reader.stream(store=reader.blueprints()[0]):
    rb = chunk.to_record_batch()
    e = str(chunk.entity_path)
    for n in rb.schema.names:
        if n.endswith("component_map"):
            for row in rb.column(n).to_pylist():
                mapped += [m["source_component"] for m in row if m["target"] == "Scalars:scalars"]
                source[e] = [m["source_component"] for m in row][0]
    if "SeriesLines:names" in rb.schema.names:
        legend[e] = rb.column("SeriesLines:names").to_pylist()[-1]
    if "ViewBlueprint:class_identifier" in rb.schema.names:
        views[e] = rb.column("ViewBlueprint:class_identifier").to_pylist()[-1][0]
    if e.endswith("/TimeAxis"):
        r = rb.column("TimeAxis:view_range").values
        axes[e[: -len("/TimeAxis")]] = {
            "link": rb.column("TimeAxis:link").to_pylist()[-1],
            "start": kinds(r.field("start")),
            "end": kinds(r.field("end")),
        }
legends = {source[e]: names for e, names in legend.items() if e in source}
print(json.dumps({"rows": rows, "first": repr(values[0][1]), "last": repr(values[-1][1]), "n": len(values),
                  "plotted": sorted(plotted), "mapped": sorted(mapped), "legends": legends,
                  "plot_views": sorted(v for v, c in views.items() if c == "TimeSeries"),
                  "axes": axes}))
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

    // Plots are named by what they hold (the signal table's plot names), and each legend names
    // every series of its plot by the signal's label and unit, in signal order.
    let plotted: Vec<&str> = plotted.iter().map(|v| v.as_str().unwrap()).collect();
    for name in ["transmission/state", "tracks/speed", "driver/controls"] {
        assert!(plotted.contains(&name), "no plot {name}: {report}");
    }
    assert!(
        plotted.iter().all(|n| !n.contains("_more")),
        "a plot name made of a signal path and a count: {plotted:?}"
    );
    let signals = CircleRun::signals();
    for plot in &plotted {
        let expected: Vec<String> = signals
            .signals()
            .iter()
            .filter(|s| s.plot == Some(*plot) || (s.plot.is_none() && s.entity == *plot))
            .map(|s| s.display_name())
            .collect();
        if !expected.is_empty() {
            assert_eq!(
                report["legends"][*plot],
                serde_json::json!(expected),
                "legend of {plot}: {report}"
            );
        }
    }
    assert_eq!(
        report["legends"]["transmission/state"]
            .as_array()
            .map(Vec::len),
        Some(5),
        "{report}"
    );

    // Every plot view opens on the whole run: its own time axis, unbounded at both ends.
    let views = report["plot_views"].as_array().unwrap();
    assert_eq!(views.len(), plotted.len(), "one view per plot: {report}");
    for view in views {
        let axis = &report["axes"][view.as_str().unwrap()];
        assert_eq!(
            axis["start"],
            serde_json::json!(["Infinite"]),
            "{view}: {axis}"
        );
        assert_eq!(
            axis["end"],
            serde_json::json!(["Infinite"]),
            "{view}: {axis}"
        );
        // LinkAxis::Independent (a linked axis would ignore the view's own range).
        assert_eq!(axis["link"], serde_json::json!([1]), "{view}: {axis}");
    }
}

/// Regression: `finish` once deadlocked when every block came back to a full return pool.
/// Memory recordings (the laps of `tracksim compare`) go into one uncompressed file, each as its
/// own recording, after the one layout they share, and the file reads back with Rerun's tools.
#[test]
fn memory_recordings_are_written_into_one_uncompressed_rrd_with_one_layout() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("laps.rrd");
    let rows = 300;
    let options = RerunOptions {
        blueprint: false,
        ..small_blocks()
    };
    let mut recordings = Vec::new();
    for name in ["lap one", "lap two"] {
        let (rec, storage) = RerunRecorder::to_memory(name, options).unwrap();
        let mut rec: Box<dyn Recorder> = Box::new(rec);
        record(rec.as_mut(), rows);
        assert_eq!(rec.finish().unwrap().rows, rows);
        recordings.push(storage);
    }
    let layout = MemoryLayout::new(CircleRun::signals(), OpenOn::SimTime).unwrap();
    let written = write_memory_recordings(&path, Some(&layout), &recordings).unwrap();
    let bytes = std::fs::read(&path).unwrap();
    assert_eq!(written, bytes.len() as u64);
    assert!(bytes.len() as u64 > 2 * rows * 40, "{} bytes", bytes.len());
    assert_eq!(&bytes[..4], b"RRF2", "Rerun stream header");
    assert_eq!(bytes[8], 0, "written uncompressed");

    let Some(py) = rerun_python() else {
        eprintln!("skipped rrd verify: no rerun-sdk {RERUN_SDK_VERSION}");
        return;
    };
    let out = rerun_cli(&py, &["rrd", "verify"], &path);
    assert!(
        out.status.success(),
        "rrd verify failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stats = rerun_cli(&py, &["rrd", "stats"], &path);
    let stats = String::from_utf8_lossy(&stats.stdout);
    let stores = |kind: &str| {
        stats
            .matches(&format!("Footer manifest for StoreId({kind}"))
            .count()
    };
    assert_eq!(stores("Recording"), 2, "{stats}");
    assert_eq!(stores("Blueprint"), 1, "one shared layout in\n{stats}");
}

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
    // A recorder dropped without `finish` never puts its file in place: the recording is in
    // the partial file.
    assert!(!path.exists());
    let path = tracksim::files::partial_path(&path);
    let dropped = std::fs::metadata(&path).unwrap().len() as f64;
    // Same data; sizes differ only by random ids and compression noise.
    assert!(
        (dropped - done).abs() < 0.05 * done,
        "dropped {dropped} vs finished {done}"
    );
    match rerun_python() {
        Some(py) => {
            let out = rerun_cli(&py, &["rrd", "verify"], &path);
            assert!(
                out.status.success(),
                "dropped recording does not verify: {}",
                String::from_utf8_lossy(&out.stderr)
            );
        }
        None => eprintln!("skipped rrd verify: no rerun-sdk {RERUN_SDK_VERSION}"),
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
