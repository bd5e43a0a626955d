//! The bands of the shipped vehicle, course and driver files: listed with the nominal inside,
//! written into the files as sampled numbers and read back, kept by the commands that rewrite
//! the files (calibrate's estimate set, tune's driver file).

mod common;

use common::tracksim;
use serde_json::Value;
use tracksim::bands::apply::{apply, Assignment};
use tracksim::bands::list::{list, FileText, Group};
use tracksim::bands::Applies;
use tracksim::course::builtin::MUNSON;
use tracksim::course::Course;
use tracksim::sim::files::driver_file::{DriverFile, PID_FOLLOWER_TOML};
use tracksim::vehicle::model::Vehicle;
use tracksim::vehicle::{BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML};

/// The opening of a tag citation (spelt in two parts: the provenance test reads every opening
/// in the repository as a citation).
fn tag_open() -> String {
    ["[", "@"].concat()
}

/// The opening of a calibrated value's citation.
fn cal() -> String {
    tag_open() + "cal-"
}

fn files() -> Vec<FileText> {
    vec![
        FileText {
            group: Group::Vehicle,
            name: BRADLEY_M2A2_NAME.into(),
            text: BRADLEY_M2A2_TOML.into(),
        },
        FileText {
            group: Group::Course,
            name: MUNSON.0.into(),
            text: MUNSON.1.into(),
        },
        FileText {
            group: Group::Driver,
            name: "drivers/pid-follower.toml".into(),
            text: PID_FOLLOWER_TOML.into(),
        },
    ]
}

/// The bands an engineer would look for first, by name.
const EXPECTED: [&str; 10] = [
    "mu_lateral",
    "K0",
    "beta",
    "steering.k1_offset",
    "steering.k1_slope",
    "steering.tread_m",
    "steering.contact_length_m",
    "engine.inertia_kgm2",
    "grade_scale",
    "radius_scale",
];

