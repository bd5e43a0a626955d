//! `tracksim tune` writes a driver file that `tracksim lap --driver` reads back with the same
//! gains; bad driver files give errors naming the file and key.

use drivers::TuningRule;
use tracksim::sim::files::driver_file::DriverFile;
use tracksim::sim::relay::{relay_speed_loop, robust_speed_loop_gains};
use tracksim::vehicle::hull::resistance::Grade;
use tracksim::vehicle::hull::Ground;
use tracksim::vehicle::model::Vehicle;

mod common;
use common::tracksim;

fn lap_json(driver: &str, kph: &str) -> serde_json::Value {
    let out = tracksim(&[
        "lap",
        "--course",
        "circle-50m",
        "--speed-kph",
        kph,
        "--driver",
        driver,
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn tune_writes_a_driver_file_that_lap_reads_back_with_the_same_gains() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("tuned.toml");
    let f = file.to_str().unwrap();
    let out = tracksim(&["tune", "--speeds", "20,30", "--rule", "pessen", "--out", f]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("measured: relay test") && text.contains("Written by `tracksim tune`"));
    // the copied tables keep their provenance comments
    assert!(text
        .contains("lateral_accel_max_g = 0.45 # estimate: 75 % of the secondary-road skid limit"));
    let d = DriverFile::load(&file).unwrap();
    assert_eq!(d.rule, TuningRule::Pessen);
    assert_eq!(d.schedule.len(), 2);

    // The file holds what the relay test measures, bit for bit.
    let v = Vehicle::bradley().unwrap();
    let surface = v.surface(v.default_surface).unwrap();
    let ug = robust_speed_loop_gains(&v, surface, 20.0, 2e-3).unwrap();
    // ... which is the least-Ku relay test over the tune grades, level ground among them
    let level = Ground {
        grade: Grade::LEVEL,
        surface,
    };
    let ug_level = relay_speed_loop(&v, level, 20.0 / 3.6, 2e-3)
        .unwrap()
        .unwrap();
    assert!(ug.ku <= ug_level.ku);
    assert_eq!(
        (
            d.schedule[0].ku,
            d.schedule[0].tu,
            d.schedule[0].tu_slowest,
            d.schedule[0].bias_throttle
        ),
        (ug.ku, ug.tu, Some(ug.tu_slowest), ug.bias_throttle)
    );
    // ... and the slowest period of them, never shorter than the least-Ku test's own
    assert!(ug.tu_slowest >= ug.tu);

    // A lap at a scheduled speed uses those values and the Pessen gains of them, no relay.
    let r = lap_json(f, "20");
    let sl = &r["speed_loop"];
    assert_eq!(sl["source"], "schedule");
    assert_eq!(sl["rule"], "pessen");
    let g = TuningRule::Pessen.gains_with_periods(ug.ku, ug.tu_slowest, ug.tu);
    // The lap interpolates the schedule at its target, which comes back from m/s a few ulp off
    // 20 km/h: equal to 1e-12, not bit for bit.
    let same = |key: &str, want: f64| {
        let got = sl[key].as_f64().unwrap();
        assert!((got / want - 1.0).abs() < 1e-12, "{key}: {got} vs {want}");
    };
    same("tu_slowest_s", ug.tu_slowest);
    same("ku", ug.ku);
    same("kp", g.kp);
    same("ki", g.ki);
    same("kd", g.kd);
    assert_eq!(r["completed"], true);

    // Between entries the schedule is interpolated; outside it the lap measures by relay.
    let r = lap_json(f, "25");
    let mid = 0.5 * (d.schedule[0].ku + d.schedule[1].ku);
    assert!((r["speed_loop"]["ku"].as_f64().unwrap() - mid).abs() < 1e-12);
    let r = lap_json(f, "15");
    assert_eq!(r["speed_loop"]["source"], "relay");
}

#[test]
fn bad_driver_files_give_errors_naming_file_and_key() {
    let dir = tempfile::tempdir().unwrap();
    let good = tracksim::sim::files::driver_file::PID_FOLLOWER_TOML;
    let cases = [
        (
            good.replacen("decel_max_mps2 = ", "decel_max_mps2 = -", 1),
            "speed_planning.decel_max_mps2",
        ),
        (
            good.replacen("rule = \"", "rule = \"zn-", 1),
            "speed_loop.rule",
        ),
        (good.replacen("tu = ", "tu = \"slow\" #", 1), "line"),
    ];
    for (i, (text, key)) in cases.iter().enumerate() {
        let p = dir.path().join(format!("bad{i}.toml"));
        std::fs::write(&p, text).unwrap();
        let ps = p.to_str().unwrap();
        for args in [
            vec!["lap", "--course", "circle-50m", "--driver", ps],
            vec!["tune", "--speeds", "20", "--driver", ps],
        ] {
            let out = tracksim(&args);
            assert!(!out.status.success());
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains(ps) && err.contains(key), "{args:?}: {err}");
        }
    }
    let out = tracksim(&["lap", "--driver", "/nonexistent/d.toml"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success() && err.contains("/nonexistent/d.toml"),
        "{err}"
    );
    let out = tracksim(&["tune", "--rule", "fast"]);
    assert!(!out.status.success());
}
