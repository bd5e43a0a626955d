//! Long runs: `lap --laps N --json` reports every lap, fuel per lap holds steady from lap to
//! lap, and the run's peak memory does not grow with N when nothing is recorded.

use serde_json::Value;

/// The course of the long runs: the built-in 50 m circle (a 314 m lap keeps 100 laps short).
const COURSE: &str = "circle-50m";

/// Runs `tracksim lap --laps N --json` and returns its report and its own peak resident set
/// size in kB (from `wait4`, which reports the usage of exactly that child).
#[cfg(target_os = "linux")]
// The child is reaped by `wait4` below (which also returns its resource usage), not by `wait`.
#[allow(clippy::zombie_processes)]
fn lap_run(laps: usize) -> (Value, i64) {
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_tracksim"))
        .args(["lap", "--course", COURSE, "--speed-kph", "25", "--json"])
        .args(["--laps", &laps.to_string()])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let pid = child.id() as libc::pid_t;
    // Read the pipes before reaping, so a full pipe cannot block the child.
    let mut stdout = child.stdout.unwrap();
    let mut stderr = child.stderr.unwrap();
    let err_reader = std::thread::spawn(move || {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut stderr, &mut s).unwrap();
        s
    });
    let mut out = String::new();
    std::io::Read::read_to_string(&mut stdout, &mut out).unwrap();
    let err = err_reader.join().unwrap();
    let mut status = 0;
    // SAFETY: `rusage` is plain data, zero is a valid value; `wait4` writes it for our child.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: waits for the child spawned above, which nothing else reaps.
    let r = unsafe { libc::wait4(pid, &mut status, 0, &mut usage) };
    assert_eq!(r, pid, "wait4 failed");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "{err}"
    );
    (serde_json::from_str(&out).unwrap(), usage.ru_maxrss)
}

#[cfg(target_os = "linux")]
#[test]
fn hundred_laps_hold_fuel_per_lap_and_memory_stays_flat() {
    let (short, rss_10) = lap_run(10);
    let (long, rss_100) = lap_run(100);
    let laps = long["laps"].as_array().unwrap();
    assert_eq!(laps.len(), 100, "{long}");
    assert_eq!(short["laps"].as_array().unwrap().len(), 10);
    for (i, l) in laps.iter().enumerate() {
        assert_eq!(l["index"], i);
        for k in ["lap_time_s", "fuel_l", "avg_speed_kph", "cross_track_max_m"] {
            assert!(
                l[k].as_f64().is_some_and(f64::is_finite),
                "lap {i} {k}: {l}"
            );
        }
    }
    let fuel: Vec<f64> = laps.iter().map(|l| l["fuel_l"].as_f64().unwrap()).collect();
    // After the first lap (still settling from the run-in), each lap's fuel is within 0.1 % of
    // the lap before it.
    for (i, w) in fuel[1..].windows(2).enumerate() {
        let change = (w[1] / w[0] - 1.0).abs();
        assert!(
            change < 1e-3,
            "lap {} to {}: fuel {} L to {} L ({:.4} %)",
            i + 1,
            i + 2,
            w[0],
            w[1],
            100.0 * change
        );
    }
    // The laps add up to the run's total.
    let total: f64 = fuel.iter().sum();
    let reported = long["fuel_l"].as_f64().unwrap();
    assert!(
        (total / reported - 1.0).abs() < 1e-3,
        "{total} vs {reported}"
    );
    // Peak memory does not depend on the number of laps (no per-step storage without a
    // recording): 10 times the laps, within 10 % or 2 MB.
    let grown_kb = rss_100 - rss_10;
    eprintln!("peak RSS: 10 laps {rss_10} kB, 100 laps {rss_100} kB");
    assert!(
        grown_kb < (rss_10 / 10).max(2048),
        "peak RSS grew from {rss_10} kB (10 laps) to {rss_100} kB (100 laps)"
    );
}
