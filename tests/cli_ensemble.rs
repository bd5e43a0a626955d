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
        .filter(|x| x["group"] == "vehicle" || x["group"] == "course")
        .collect();
    assert_eq!(p.len(), 3, "{b}");
    let gps: Vec<&Value> = b["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|x| x["group"] == "curvature")
        .collect();
    assert_eq!(gps.len(), 1, "{b}");
    assert_eq!(gps[0]["name"], "gps_sigma_m");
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
    // the three test bands and, by default, the curvature group's GPS noise
    assert_eq!(sens.len(), 4 * 2 * 2, "4 bands x 2 outputs x 2 targets");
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
    for f in [
        "fan_fuel.png",
        "tornado_steer_delta.png",
        "fan_steer_delta.png",
    ] {
        let bytes = std::fs::read(plots.join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
        assert!(bytes.len() > 10_000, "{f}: {} bytes", bytes.len());
    }
}

#[test]
fn dynamic_ensembles_run_on_the_quasi_samples_deterministically_and_merge() {
    let dir = tempfile::tempdir().unwrap();
    let (v, c) = fixture(dir.path());
    let plots = dir.path().join("plots");
    let base = [
        "--vehicle",
        &v,
        "ensemble",
        "--course",
        &c,
        "--samples",
        "4",
        "--seed",
        "3",
        "--speeds",
        "30,40",
        "--json",
    ];
    let run = |extra: &[&str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        tracksim(&a)
    };
    let one = json(&run(&["--method", "both", "--threads", "1"]));
    let two = json(&run(&[
        "--method",
        "both",
        "--threads",
        "2",
        "--plots",
        plots.to_str().unwrap(),
    ]));
    assert_eq!(results(one.clone()), results(two));
    assert_eq!(one["method"], "both");
    assert_eq!(one["succeeded"], 4, "{}", one["failures"]);
    let methods: Vec<&Value> = one["methods"].as_array().unwrap().iter().collect();
    assert_eq!(methods.len(), 2);
    assert_eq!(
        (&methods[0]["method"], &methods[1]["method"]),
        (&"quasi".into(), &"dynamic".into())
    );
    let rows = one["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4, "quasi then dynamic, two targets each");
    let of =
        |m: &str| -> Vec<Value> { rows.iter().filter(|r| r["method"] == m).cloned().collect() };
    let (q, d) = (of("quasi"), of("dynamic"));
    assert_eq!((q.len(), d.len()), (2, 2));
    for r in &d {
        let b = &r["steer_delta_pct"];
        let (p5, p50, p95) = (
            b["p5"].as_f64().unwrap(),
            b["p50"].as_f64().unwrap(),
            b["p95"].as_f64().unwrap(),
        );
        assert!(p5 <= p50 && p50 <= p95, "{b}");
        assert!(p95 > p5, "the bands move the dynamic delta: {b}");
        assert!(p5 > 0.0, "steering costs fuel in the dynamic model: {b}");
        assert!(r["paper"]["steer_delta_percentile"].as_f64().is_some());
        // the lap of the course straightened is a different lap from the course's
        assert_ne!(r["no_steer"], r["steer"]);
    }
    assert_ne!(q, d, "the dynamic laps are not the quasi method");
    // sensitivity: 4 bands (3 of the files, the GPS noise) x 2 outputs x 2 targets per method
    let sens = one["sensitivity"].as_array().unwrap();
    assert_eq!(sens.len(), 2 * 4 * 2 * 2);
    assert_eq!(sens.iter().filter(|s| s["method"] == "dynamic").count(), 16);
    // the quasi method on the same design points gives the quasi-only run's numbers
    let quasi = json(&run(&["--method", "quasi"]));
    assert_eq!(quasi["rows"].as_array().unwrap(), &q);
    assert_eq!(quasi["methods"].as_array().unwrap().len(), 1);
    for f in [
        "fan_fuel.png",
        "tornado_steer_delta.png",
        "fan_fuel_dynamic.png",
        "tornado_steer_delta_dynamic.png",
        "fan_steer_delta.png",
    ] {
        let bytes = std::fs::read(plots.join(f)).unwrap();
        assert_eq!(&bytes[1..4], b"PNG", "{f}");
    }

    // the dynamic method alone gives the dynamic rows of both
    let dynamic = json(&run(&["--method", "dynamic"]));
    assert_eq!(dynamic["rows"].as_array().unwrap(), &d);
    assert_eq!(dynamic["methods"].as_array().unwrap().len(), 1);

    // two shards of a run of both merged give the one run's numbers, bit for bit
    let s1 = dir.path().join("d1.json");
    let s2 = dir.path().join("d2.json");
    for (sh, p) in [("1/2", &s1), ("2/2", &s2)] {
        let out = run(&[
            "--method",
            "both",
            "--shard",
            sh,
            "--out",
            p.to_str().unwrap(),
        ]);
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
    // a quasi shard of the same seed does not merge with a shard of both
    let q2 = dir.path().join("q2.json");
    let out = run(&[
        "--method",
        "quasi",
        "--shard",
        "2/2",
        "--out",
        q2.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let text = std::fs::read_to_string(&q2).unwrap();
    assert!(
        !text.contains("dynamic"),
        "a quasi samples file is as before"
    );
    let e = stderr(&tracksim(&[
        "ensemble",
        "merge",
        s1.to_str().unwrap(),
        q2.to_str().unwrap(),
    ]));
    assert!(e.contains("method") && e.contains("q2.json"), "{e}");
    let e = stderr(&run(&["--method", "dynamic", "--attribution"]));
    assert!(e.contains("--attribution") && e.contains("quasi"), "{e}");
}

#[test]
fn dynamic_laps_the_vehicle_cannot_drive_are_failures() {
    let dir = tempfile::tempdir().unwrap();
    // 100 times the mass (and no mass band): the engine stalls pulling away
    let text: String = tracksim::vehicle::BRADLEY_M2A2_TOML
        .replacen("mass_kg = 30100.0", "mass_kg = 3010000.0", 1)
        .lines()
        .filter(|l| !l.starts_with("mass_kg_band"))
        .map(|l| format!("{l}\n"))
        .collect();
    let v = dir.path().join("stalling.toml");
    std::fs::write(&v, text).unwrap();
    let r = json(&tracksim(&[
        "--vehicle",
        v.to_str().unwrap(),
        "ensemble",
        "--samples",
        "2",
        "--method",
        "dynamic",
        "--speeds",
        "30",
        "--json",
    ]));
    assert_eq!(r["succeeded"], 0);
    let f = r["failures"].as_array().unwrap();
    assert_eq!(f.len(), 2, "{r}");
    for x in f {
        assert_eq!(x["method"], "dynamic");
        let e = x["error"].as_str().unwrap();
        assert!(
            e.contains("dynamic lap at 30 km/h") && e.contains("stall"),
            "{e}"
        );
    }
}
