//! `--realtime`: a lap paced to the wall clock takes at least (about) its simulated time, and
//! gives the same result as an unpaced one. `--connect` without a viewer is a clear error.

use std::process::Command;

use tracksim::course::Course;
use tracksim::sim::lap::{run_lap, LapOptions};
use tracksim::vehicle::model::Vehicle;

/// A 12 m level straight: a few seconds of simulated time from rest at 15 km/h.
const SHORT_COURSE: &str = r#"
name = "straight-12m"
source = "test course of this test: a 12 m level straight, geometry by definition"
closed = false

[[segment]]
name = "S"
type = "straight"
length_m = 12.0
"#;

#[test]
fn realtime_lap_takes_its_simulated_time_and_changes_no_result() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("straight-12m.toml");
    std::fs::write(&path, SHORT_COURSE).unwrap();
    let course = Course::load(&path).unwrap();
    let v = Vehicle::bradley().unwrap();
    let fast = run_lap(&v, &course, 15.0, &LapOptions::default(), &mut |_, _, _| {}).unwrap();
    let opts = LapOptions {
        realtime: true,
        ..LapOptions::default()
    };
    let t0 = std::time::Instant::now();
    let paced = run_lap(&v, &course, 15.0, &opts, &mut |_, _, _| {}).unwrap();
    let wall = t0.elapsed().as_secs_f64();
    assert!(paced.completed, "{paced:?}");
    assert!(
        (1.0..20.0).contains(&paced.sim_time_s),
        "a short run: {} s",
        paced.sim_time_s
    );
    assert!(
        wall >= 0.9 * paced.sim_time_s,
        "wall {wall} s for {} s simulated",
        paced.sim_time_s
    );
    // pacing only sleeps: the same bits come out
    assert_eq!(paced.fuel_l.to_bits(), fast.fuel_l.to_bits());
    assert_eq!(paced.sim_time_s.to_bits(), fast.sim_time_s.to_bits());
}

#[test]
fn connect_without_a_viewer_is_a_clear_error() {
    // Port 1 (tcpmux) has no Rerun viewer.
    let out = Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args([
            "lap",
            "--course",
            "circle-50m",
            "--connect",
            "rerun+http://127.0.0.1:1/proxy",
        ])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("127.0.0.1:1") && err.contains("no viewer listens"),
        "{err}"
    );
}
