//! `tracksim ensemble --condition-speeds PCT`: the report counts only the samples whose
//! quasi-dynamic average speeds meet Table 1's speed columns within PCT percent, says so in
//! `conditioning`, and a merge applies the same condition to the same numbers.

mod common;

use common::tracksim;
use serde_json::Value;

/// Table 1's average speeds at 15 and 50 km/h (W/O steer, with steer), km/h.
const PAPER_SPEEDS: [(f64, f64, f64); 2] = [(15.0, 14.9, 14.9), (50.0, 45.1, 43.8)];

fn json(out: &std::process::Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn stderr(out: &std::process::Output) -> String {
    assert!(!out.status.success());
    String::from_utf8_lossy(&out.stderr).into_owned()
}

const BASE: [&str; 9] = [
    "ensemble",
    "--samples",
    "6",
    "--seed",
    "4",
    "--speeds",
    "15,50",
    "--vary",
    "vehicle,course",
];

fn run(extra: &[&str]) -> std::process::Output {
    let mut a = BASE.to_vec();
    a.extend_from_slice(extra);
    a.push("--json");
    tracksim(&a)
}

/// The largest relative speed error of each sample of a samples file, %.
fn worst_errors(samples: &Value) -> Vec<f64> {
    samples["results"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["error"].is_null())
        .map(|r| {
            let t = r["targets"].as_array().unwrap();
            PAPER_SPEEDS
                .iter()
                .zip(t)
                .flat_map(|((_, w, s), x)| {
                    [
                        100.0 * (x["no_steer_speed_kph"].as_f64().unwrap() / w - 1.0),
                        100.0 * (x["steer_speed_kph"].as_f64().unwrap() / s - 1.0),
                    ]
                })
                .fold(0.0_f64, |m, e| m.max(e.abs()))
        })
        .collect()
}

#[test]
fn the_condition_keeps_exactly_the_samples_within_the_tolerance() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("samples.json");
    let all = json(&run(&["--out", file.to_str().unwrap()]));
    assert!(all["conditioning"].is_null(), "no condition by default");
    let samples: Value = serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
    let mut worst = worst_errors(&samples);
    worst.sort_by(f64::total_cmp);
    assert!(worst.len() >= 4, "{worst:?}");
    // a tolerance between the second and third closest samples keeps exactly two
    let tol = 0.5 * (worst[1] + worst[2]);
    let tol_arg = format!("{tol}");
    let two = json(&run(&["--condition-speeds", &tol_arg]));
    let c = &two["conditioning"];
    assert_eq!(c["accepted"], 2, "{c}");
    assert_eq!(c["judged"].as_u64().unwrap() as usize, worst.len());
    assert!((c["closest_max_error_pct"].as_f64().unwrap() - worst[0]).abs() < 1e-9);
    assert_eq!(c["targets_kph"], serde_json::json!([15.0, 50.0]));
    assert_eq!(two["succeeded"], 2);
    let d = &two["rows"][0]["steer_delta_pct"];
    assert!(d["p5"].as_f64().unwrap() <= d["p95"].as_f64().unwrap());
    // every sample kept: the unconditioned numbers
    let loose = json(&run(&["--condition-speeds", "1000"]));
    assert_eq!(loose["rows"], all["rows"]);
    assert_eq!(loose["conditioning"]["accepted"], all["succeeded"]);
    // none kept: no rows, and the report says which sample came closest
    let tight = format!("{}", 0.5 * worst[0]);
    let none = json(&run(&["--condition-speeds", &tight]));
    assert_eq!(none["conditioning"]["accepted"], 0);
    assert_eq!(none["rows"], serde_json::json!([]));
    // a merge applies the same condition to the same samples
    let merged = json(&tracksim(&[
        "ensemble",
        "merge",
        file.to_str().unwrap(),
        "--condition-speeds",
        &tol_arg,
        "--json",
    ]));
    assert_eq!(merged["rows"], two["rows"]);
    assert_eq!(merged["conditioning"], two["conditioning"]);
}

#[test]
fn a_condition_that_cannot_apply_is_a_clear_error() {
    let e = stderr(&run(&["--condition-speeds", "0"]));
    assert!(e.contains("--condition-speeds 0"), "{e}");
    let e = stderr(&tracksim(&[
        "ensemble",
        "--samples",
        "2",
        "--speeds",
        "17",
        "--condition-speeds",
        "2",
    ]));
    assert!(e.contains("Table 1 target") && e.contains("17"), "{e}");
    let e = stderr(&tracksim(&[
        "ensemble",
        "--samples",
        "2",
        "--speeds",
        "15",
        "--method",
        "dynamic",
        "--condition-speeds",
        "2",
    ]));
    assert!(e.contains("--method quasi or both"), "{e}");
}
