//! `tracksim drive` in a real terminal: tmux runs it, `send-keys` types, `capture-pane` reads
//! the heads-up panel. Quitting with `q` and with Ctrl-C leaves the terminal as it was (main
//! screen, cooked mode with echo) and a recording that the Rerun CLI verifies.
//!
//! Skipped, with the reason printed, when tmux is missing (`.ci/run` installs it). The Rerun
//! check installs `rerun-sdk==0.36.3` into a virtual environment under the target directory on
//! first use and is skipped, with the reason printed, when that is impossible.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::time::{Duration, Instant};

/// Longest wait for the panel or the end of a session (debug build on a busy 2-core machine).
const WAIT: Duration = Duration::from_secs(90);

/// The Rerun SDK version matching the `re_sdk` crate.
const RERUN_SDK: &str = "rerun-sdk==0.36.3";

/// A tmux server on a private socket, killed when dropped.
struct Tmux {
    socket: PathBuf,
}

impl Tmux {
    fn start(dir: &Path) -> Self {
        let t = Self {
            socket: dir.join("tmux.sock"),
        };
        let out = t.run(&[
            "-f",
            "/dev/null",
            "new-session",
            "-d",
            "-s",
            "drive",
            "-x",
            "120",
            "-y",
            "45",
            "sh",
        ]);
        assert!(out.status.success(), "tmux new-session: {out:?}");
        t
    }

    fn run(&self, args: &[&str]) -> Output {
        Command::new("tmux")
            .arg("-S")
            .arg(&self.socket)
            .args(args)
            .output()
            .expect("tmux runs")
    }

    fn keys(&self, keys: &[&str]) {
        let mut args = vec!["send-keys", "-t", "drive"];
        args.extend_from_slice(keys);
        let out = self.run(&args);
        assert!(out.status.success(), "send-keys {keys:?}: {out:?}");
    }

    /// Types a command line and presses Enter.
    fn type_line(&self, line: &str) {
        let out = self.run(&["send-keys", "-t", "drive", "-l", line]);
        assert!(out.status.success(), "{out:?}");
        self.keys(&["Enter"]);
    }

    fn screen(&self) -> String {
        String::from_utf8_lossy(&self.run(&["capture-pane", "-p", "-t", "drive"]).stdout).into()
    }