#[test]
fn bands_json_on_the_defaults_lists_every_band_with_its_nominal_inside() {
    let out = tracksim(&["bands", "--json"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    let ps = v["parameters"].as_array().unwrap();
    assert!(ps.len() >= 40, "{} bands", ps.len());
    let names: Vec<&str> = ps.iter().map(|p| p["name"].as_str().unwrap()).collect();
    for n in EXPECTED {
        assert!(names.contains(&n), "{n} missing from {names:?}");
    }
    for p in ps {
        let (lo, hi, nom) = (
            p["low"].as_f64().unwrap(),
            p["high"].as_f64().unwrap(),
            p["nominal"].as_f64().unwrap(),
        );
        assert!(lo < hi && lo <= nom && nom <= hi, "{p}");
        let src = p["source"].as_str().unwrap();
        assert!(
            src.contains(&tag_open()) || src.starts_with("estimate:"),
            "{p}"
        );
    }
    for g in ["vehicle", "course", "driver", "curvature"] {
        assert!(ps.iter().any(|p| p["group"] == g), "no {g} band");
    }
}

#[test]
fn the_calibrated_values_carry_the_fit_band_and_say_so() {
    let bands = list(&files()).unwrap();
    for key in [
        "calibration.grade_scale",
        "calibration.radius_scale",
        "engine.accessories.constant_power_w",
        "resistance.c_rr0_pct",
        "resistance.c_rr_slope_pct_per_kph",
    ] {
        let b = bands
            .iter()
            .find(|b| b.parameter.key == key)
            .unwrap_or_else(|| panic!("no band on {key}"));
        assert!(
            b.parameter.source.contains(&cal()),
            "{key}: {}",
            b.parameter.source
        );
        assert!(
            b.parameter.source.contains("95 % interval")
                || b.parameter.source.contains("no fit interval"),
            "{key}: {}",
            b.parameter.source
        );
    }
}

/// The band number at probability `u` of every band, written into the files and read back.
#[test]
fn sampled_bands_round_trip_through_the_files() {
    let fs = files();
    let bands = list(&fs).unwrap();
    for u in [0.02, 0.5, 0.97] {
        for f in &fs {
            let asg: Vec<Assignment> = bands
                .iter()
                .filter(|b| b.group == f.group)
                .map(|b| Assignment {
                    key: b.parameter.key.clone(),
                    applies: b.parameter.applies,
                    x: b.parameter.quantile(u),
                })
                .collect();
            let written = apply(&f.name, &f.text, &asg).unwrap();
            assert!(!written.contains("_band ="), "{}: bands left", f.name);
            // every sampled number is read back at its key
            let orig: toml::Value =
                toml::from_str(&tracksim::bands::syntax::strip(&f.name, &f.text).unwrap()).unwrap();
            let back: toml::Value = toml::from_str(&written).unwrap();
            for a in &asg {
                let get = |v: &toml::Value| -> toml::Value {
                    let mut node = v.clone();
                    for part in a.key.split('.') {
                        let (name, idx) = match part.find('[') {
                            Some(i) => (
                                &part[..i],
                                part[i + 1..part.len() - 1].parse::<usize>().ok(),
                            ),
                            None => (part, None),
                        };
                        node = node[name].clone();
                        if let Some(i) = idx {
                            node = node[i].clone();
                        }
                    }
                    node
                };
                let num =
                    |v: &toml::Value| v.as_float().or_else(|| v.as_integer().map(|i| i as f64));
                let (o, b) = (get(&orig), get(&back));
                let pairs: Vec<(f64, f64)> = match (o.as_array(), b.as_array()) {
                    (Some(oa), Some(ba)) => oa
                        .iter()
                        .zip(ba)
                        .map(|(x, y)| (num(x).unwrap(), num(y).unwrap()))
                        .collect(),
                    _ => vec![(num(&o).unwrap(), num(&b).unwrap())],
                };
                for (ov, bv) in pairs {
                    let want = match a.applies {
                        Applies::Value => a.x,
                        Applies::Scale => ov * a.x,
                        Applies::Shift => ov + a.x,
                    };
                    assert!(
                        (bv - want).abs() <= 1e-12 * want.abs().max(1.0),
                        "{} at u {u}: {bv} vs {want}",
                        a.key
                    );
                }
            }
            // and the file loads as every command loads it
            match f.group {
                Group::Vehicle => {
                    Vehicle::load(&f.name, &written).unwrap_or_else(|e| panic!("u {u}: {e}"));
                }
                Group::Course => {
                    Course::from_toml_str(&f.name, &written)
                        .unwrap_or_else(|e| panic!("u {u}: {e}"));
                }
                Group::Driver => {
                    DriverFile::parse(&f.name, &written).unwrap_or_else(|e| panic!("u {u}: {e}"));
                }
                Group::Curvature => unreachable!("no file is of the curvature group"),
            }
        }
    }
}

#[test]
fn the_estimate_set_and_the_tuned_driver_file_keep_the_other_bands() {
    use tracksim::calib::params::FileKind;
    let text = tracksim::calib::Prior::embedded()
        .estimate_text(FileKind::Vehicle, BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML)
        .unwrap();
    // the calibrated values' bands go with their values; the others stay and still check
    let before = tracksim::bands::syntax::parameters("v", BRADLEY_M2A2_TOML).unwrap();
    let after = tracksim::bands::syntax::parameters("v", &text).unwrap();
    assert!(after.iter().all(|b| !b.source.contains(&cal())));
    assert_eq!(
        after.len(),
        before.iter().filter(|b| !b.source.contains(&cal())).count()
    );
    Vehicle::load("estimates", &text).unwrap();
    // tune copies every table but the speed loop, band lines included
    let out = tracksim::sim::files::tune_file::write_driver_file(
        PID_FOLLOWER_TOML,
        &[],
        drivers::TuningRule::default(),
        "tracksim tune",
    );
    let want = tracksim::bands::syntax::parameters("d", PID_FOLLOWER_TOML).unwrap();
    let got = tracksim::bands::syntax::parameters("d", &out).unwrap();
    assert_eq!(got.len(), want.len(), "{out}");
}
