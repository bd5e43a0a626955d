//! `tracksim course generate` on the command line: the same seed writes the same bytes, each
//! file loads as a course, `--json` reports every course, and a bad descriptor fails naming the
//! file and key and writes nothing.

use std::process::Command;

use tracksim::course::Course;

fn tracksim() -> Command {
    Command::new(env!("CARGO_BIN_EXE_tracksim"))
}

const DESCRIPTOR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/courses/munson-like.toml");

fn generate(out: &std::path::Path, extra: &[&str]) -> std::process::Output {
    tracksim()
        .args([
            "course", "generate", DESCRIPTOR, "--seed", "11", "--count", "3", "--out",
        ])
        .arg(out)
        .args(extra)
        .output()
        .expect("runs")
}

#[test]
fn the_same_seed_writes_the_same_bytes_and_every_file_loads() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let o = generate(&a, &["--threads", "1"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = generate(&b, &["--threads", "2", "--json"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    let courses = json["courses"].as_array().expect("courses");
    assert_eq!(courses.len(), 3);
    for (i, c) in courses.iter().enumerate() {
        let name = format!("course-{i}.toml");
        let ta = std::fs::read(a.join(&name)).unwrap();
        let tb = std::fs::read(b.join(&name)).unwrap();
        assert_eq!(ta, tb, "{name} differs between runs");
        let course = Course::load(b.join(&name)).expect("loads");
        assert_eq!(
            c["turns"].as_u64(),
            Some(course.stats().turn_count() as u64)
        );
        assert!((c["length_m"].as_f64().unwrap() - 2430.0).abs() < 1e-3);
        assert!(c["attempts"].as_u64().unwrap() >= 1);
    }
    assert!(std::fs::read_dir(&b).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .contains("partial")));
}

#[test]
fn a_bad_descriptor_names_the_key_and_writes_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let bad = dir.path().join("bad.toml");
    let text = std::fs::read_to_string(DESCRIPTOR).unwrap().replace(
        "relief_m = { low = 2.0, high = 15.0,",
        "relief_m = { low = 16.0, high = 15.0,",
    );
    std::fs::write(&bad, text).unwrap();
    let out = dir.path().join("out");
    let o = tracksim()
        .args(["course", "generate"])
        .arg(&bad)
        .args(["--seed", "1", "--out"])
        .arg(&out)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("elevation.relief_m"),
        "{err}"
    );
    assert!(!out.exists(), "nothing is written");
}
