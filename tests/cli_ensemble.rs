//! `tracksim bands` and `tracksim ensemble`: bands read by every command, bad bands named,
//! deterministic ensembles (threads, shards), shard and merge errors, plots.

mod common;

use common::tracksim;
use serde_json::Value;

/// The embedded vehicle and Munson files with the files' own bands taken out and a known test
/// set put in (so the test does not move when the files' bands are revised).
fn fixture(dir: &std::path::Path) -> (String, String) {
    let strip = |t: &str| -> String {
        t.lines()
            .filter(|l| {
                !l.trim_start()
                    .split('=')
                    .next()
                    .unwrap_or("")
                    .trim()
                    .ends_with("_band")
            })
            .collect::<Vec<_>>()
            .join("\n")
    };
    let mut v = strip(tracksim::vehicle::BRADLEY_M2A2_TOML);
    let mut c = strip(tracksim::course::builtin::MUNSON.1);
    let add_after = |text: &mut String, table: &str, line: &str| {
        let head = format!("\n{table}\n");
        let at = text.find(&head).expect("table present") + head.len() - 1;
        text.insert_str(at, &format!("\n{line}"));
    };
    add_after(
        &mut v,
        "[surfaces.secondary_road]",
        r#"mu_lateral_band = { low = 0.5, high = 0.7, source = "test band" }"#,
    );
    add_after(
        &mut v,
        "[steering]",
        r#"k1_slope_band = { low = 0.15, high = 0.30, distribution = "triangular", source = "test band" }"#,
    );
    add_after(
        &mut c,
        "[calibration]",
        r#"radius_scale_band = { low = 0.60, high = 0.67, distribution = "normal", source = "test band" }"#,
    );
    let vp = dir.join("vehicle.toml");
    let cp = dir.join("course.toml");
    std::fs::write(&vp, v).unwrap();
    std::fs::write(&cp, c).unwrap();
    (vp.display().to_string(), cp.display().to_string())
}

fn json(out: &std::process::Output) -> Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("JSON on stdout")
}

fn stderr(out: &std::process::Output) -> String {
    assert!(!out.status.success(), "expected a failure");
    String::from_utf8_lossy(&out.stderr).to_string()
}

/// The report without its timing (the only field that changes run to run).
fn results(mut v: Value) -> Value {
    v.as_object_mut().unwrap().remove("timing");
    v
}

#[test]
fn bands_are_listed_and_every_command_reads_the_files_as_before() {
    let dir = tempfile::tempdir().unwrap();
    let (v, c) = fixture(dir.path());
    let b = json(&tracksim(&[
        "--vehicle",
        &v,
        "bands",
        "--course",
        &c,
        "--json",
    ]));
    // the test bands of the vehicle and course (the embedded driver file has its own)
    let p: Vec<&Value> = b["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["group"] != "driver")
        .collect();
    assert_eq!(p.len(), 3, "{b}");
    assert!(b["parameters"].as_array().unwrap().len() > 3);
    let mu = p
        .iter()
        .find(|x| x["key"] == "surfaces.secondary_road.mu_lateral")
        .unwrap();
    assert_eq!(mu["nominal"], 0.6);
    assert_eq!(
        (mu["low"].as_f64(), mu["high"].as_f64()),
        (Some(0.5), Some(0.7))
    );
    assert_eq!(mu["distribution"], "uniform");
    assert_eq!(mu["source"], "test band");
    assert_eq!(mu["file"], v.as_str());
    for field in [
        "name",
        "file",
        "key",
        "nominal",
        "low",
        "high",
        "distribution",
        "source",
    ] {
        assert!(p.iter().all(|x| x.get(field).is_some()), "{field}");
    }
    // the files with bands give the quasi method the same numbers as the files without
    let with = json(&tracksim(&[
        "--vehicle",
        &v,
        "quasi",
        "--course",
        &c,
        "--speeds",
        "20",
        "--json",
    ]));
    let plain_dir = tempfile::tempdir().unwrap();
    let strip = |p: &str| -> String {
        std::fs::read_to_string(p)
            .unwrap()
            .lines()
            .filter(|l| !l.contains("_band = {"))
            .collect::<Vec<_>>()
            .join("\n")
    };
    let pv = plain_dir.path().join("v.toml");
    let pc = plain_dir.path().join("c.toml");
    std::fs::write(&pv, strip(&v)).unwrap();
    std::fs::write(&pc, strip(&c)).unwrap();
    let without = json(&tracksim(&[
        "--vehicle",
        pv.to_str().unwrap(),
        "quasi",
        "--course",
        pc.to_str().unwrap(),
        "--speeds",
        "20",
        "--json",
    ]));
    assert_eq!(with["rows"], without["rows"]);
}

#[test]
fn a_bad_band_is_an_error_naming_file_and_key_in_every_command() {
    let dir = tempfile::tempdir().unwrap();
    let (v, _) = fixture(dir.path());
    let text = std::fs::read_to_string(&v).unwrap();
    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        text.replace("low = 0.5, high = 0.7", "low = 0.7, high = 0.5"),
    )
    .unwrap();
    let b = bad.to_str().unwrap();
    for args in [
        vec!["--vehicle", b, "bands"],
        vec!["--vehicle", b, "quasi", "--speeds", "20"],
    ] {
        let e = stderr(&tracksim(&args));
        assert!(
            e.contains("bad.toml") && e.contains("surfaces.secondary_road.mu_lateral_band"),
            "{e}"
        );
        assert!(e.contains("above high"), "{e}");
    }
    std::fs::write(
        &bad,
        text.replace("low = 0.5, high = 0.7", "low = 0.65, high = 0.7"),
    )
    .unwrap();
    let e = stderr(&tracksim(&["--vehicle", b, "bands"]));
    assert!(
        e.contains("mu_lateral_band") && e.contains("outside the band"),
        "{e}"
    );
}