    fn alternate_on(&self) -> String {
        let out = self.run(&["display-message", "-p", "-t", "drive", "#{alternate_on}"]);
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// Waits until the screen contains `needle`; returns the screen.
    fn wait_for(&self, needle: &str) -> String {
        let t0 = Instant::now();
        loop {
            let s = self.screen();
            if s.contains(needle) {
                return s;
            }
            assert!(t0.elapsed() < WAIT, "no `{needle}` on the screen:\n{s}");
            std::thread::sleep(Duration::from_millis(100));
        }
    }
}

impl Drop for Tmux {
    fn drop(&mut self) {
        let _ = self.run(&["kill-server"]);
    }
}

fn have_tmux() -> bool {
    Command::new("tmux")
        .arg("-V")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// Waits for `path` to exist.
fn wait_file(path: &Path, tmux: &Tmux) {
    let t0 = Instant::now();
    while !path.exists() {
        assert!(
            t0.elapsed() < WAIT,
            "the session did not end:\n{}",
            tmux.screen()
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The simulated time the panel shows, s.
fn panel_time(screen: &str) -> f64 {
    let l = screen
        .lines()
        .find(|l| l.starts_with("tracksim drive"))
        .unwrap_or_else(|| panic!("no panel:\n{screen}"));
    let after = &l[l.find(" t ").expect("a time") + 3..];
    after.split_whitespace().next().unwrap().parse().unwrap()
}

/// The terminal settings after the session: canonical mode and echo back on.
fn assert_cooked(stty: &Path) {
    let s = std::fs::read_to_string(stty).unwrap();
    let tokens: Vec<&str> = s.split_whitespace().collect();
    for flag in ["icanon", "echo", "isig"] {
        assert!(
            tokens.contains(&flag),
            "`{flag}` not set after the session:\n{s}"
        );
    }
}

/// A `rerun` CLI of the matching version, installed under the target directory if needed.
fn rerun_cli() -> Result<PathBuf, String> {
    if let Ok(p) = std::env::var("RERUN_CLI") {
        return Ok(p.into());
    }
    let venv = Path::new(env!("CARGO_TARGET_TMPDIR")).join("rerun-sdk-0.36.3");
    let bin = venv.join("bin/rerun");
    if bin.exists() {
        // A venv moved with its target folder keeps the old interpreter path: rebuild it then.
        let runs = Command::new(&bin)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success());
        if runs {
            return Ok(bin);
        }
        let _ = std::fs::remove_dir_all(&venv);
    }
    let out = Command::new("python3")
        .args(["-m", "venv"])
        .arg(&venv)
        .output()
        .map_err(|e| format!("python3 not runnable: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "python3 -m venv failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let out = Command::new(venv.join("bin/pip"))
        .args(["install", "--quiet", RERUN_SDK])
        .output()
        .map_err(|e| format!("pip not runnable: {e}"))?;
    if !out.status.success() || !bin.exists() {
        let _ = std::fs::remove_dir_all(&venv);
        return Err(format!(
            "pip install {RERUN_SDK} failed: {}",
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(bin)
}

fn verify_rrd(rrd: &Path, scratch: &Path) {
    match rerun_cli() {
        Err(why) => eprintln!("skipped the recording check: {why}"),
        Ok(cli) => {
            let out = Command::new(&cli)
                .args(["rrd", "verify"])
                .arg(rrd)
                .env("XDG_CONFIG_HOME", scratch)
                .env("XDG_DATA_HOME", scratch)
                .output()
                .expect("rerun runs");
            assert!(
                out.status.success(),
                "rrd verify {}: {}{}",
                rrd.display(),
                String::from_utf8_lossy(&out.stdout),
                String::from_utf8_lossy(&out.stderr)
            );
        }
    }
}

#[test]
fn drive_in_tmux_shows_the_panel_pauses_quits_and_restores_the_terminal() {
    if !have_tmux() {
        eprintln!("skipped: tmux is not installed (.ci/run installs it with apt-get)");
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let tmux = Tmux::start(d);
    let bin = env!("CARGO_BIN_EXE_tracksim");
    let session = |n: usize| {
        format!(
            "{bin} drive --course munson --rrd {d}/s{n}.rrd --log {d}/s{n}.csv; echo exit=$?; \
             stty -a > {d}/stty{n}.txt; touch {d}/done{n}",
            d = d.display()
        )
    };

    // First session: drive, pause, steer, quit with q.
    tmux.type_line(&session(1));
    tmux.wait_for("tracksim drive  munson");
    assert_eq!(
        tmux.alternate_on(),
        "1",
        "the panel is on the alternate screen"
    );
    tmux.keys(&["Up", "Up", "Up", "Up", "Up"]);
    let s = tmux.wait_for("(to 0.50)");
    assert!(
        s.contains("reset to the start"),
        "key help on the panel:\n{s}"
    );
    std::thread::sleep(Duration::from_millis(1500));
    let s = tmux.screen();
    for needle in [
        "speed",
        "engine",
        "range",
        "fuel",
        "cross-track",
        "lap",
        "throttle [#",
    ] {
        assert!(s.contains(needle), "no `{needle}` on the panel:\n{s}");
    }
    tmux.keys(&["p"]);
    let s = tmux.wait_for("PAUSED");
    let t_paused = panel_time(&s);
    std::thread::sleep(Duration::from_millis(1000));
    let s = tmux.screen();
    assert_eq!(
        panel_time(&s),
        t_paused,
        "simulated time stands still while paused"
    );
    tmux.keys(&["p", "Left", "Left"]);
    tmux.wait_for("(to +0.10)");
    let s = tmux.wait_for("driving");
    assert!(panel_time(&s) > t_paused || !s.contains("PAUSED"));
    tmux.keys(&["q"]);
    wait_file(&d.join("done1"), &tmux);
    let s = tmux.screen();
    assert!(s.contains("exit=0"), "{s}");
    assert!(
        s.contains("Drive on munson: quit after 1 attempt(s)"),
        "{s}"
    );
    assert!(s.contains("input log:"), "{s}");
    assert_eq!(tmux.alternate_on(), "0", "back on the main screen");
    assert_cooked(&d.join("stty1.txt"));
    verify_rrd(&d.join("s1.rrd"), d);

    // Second session: Ctrl-C quits as cleanly.
    tmux.type_line("clear");
    tmux.type_line(&session(2));
    tmux.wait_for("tracksim drive  munson");
    tmux.keys(&["Up", "Up"]);
    tmux.wait_for("(to 0.20)");
    tmux.keys(&["C-c"]);
    wait_file(&d.join("done2"), &tmux);
    let s = tmux.screen();
    assert!(s.contains("exit=0"), "{s}");
    assert!(s.contains("Drive on munson: quit"), "{s}");
    assert_eq!(tmux.alternate_on(), "0");
    assert_cooked(&d.join("stty2.txt"));
    verify_rrd(&d.join("s2.rrd"), d);
    let log = std::fs::read_to_string(d.join("s2.csv")).unwrap();
    assert!(log.lines().count() > 10, "{log}");
}
