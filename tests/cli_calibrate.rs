//! `tracksim calibrate` end to end on the embedded defaults: `--intervals-only` computes the
//! fit's intervals at the values the files hold and writes the vehicle and course files with
//! each calibrated value's band beside it into `--out`, leaving the inputs alone. (The whole
//! fit, ~340 quasi evaluations, is too long for a debug test; its note template and interval
//! algebra are unit-tested in src/cli/calibrate.rs and src/calib/interval.rs.)

mod common;

use serde_json::Value;
use tracksim::bands::list::{list, FileText, Group};
use tracksim::calib::params::{FileKind, PARAMS};
use tracksim::course::Course;
use tracksim::vehicle::model::Vehicle;

/// A source tag as the files cite it (built, so this file holds no tag of its own).
fn cite(tag: &str) -> String {
    format!("[{}{tag}]", '@')
}

#[test]
fn intervals_only_writes_both_files_with_a_band_beside_every_calibrated_value() {
    let dir = tempfile::tempdir().unwrap();
    let out = common::tracksim(&[
        "calibrate",
        "--intervals-only",
        "--out",
        dir.path().to_str().unwrap(),
        "--threads",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rep: Value = serde_json::from_slice(&out.stdout).unwrap();
    let ivs = rep["intervals"].as_array().unwrap();
    assert_eq!(ivs.len(), PARAMS.len());
    let written: Vec<&str> = rep["written"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert_eq!(written.len(), 2, "{written:?}");
    let read = |name: &str| {
        let p = dir.path().join(name);
        assert!(written.contains(&p.to_str().unwrap()), "{written:?}");
        std::fs::read_to_string(p).unwrap()
    };
    let (vt, ct) = (read("bradley-m2a2.toml"), read("munson.toml"));
    Vehicle::load("bradley-m2a2.toml", &vt).unwrap();
    Course::from_toml_str("munson.toml", &ct).unwrap();
    let bands = list(&[
        FileText {
            group: Group::Vehicle,
            name: "bradley-m2a2.toml".into(),
            text: vt.clone(),
        },
        FileText {
            group: Group::Course,
            name: "munson.toml".into(),
            text: ct.clone(),
        },
    ])
    .unwrap();
    for (p, iv) in PARAMS.iter().zip(ivs) {
        let text = match p.file {
            FileKind::Vehicle => &vt,
            FileKind::Course => &ct,
        };
        let last = p.key.rsplit('.').next().unwrap();
        let line = text
            .lines()
            .find(|l| l.starts_with(&format!("{last} =")))
            .unwrap_or_else(|| panic!("{} in the written file", p.key));
        assert!(
            line.contains("calibrated: against Table 1") && line.contains(&cite(p.tag)),
            "{line}"
        );
        let b = bands
            .iter()
            .find(|b| b.parameter.key == p.key)
            .unwrap_or_else(|| panic!("a band on {}", p.key));
        let nominal = b.parameter.nominal;
        assert!(
            b.parameter.low <= nominal && nominal <= b.parameter.high,
            "{b:?}"
        );
        match (iv["low"].as_f64(), iv["high"].as_f64()) {
            // an interval from the fit: the band is it, as a normal band citing the tag
            (Some(lo), Some(hi)) => {
                assert!(
                    (b.parameter.low - lo).abs() <= 1e-4 * lo.abs().max(1.0),
                    "{b:?} {iv}"
                );
                assert!(
                    (b.parameter.high - hi).abs() <= 1e-4 * hi.abs().max(1.0),
                    "{b:?} {iv}"
                );
                assert!(
                    b.parameter.source.contains("the fit's 95 % interval"),
                    "{b:?}"
                );
            }
            // none (a value at its search bound): the prior's estimate band, said so
            _ => assert!(
                iv["degenerate"].is_string() && b.parameter.source.contains("no fit interval"),
                "{b:?} {iv}"
            ),
        }
    }
    // the inputs (the embedded defaults) are not touched: without --in-place nothing else is
    // written
    let entries = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(entries, 2);
}