#[test]
fn ensembles_are_deterministic_over_threads_and_shards() {
    let dir = tempfile::tempdir().unwrap();
    let (v, c) = fixture(dir.path());
    let base = [
        "--vehicle",
        &v,
        "ensemble",
        "--course",
        &c,
        "--samples",
        "6",
        "--seed",
        "9",
        "--speeds",
        "15,45",
        "--json",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        tracksim(&a)
    };
    let one = json(&run(&["--threads", "1"]));
    let two = json(&run(&["--threads", "2"]));
    assert_eq!(results(one.clone()), results(two.clone()));
    assert_eq!(one["samples"], 6);
    assert_eq!(one["succeeded"], 6);
    assert!(one["sensitivity_method"]
        .as_str()
        .unwrap()
        .contains("Sobol"));
    let rows = one["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2);
    let r = &rows[1];
    let d = &r["steer_delta_pct"];
    assert!(d["p5"].as_f64() <= d["p50"].as_f64() && d["p50"].as_f64() <= d["p95"].as_f64());
    assert!(
        d["p95"].as_f64().unwrap() > d["p5"].as_f64().unwrap(),
        "the bands move the delta"
    );
    for k in [
        "steer_delta_percentile",
        "fuel_steer_percentile",
        "fuel_no_steer_percentile",
    ] {
        let x = r["paper"][k].as_f64().unwrap();
        assert!((0.0..=100.0).contains(&x), "{k} {x}");
    }
    assert_eq!(r["paper"]["steer_delta_pct"], 11.2);
    let sens = one["sensitivity"].as_array().unwrap();
    assert_eq!(sens.len(), 3 * 2 * 2, "3 bands x 2 outputs x 2 targets");
    let t = &two["timing"];
    for k in ["wall_s", "samples_per_s", "parallel_efficiency"] {
        assert!(t[k].as_f64().unwrap() > 0.0, "{k}");
    }

    // two shards merged give the one run's numbers
    let s1 = dir.path().join("s1.json");
    let s2 = dir.path().join("s2.json");
    for (sh, p) in [("1/2", &s1), ("2/2", &s2)] {
        let out = run(&["--shard", sh, "--out", p.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let merged = json(&tracksim(&[
        "ensemble",
        "merge",
        s2.to_str().unwrap(),
        s1.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(results(merged), results(one));

    // a shard of another seed does not merge, nor a missing or doubled shard
    let other = dir.path().join("other.json");
    let mut a: Vec<&str> = base.to_vec();
    a[8] = "10";
    a.extend_from_slice(&["--shard", "2/2", "--out", other.to_str().unwrap()]);
    assert!(tracksim(&a).status.success());
    let e = stderr(&tracksim(&[
        "ensemble",
        "merge",
        s1.to_str().unwrap(),
        other.to_str().unwrap(),
    ]));
    assert!(e.contains("seed") && e.contains("other.json"), "{e}");
    let e = stderr(&tracksim(&["ensemble", "merge", s1.to_str().unwrap()]));
    assert!(e.contains("missing shard"), "{e}");
    let e = stderr(&tracksim(&[
        "ensemble",
        "merge",
        s1.to_str().unwrap(),
        s1.to_str().unwrap(),
    ]));
    assert!(e.contains("in two files"), "{e}");
}

#[test]
fn ensemble_flag_errors_are_clear_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("never.json");
    let o = out.to_str().unwrap();
    let e = stderr(&tracksim(&["ensemble", "--shard", "3/2", "--out", o]));
    assert!(e.contains("--shard 3/2") && e.contains("1 to 2"), "{e}");
    let e = stderr(&tracksim(&["ensemble", "--shard", "1/2"]));
    assert!(e.contains("needs --out"), "{e}");
    let e = stderr(&tracksim(&["ensemble", "--vary", "tyres", "--out", o]));
    assert!(e.contains("tyres"), "{e}");
    let e = stderr(&tracksim(&["ensemble", "--samples", "70000", "--out", o]));
    assert!(e.contains("--samples 70000"), "{e}");
    assert!(!out.exists());
    let e = stderr(&tracksim(&["ensemble", "merge", o]));
    assert!(e.contains("never.json"), "{e}");
}

#[test]
fn ensemble_plots_are_pngs() {
    let dir = tempfile::tempdir().unwrap();
    let (v, c) = fixture(dir.path());
    let plots = dir.path().join("plots");
    let out = tracksim(&[
        "--vehicle",
        &v,
        "ensemble",
        "--course",
        &c,
        "--samples",
        "4",
        "--speeds",
        "15,45",
        "--plots",
        plots.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let table = String::from_utf8_lossy(&out.stdout);
    assert!(
        table.contains("P5 P50 P95") && table.contains("parallel efficiency"),
        "{table}"
    );
    for f in ["fan_fuel.png", "tornado_steer_delta.png"] {
        let bytes = std::fs::read(plots.join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
        assert!(bytes.len() > 10_000, "{f}: {} bytes", bytes.len());
    }
}
