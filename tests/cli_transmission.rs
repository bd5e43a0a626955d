//! `tracksim transmission --json`: the public contract fields, and clear errors for bad input.

mod common;
use common::tracksim;

#[test]
fn json_has_the_contract_fields() {
    let out = tracksim(&["transmission", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["unknowns"], 22);
    let ranges = v["ranges"].as_array().unwrap();
    let names: Vec<&str> = ranges.iter().map(|r| r["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["1", "2", "3"], "forward ranges in order");
    let mut prev_end = 0.0;
    for r in ranges {
        let (s, e) = (
            r["v_start_kph"].as_f64().unwrap(),
            r["v_end_kph"].as_f64().unwrap(),
        );
        assert!((s - prev_end).abs() < 1e-9 && e > s);
        prev_end = e;
    }
    assert!(v["shift_mismatch_max"].as_f64().unwrap() < 1e-12);
    assert!(v["power_balance_max_error"].as_f64().unwrap() < 1e-12);
}

#[test]
fn a_bad_vehicle_file_is_a_clear_error_not_a_panic() {
    let dir = std::env::temp_dir().join(format!("tracksim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("bad.toml");
    let text =
        tracksim::vehicle::BRADLEY_M2A2_TOML.replacen("sun_teeth = 31", "sun_teeth = -31", 1);
    std::fs::write(&p, text).unwrap();
    let out = tracksim(&["transmission", "--vehicle", p.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml") && err.contains("transmission.planetary[4].sun_teeth"),
        "{err}"
    );
    assert!(!err.contains("panicked"));
    let out = tracksim(&["transmission", "--vehicle", "/nonexistent/v.toml"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/v.toml"));
    let out = tracksim(&["transmission", "--engine-rpm=-5"]);
    assert_eq!(out.status.code(), Some(1));
}
