//! `tracksim drive` with scripted input and `tracksim lap --replay`: a paced session on Munson
//! whose input log replays to the same fuel, distance and final pose bit for bit; the key
//! ramps as the log shows them; bad replay files refused with file, line and column.

mod common;

use common::tracksim;

/// The pretty-printed JSON line of `key` (its value as printed: the shortest digits of the
/// `f64`, so equal lines are equal bits).
fn json_line<'a>(json: &'a str, key: &str) -> &'a str {
    let pat = format!("\"{key}\":");
    json.lines()
        .map(str::trim)
        .find(|l| l.starts_with(&pat))
        .unwrap_or_else(|| panic!("no `{key}` in\n{json}"))
}

fn value(json: &str, key: &str) -> f64 {
    let l = json_line(json, key);
    l[l.find(':').unwrap() + 1..]
        .trim()
        .trim_end_matches(',')
        .parse()
        .unwrap_or_else(|_| panic!("`{l}` is not a number"))
}

#[test]
fn a_scripted_drive_on_munson_replays_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("drive.txt");
    let log = dir.path().join("drive-log.csv");
    // Two attempts: a false start reset at 1.5 s, then throttle 0.4, a right-hand yoke for the
    // first (right) turn, centred, quit at 7 s of the second run.
    std::fs::write(
        &script,
        "0 up*6\n1.5 r\n1.6 up*4\n3 right*4\n4 p\n4 p\n6 c\n7 q\n",
    )
    .unwrap();
    let wall = std::time::Instant::now();
    let out = tracksim(&[
        "drive",
        "--course",
        "munson",
        "--input",
        &format!("script:{}", script.display()),
        "--log",
        log.to_str().unwrap(),
        "--json",
    ]);
    let wall_s = wall.elapsed().as_secs_f64();
    let drive = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{drive}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(json_line(&drive, "ended"), "\"ended\": \"quit\",");
    assert_eq!(json_line(&drive, "attempts"), "\"attempts\": 2,");
    assert_eq!(json_line(&drive, "completed"), "\"completed\": false,");
    assert_eq!(json_line(&drive, "driver"), "\"driver\": \"interactive\",");
    let sim_s = value(&drive, "sim_time_s");
    // the second run ends at the first driver update at or after 7 s
    assert!((7.0..7.011).contains(&sim_s), "{sim_s}");
    // paced: the session took at least the simulated time of both runs (1.5 s + 7 s)
    assert!(wall_s >= 0.95 * (1.5 + sim_s), "{wall_s} s wall");
    let distance = value(&drive, "distance_m");
    assert!(distance > 20.0, "moved along the course: {distance} m");
    assert!(value(&drive, "fuel_l") > 0.0);
    assert!(value(&drive, "updates") >= 800.0);

    // The log holds the second run only, a row per driver update plus the end row.
    let text = std::fs::read_to_string(&log).unwrap();
    let rows: Vec<Vec<f64>> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(text.lines().next(), Some("time_s,throttle,brake,steer"));
    assert_eq!(
        rows[0],
        vec![0.0, 0.0, 0.0, 0.0],
        "nothing pressed yet at t = 0"
    );
    assert_eq!(rows.last().unwrap()[0].to_bits(), sim_s.to_bits());
    // Documented ramps: four throttle notches at 1.6 s reach 0.4 at 1.0/s (0.01 per 10 ms
    // update); four right-yoke notches (-0.2) at 3 s ramp at 0.5/s, 40 updates.
    // The row of the first driver update at or after `t`, where a script event at `t` lands.
    let at = |t: f64| {
        rows.iter()
            .find(|r| r[0] >= t)
            .unwrap_or_else(|| panic!("no row at {t}"))
    };
    assert_eq!(at(1.59)[1], 0.0);
    assert!((at(1.6)[1] - 0.01).abs() < 1e-9, "{:?}", at(1.6));
    assert!((at(1.8)[1] - 0.21).abs() < 1e-9, "{:?}", at(1.8));
    assert_eq!(at(2.0)[1], 0.4);
    assert_eq!(at(2.99)[3], 0.0);
    assert!((at(3.0)[3] + 0.005).abs() < 1e-9, "{:?}", at(3.0));
    assert!((at(3.2)[3] + 0.105).abs() < 1e-9, "{:?}", at(3.2));
    assert_eq!(at(3.5)[3], -0.2);
    // centred at 6 s: back to 0 in 40 updates
    assert_eq!(at(6.5)[3], 0.0);
    assert!(rows.iter().all(|r| r[2] == 0.0), "no brake in this drive");

    // Replay: same fuel, distance, end pose and end time, bit for bit.
    let out = tracksim(&["lap", "--replay", log.to_str().unwrap(), "--json"]);
    let replay = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(
        out.status.success(),
        "{replay}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(json_line(&replay, "driver"), "\"driver\": \"replay\",");
    for key in [
        "fuel_l",
        "distance_m",
        "x_m",
        "y_m",
        "heading_rad",
        "sim_time_s",
        "cross_track_rms_m",
        "pedal_crossings",
    ] {
        assert_eq!(json_line(&drive, key), json_line(&replay, key), "{key}");
    }
}

#[test]
fn bad_replay_files_are_refused_naming_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    for (name, text, want) in [
        (
            "no-brake.csv",
            "time_s,throttle,steer\n0,0.5,0\n",
            "no-brake.csv: line 1, column `brake`: missing column `brake`",
        ),
        (
            "nan.csv",
            "time_s,throttle,brake,steer\n0,0.5,0,0\n0.01,NaN,0,0\n",
            "nan.csv: line 3, column `throttle`: NaN",
        ),
        (
            "back.csv",
            "time_s,throttle,brake,steer\n0,0,0,0\n0.02,0,0,0\n0.01,0,0,0\n",
            "back.csv: line 4, column `time_s`: time 0.01 s is not after 0.02 s on line 3",
        ),
        (
            "range.csv",
            "time_s,throttle,brake,steer\n0,0,0,-1.5\n",
            "range.csv: line 2, column `steer`: -1.5 is out of range",
        ),
    ] {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        let out = tracksim(&["lap", "--replay", p.to_str().unwrap()]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{name} accepted");
        assert!(err.contains(want), "{name}: {err}");
        assert!(out.stdout.is_empty(), "{name}: no half-written result");
    }
}

#[test]
fn keyboard_input_without_a_terminal_is_a_clear_error() {
    let out = tracksim(&["drive", "--input", "keyboard"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("needs a terminal"), "{err}");
    let out = tracksim(&["drive", "--input", "joystick"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("expected keyboard, gamepad or script:FILE"),
        "{err}"
    );
}
