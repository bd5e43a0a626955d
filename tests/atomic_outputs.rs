//! Outputs are written under a partial name and renamed on success: a failed or killed run
//! never replaces a good earlier file, and keeps what it recorded under the partial name.

mod common;

use std::path::{Path, PathBuf};

use common::tracksim;
use tracksim::files::partial_path;

/// A good earlier output's contents.
const OLD: &str = "an earlier run's good output\n";

/// The embedded vehicle made 100 times heavier: it cannot pull away, so every run fails.
fn stalling_vehicle(dir: &Path) -> PathBuf {
    // the mass band goes too: 100 times the mass lies far outside it
    let text: String = tracksim::vehicle::BRADLEY_M2A2_TOML
        .replacen("mass_kg = 30100.0", "mass_kg = 3010000.0", 1)
        .lines()
        .filter(|l| !l.starts_with("mass_kg_band"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(
        text,
        tracksim::vehicle::BRADLEY_M2A2_TOML,
        "the mass line moved"
    );
    let p = dir.join("stalling.toml");
    std::fs::write(&p, text).unwrap();
    p
}

fn old_file(p: &Path) {
    std::fs::write(p, OLD).unwrap();
}

fn assert_old(p: &Path) {
    assert_eq!(
        std::fs::read_to_string(p).unwrap(),
        OLD,
        "{} was replaced",
        p.display()
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Runs a command expected to fail; returns its stderr.
fn fails(args: &[&str]) -> String {
    let out = tracksim(args);
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!out.status.success(), "{args:?} succeeded: {err}");
    err
}

#[test]
fn failed_lap_keeps_the_earlier_csv_and_says_where_its_rows_are() {
    let dir = tempfile::tempdir().unwrap();
    let v = stalling_vehicle(dir.path());
    let csv = dir.path().join("run.csv");
    let events = dir.path().join("run.events.csv");
    old_file(&csv);
    old_file(&events);
    let err = fails(&["--vehicle", s(&v), "lap", "--csv", s(&csv)]);
    assert_old(&csv);
    assert_old(&events);
    let partial = partial_path(&csv);
    assert!(err.contains(s(&partial)), "{err}");
    let kept = std::fs::read_to_string(&partial).unwrap();
    assert!(kept.starts_with("time_s,distance_m"), "{kept}");
    let kept_events = std::fs::read_to_string(partial_path(&events)).unwrap();
    assert!(kept_events.contains("ERROR"), "{kept_events}");
}

#[test]
fn failed_lap_keeps_the_earlier_rrd() {
    let dir = tempfile::tempdir().unwrap();
    let v = stalling_vehicle(dir.path());
    let rrd = dir.path().join("lap.rrd");
    old_file(&rrd);
    let err = fails(&["--vehicle", s(&v), "lap", "--rrd", s(&rrd)]);
    assert_old(&rrd);
    let partial = partial_path(&rrd);
    assert!(err.contains(s(&partial)), "{err}");
    assert!(std::fs::metadata(&partial).unwrap().len() > 0);
}

#[test]
fn failed_maneuver_keeps_the_earlier_rrd() {
    let dir = tempfile::tempdir().unwrap();
    let v = stalling_vehicle(dir.path());
    let rrd = dir.path().join("maneuver.rrd");
    old_file(&rrd);
    fails(&["--vehicle", s(&v), "maneuver", "--rrd", s(&rrd)]);
    assert_old(&rrd);
}

#[test]
fn failed_compare_keeps_the_earlier_rrd_and_plots() {
    let dir = tempfile::tempdir().unwrap();
    let v = stalling_vehicle(dir.path());
    let rrd = dir.path().join("compare.rrd");
    let plots = dir.path().join("plots");
    std::fs::create_dir(&plots).unwrap();
    let png = plots.join("fuel_economy.png");
    old_file(&rrd);
    old_file(&png);
    fails(&[
        "--vehicle",
        s(&v),
        "compare",
        "--speeds",
        "20",
        "--rrd",
        s(&rrd),
        "--plots",
        s(&plots),
    ]);
    assert_old(&rrd);
    assert_old(&png);
}

#[test]
fn failed_tune_keeps_the_earlier_driver_file() {
    let dir = tempfile::tempdir().unwrap();
    let v = stalling_vehicle(dir.path());
    let out = dir.path().join("driver.toml");
    old_file(&out);
    fails(&[
        "--vehicle",
        s(&v),
        "tune",
        "--speeds",
        "20",
        "--out",
        s(&out),
    ]);
    assert_old(&out);
}

#[test]
fn a_successful_lap_replaces_the_csv_and_leaves_no_partial_file() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("run.csv");
    old_file(&csv);
    let out = tracksim(&[
        "lap",
        "--course",
        "straight-2km",
        "--csv",
        s(&csv),
        "--record-hz",
        "1",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(std::fs::read_to_string(&csv).unwrap().starts_with("time_s"));
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".partial"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

/// A killed run leaves the earlier file and its own recording, readable as far as it got, in
/// the partial file (the stream header first).
#[cfg(unix)]
#[test]
fn killed_lap_keeps_the_earlier_rrd_and_its_partial_recording() {
    let dir = tempfile::tempdir().unwrap();
    let rrd = dir.path().join("lap.rrd");
    old_file(&rrd);
    let partial = partial_path(&rrd);
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(["lap", "--laps", "50", "--rrd", s(&rrd)])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .unwrap();
    // Wait until the run has written part of its recording, then kill it (SIGKILL).
    let t0 = std::time::Instant::now();
    while std::fs::metadata(&partial).map_or(0, |m| m.len()) < 1_000_000 {
        assert!(t0.elapsed().as_secs() < 120, "no recording appeared");
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    assert_old(&rrd);
    let head = std::fs::read(&partial).unwrap();
    // Rerun's stream header: the magic `RRF2`, then the encoder version.
    assert_eq!(&head[..4], b"RRF2");
}
