//! Writing a driver file after `tracksim tune`: the input file's tables other than `[speed_loop]`
//! are copied verbatim (values and their provenance comments), and a new `[speed_loop]` table
//! holds the rule and the measured schedule, each value with a "measured: relay test ..." comment.

use std::fmt::Write as _;

use drivers::TuningRule;

use super::driver_file::SchedulePoint;
use crate::sim::relay::{MEASURED_CYCLES, RELAY_AMPLITUDE, SETTLE_S, TUNE_GRADES, WARMUP_CYCLES};

/// The tune grades in percent, e.g. `0/+1/+2`.
fn grades_pct() -> String {
    let g: Vec<String> = TUNE_GRADES
        .iter()
        .map(|g| {
            if *g == 0.0 {
                "0".to_string()
            } else {
                format!("{:+}", g * 100.0)
            }
        })
        .collect();
    g.join("/")
}

/// The table-header name of a TOML line (`[a.b]` or `[[a.b]]`), if the line is one.
fn header_name(line: &str) -> Option<&str> {
    let t = line.trim();
    if !t.starts_with('[') {
        return None;
    }
    let inner = t.trim_start_matches('[');
    let end = inner.find(']')?;
    Some(inner[..end].trim())
}

/// The input's text without its leading comment block (up to the first blank line) and without the `speed_loop` tables.
/// Comment lines just above a table header travel with that table.
fn copied_tables(input: &str) -> String {
    let mut out = String::new();
    let mut pending = String::new();
    let mut in_header_block = true;
    let mut skipping = false;
    for line in input.lines() {
        let t = line.trim();
        if in_header_block {
            // the header is the comment block up to the first blank line
            if t.starts_with('#') {
                continue;
            }
            in_header_block = false;
            if t.is_empty() {
                continue;
            }
        }
        if t.is_empty() || t.starts_with('#') {
            pending.push_str(line);
            pending.push('\n');
            continue;
        }
        if let Some(name) = header_name(line) {
            skipping = name == "speed_loop" || name.starts_with("speed_loop.");
        }
        if !skipping {
            out.push_str(&pending);
            out.push_str(line);
            out.push('\n');
        }
        pending.clear();
    }
    out.trim_end().to_string()
}

/// The driver file `tracksim tune` writes: a header naming the command (`command`, without dates),
/// the tables of `input` other than `[speed_loop]`, and `[speed_loop]` with `rule` and `schedule`.
/// Floats are written in Rust's shortest round-trip form, so reading the file back gives the same
/// bits.
pub fn write_driver_file(
    input: &str,
    schedule: &[SchedulePoint],
    rule: TuningRule,
    command: &str,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# PID path follower driver file (tracksim lap --driver FILE).\n\
         # Written by `tracksim tune`:\n\
         #   {command}\n\
         # The [speed_loop] table was measured by relay feedback; every other table and its\n\
         # source comments are copied from the input driver file.\n\
         # Units: SI unless the key's suffix says otherwise (_kph, _g)."
    );
    s.push('\n');
    s.push_str(&copied_tables(input));
    s.push_str("\n\n");
    let _ = writeln!(
        s,
        "# Speed loop: PID on speed error to throttle (>= 0) or brake (< 0). Gains come from the\n\
         # schedule's Ku and Tu, linearly interpolated at the lap's target speed, by `rule`\n\
         # [@pessen-rule] [@zn-overshoot-rules]; outside the schedule a lap runs the relay itself.\n\
         [speed_loop]\n\
         rule = \"{}\" # chosen with `tracksim tune --rule`",
        rule.name()
    );
    for p in schedule {
        let _ = writeln!(
            s,
            "\n[[speed_loop.schedule]]\n\
             # measured: relay test at {kph} km/h, relay +-{RELAY_AMPLITUDE} throttle about the bias that\n\
             # held the speed after {SETTLE_S} s of PI settling; Tu is the mean period of {MEASURED_CYCLES} cycles\n\
             # after {WARMUP_CYCLES} warm-up cycles, Ku = 4 h / (pi a) [@cal-speed-loop] [@relay-feedback]; the least Ku (with its Tu) and the longest Tu of grades {grades} %\n\
             speed_kph = {kph:?} # set point of the relay test\n\
             ku = {ku:?} # measured: relay test, Ku={ku:.4} throttle per m/s\n\
             tu = {tu:?} # measured: relay test, Tu={tu:.3} s of the least-Ku test (derivative time)\n\
             tu_slowest = {ts:?} # measured: relay tests, longest Tu={ts:.3} s (integral time)\n\
             bias_throttle = {b:?} # measured: relay test, throttle that held {kph} km/h in that test",
            kph = p.speed_kph,
            ku = p.ku,
            tu = p.tu,
            ts = p.tu_integral(),
            b = p.bias_throttle,
            grades = grades_pct(),
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::files::driver_file::{DriverFile, PID_FOLLOWER_TOML};

    #[test]
    fn the_embedded_driver_file_is_what_tune_writes() {
        // The header's command line, then the file regenerated from itself: byte for byte.
        let cmd = PID_FOLLOWER_TOML
            .lines()
            .find_map(|l| l.strip_prefix("#   tracksim tune"))
            .map(|rest| format!("tracksim tune{rest}"))
            .expect("the header names the tune command");
        let d = DriverFile::embedded();
        let again = write_driver_file(PID_FOLLOWER_TOML, &d.schedule, d.rule, &cmd);
        assert_eq!(again, PID_FOLLOWER_TOML);
    }

    #[test]
    fn copies_other_tables_with_comments_and_drops_the_old_schedule() {
        let input = "# old header\n\n# about lateral\n[lateral]\na = 1 # src\n\n\
                     [speed_loop]\nrule = \"pessen\"\n[[speed_loop.schedule]]\nspeed_kph = 1.0\n\
                     # about planning\n[speed_planning]\nb = 2\n";
        let out = copied_tables(input);
        assert!(!out.contains("old header"), "{out}");
        assert!(
            out.contains("# about lateral\n[lateral]\na = 1 # src"),
            "{out}"
        );
        assert!(
            out.contains("# about planning\n[speed_planning]\nb = 2"),
            "{out}"
        );
        assert!(
            !out.contains("pessen") && !out.contains("speed_kph"),
            "{out}"
        );
    }
}
