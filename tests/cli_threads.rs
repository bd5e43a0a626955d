//! The worker count (`--threads N`, `TRACKSIM_THREADS`) changes only the wall time: `compare`
//! gives the same numbers, to the bit, on 1, 2 and 8 workers.

use serde_json::Value;

/// Removes what is allowed to differ between runs: wall times and the thread count itself.
fn without_timing(v: &mut Value) {
    match v {
        Value::Object(m) => {
            m.remove("timing");
            m.retain(|k, _| !k.starts_with("wall_time"));
            m.values_mut().for_each(without_timing);
        }
        Value::Array(a) => a.iter_mut().for_each(without_timing),
        _ => {}
    }
}

/// `tracksim compare --json` (all eight Table 1 targets) with `args` and `env`.
fn compare(args: &[&str], env: Option<&str>) -> (Value, u64) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_tracksim"));
    cmd.args(["compare", "--json"]).args(args);
    cmd.env_remove("TRACKSIM_THREADS");
    if let Some(n) = env {
        cmd.env("TRACKSIM_THREADS", n);
    }
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let used = v["timing"]["threads"].as_u64().unwrap();
    without_timing(&mut v);
    (v, used)
}

#[test]
fn compare_gives_identical_numbers_on_1_2_and_8_workers() {
    let (one, used1) = compare(&["--threads", "1"], None);
    let (two, used2) = compare(&[], Some("2"));
    // The flag wins over the environment variable.
    let (eight, used8) = compare(&["--threads", "8"], Some("1"));
    assert_eq!((used1, used2, used8), (1, 2, 8));
    assert_eq!(one["rows"].as_array().unwrap().len(), 8, "{one}");
    assert_eq!(one, two, "1 vs 2 workers");
    assert_eq!(one, eight, "1 vs 8 workers");
}

#[test]
fn a_bad_thread_count_is_refused_naming_the_variable() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(["compare", "--json"])
        .env("TRACKSIM_THREADS", "0")
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("TRACKSIM_THREADS") || err.contains("--threads"),
        "{err}"
    );
    assert!(err.contains("at least 1"), "{err}");
}
