//! The data driver: controls replayed from a table of `time_s, throttle, brake, steer`.
//!
//! **File.** CSV with a header row naming the columns `time_s` (simulated time, s, from the
//! start of the run), `throttle` (0 to 1), `brake` (0 to 1) and `steer` (-1 full right to +1
//! full left), in any order; other columns are ignored; blank lines and lines starting with `#`
//! are skipped. Times are >= 0 and strictly increasing; every value is a finite number in its
//! range. A file that breaks any of this is refused with its file name, line and column.
//!
//! **Between rows: sample and hold.** At each driver update at time `t` the driver gives the
//! row with the largest `time_s <= t` (before the first row: pedals released, yoke centred).
//! That is how the plant itself sees a driver (controls held between updates), so a log of a
//! run's driver updates replays the run exactly; a logger's coarser rows come out as a
//! staircase (resample them first where a ramp between rows is wanted). The last row marks the
//! end of the data: [`Replay::end_time_s`], at which a replaying run stops.

use std::fmt;
use std::sync::Arc;

use crate::observation::{Controls, Observation};
use crate::{Driver, DriverTelemetry};

/// The columns a replay file must have, in the order a log writes them.
pub const REPLAY_COLUMNS: [&str; 4] = ["time_s", "throttle", "brake", "steer"];

/// A replay file that could not be used.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReplayError {
    /// File name as given.
    pub file: String,
    /// Line number, from 1 (0 when the file has no lines at all).
    pub line: usize,
    /// Column name, when the fault is in one column.
    pub column: Option<String>,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for ReplayError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: line {}", self.file, self.line)?;
        if let Some(c) = &self.column {
            write!(f, ", column `{c}`")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for ReplayError {}

/// One row: the controls from `time_s` on.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayRow {
    /// Simulated time, s.
    pub time_s: f64,
    /// The controls.
    pub controls: Controls,
}

/// A validated replay table.
#[derive(Debug, Clone, PartialEq)]
pub struct ReplayTable {
    rows: Vec<ReplayRow>,
}

impl ReplayTable {
    /// Reads and checks a replay CSV; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, ReplayError> {
        let err = |line: usize, column: Option<&str>, message: String| ReplayError {
            file: file.to_string(),
            line,
            column: column.map(str::to_string),
            message,
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim()))
            .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
        let Some((header_line, header)) = lines.next() else {
            return Err(err(
                0,
                None,
                format!(
                    "the file is empty; expected a header `{}` and rows",
                    REPLAY_COLUMNS.join(", ")
                ),
            ));
        };
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        let mut col = [0usize; 4];
        for (k, want) in REPLAY_COLUMNS.iter().enumerate() {
            let found: Vec<usize> = (0..names.len()).filter(|&i| names[i] == *want).collect();
            match found.as_slice() {
                [i] => col[k] = *i,
                [] => {
                    return Err(err(
                        header_line,
                        Some(want),
                        format!(
                            "missing column `{want}` in the header `{header}`; expected the \
                             columns {}",
                            REPLAY_COLUMNS.join(", ")
                        ),
                    ))
                }
                _ => {
                    return Err(err(
                        header_line,
                        Some(want),
                        format!(
                            "column `{want}` appears {} times in the header",
                            found.len()
                        ),
                    ))
                }
            }
        }
        let ranges = [
            (0.0, f64::INFINITY, "a time >= 0 in seconds"),
            (0.0, 1.0, "a throttle from 0 to 1"),
            (0.0, 1.0, "a brake from 0 to 1"),
            (-1.0, 1.0, "a yoke from -1 (right) to 1 (left)"),
        ];
        let mut rows: Vec<ReplayRow> = Vec::new();
        let mut last_line = header_line;
        for (n, line) in lines {
            let fields: Vec<&str> = line.split(',').map(str::trim).collect();
            if fields.len() != names.len() {
                return Err(err(
                    n,
                    None,
                    format!(
                        "{} fields, but the header on line {header_line} has {}",
                        fields.len(),
                        names.len()
                    ),
                ));
            }
            let mut v = [0.0; 4];
            for (k, &c) in col.iter().enumerate() {
                let text = fields[c];
                let name = REPLAY_COLUMNS[k];
                let (lo, hi, what) = ranges[k];
                let x: f64 = text.parse().map_err(|_| {
                    err(
                        n,
                        Some(name),
                        format!("`{text}` is not a number; expected {what}"),
                    )
                })?;
                if x.is_nan() {
                    return Err(err(n, Some(name), format!("NaN; expected {what}")));
                }
                if !x.is_finite() || !(lo..=hi).contains(&x) {
                    return Err(err(
                        n,
                        Some(name),
                        format!("{x} is out of range; expected {what}"),
                    ));
                }
                v[k] = x;
            }
            if let Some(prev) = rows.last() {
                if v[0] <= prev.time_s {
                    return Err(err(
                        n,
                        Some("time_s"),
                        format!(
                            "time {} s is not after {} s on line {last_line}; times must \
                             increase strictly",
                            v[0], prev.time_s
                        ),
                    ));
                }
            }
            last_line = n;
            rows.push(ReplayRow {
                time_s: v[0],
                controls: Controls {
                    throttle: v[1],
                    brake: v[2],
                    steer: v[3],
                },
            });
        }
        if rows.is_empty() {
            return Err(err(
                header_line,
                None,
                "a header but no rows; expected at least one row of values".into(),
            ));
        }
        Ok(Self { rows })
    }

    /// The rows, in time order.
    pub fn rows(&self) -> &[ReplayRow] {
        &self.rows
    }

    /// Time of the last row, s: the end of the data.
    pub fn end_time_s(&self) -> f64 {
        self.rows.last().map_or(0.0, |r| r.time_s)
    }

    /// The controls held at `t_s`: the row with the largest time `<= t_s`, or released pedals
    /// and a centred yoke before the first row.
    pub fn at(&self, t_s: f64) -> Controls {
        let i = self.rows.partition_point(|r| r.time_s <= t_s);
        if i == 0 {
            Controls::default()
        } else {
            self.rows[i - 1].controls
        }
    }
}

/// The data driver (see the module docs).
#[derive(Debug, Clone)]
pub struct Replay {
    table: Arc<ReplayTable>,
}

impl Replay {
    /// A driver replaying `table`.
    pub fn new(table: Arc<ReplayTable>) -> Self {
        Self { table }
    }

    /// The table.
    pub fn table(&self) -> &ReplayTable {
        &self.table
    }

    /// Time of the last row, s.
    pub fn end_time_s(&self) -> f64 {
        self.table.end_time_s()
    }
}

impl Driver for Replay {
    fn name(&self) -> &str {
        "replay"
    }

    fn reset(&mut self) {}

    fn act(&mut self, obs: &Observation<'_>, _dt_s: f64) -> Controls {
        self.table.at(obs.time_s)
    }

    fn telemetry(&self) -> DriverTelemetry {
        DriverTelemetry::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "time_s, throttle, brake, steer\n0, 0.5, 0, 0.1\n0.01, 0.6, 0, -0.2\n";

    #[test]
    fn sample_and_hold_between_rows() {
        let t = ReplayTable::parse(
            "# logged\nsteer,time_s,brake,throttle,extra\n0,1,0,0.5,x\n-1,2,0.25,0,y\n",
            "f",
        )
        .unwrap();
        assert_eq!(t.rows().len(), 2);
        assert_eq!(t.at(0.5), Controls::default());
        assert_eq!(t.at(1.0).throttle, 0.5);
        assert_eq!(t.at(1.999).throttle, 0.5);
        assert_eq!(
            t.at(2.0),
            Controls {
                throttle: 0.0,
                brake: 0.25,
                steer: -1.0
            }
        );
        assert_eq!(t.at(1e9).steer, -1.0);
        assert_eq!(t.end_time_s(), 2.0);
    }

    #[test]
    fn values_come_back_bit_for_bit() {
        let x: f64 = 0.1 + 0.2; // 0.30000000000000004
        let text = format!("time_s,throttle,brake,steer\n{},{x},0,{}\n", 0.07, -x / 3.0);
        let t = ReplayTable::parse(&text, "f").unwrap();
        assert_eq!(t.rows()[0].controls.throttle.to_bits(), x.to_bits());
        assert_eq!(t.rows()[0].controls.steer.to_bits(), (-x / 3.0).to_bits());
        assert_eq!(t.rows()[0].time_s.to_bits(), 0.07f64.to_bits());
        assert!(ReplayTable::parse(GOOD, "f").is_ok());
    }

    #[test]
    fn bad_files_name_file_line_and_column() {
        let h = "time_s,throttle,brake,steer\n";
        for (text, line, column, needle) in [
            ("", 0, None, "empty"),
            (
                "time_s,throttle,steer\n0,0,0\n",
                1,
                Some("brake"),
                "missing column",
            ),
            (
                "time_s,throttle,brake,steer,brake\n",
                1,
                Some("brake"),
                "2 times",
            ),
            (h, 1, None, "no rows"),
            (
                &format!("{h}0,0,0,0\n0.2,0,0,0\n0.1,0,0,0\n") as &str,
                4,
                Some("time_s"),
                "not after 0.2 s on line 3",
            ),
            (
                &format!("{h}0,0,0,0\n0,0,0,0\n"),
                3,
                Some("time_s"),
                "increase strictly",
            ),
            (
                &format!("{h}0,1.5,0,0\n"),
                2,
                Some("throttle"),
                "out of range",
            ),
            (
                &format!("{h}0,0,-0.1,0\n"),
                2,
                Some("brake"),
                "out of range",
            ),
            (
                &format!("{h}0,0,0,1.01\n"),
                2,
                Some("steer"),
                "out of range",
            ),
            (&format!("{h}0,NaN,0,0\n"), 2, Some("throttle"), "NaN"),
            (&format!("{h}0,0,0,nan\n"), 2, Some("steer"), "NaN"),
            (
                &format!("{h}inf,0,0,0\n"),
                2,
                Some("time_s"),
                "out of range",
            ),
            (&format!("{h}-1,0,0,0\n"), 2, Some("time_s"), "out of range"),
            (
                &format!("{h}0,abc,0,0\n"),
                2,
                Some("throttle"),
                "not a number",
            ),
            (&format!("{h}0,0,0\n"), 2, None, "3 fields"),
        ] {
            let e = ReplayTable::parse(text, "run.csv").unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert_eq!(e.column.as_deref(), column, "{text:?}: {e}");
            assert!(e.message.contains(needle), "{text:?}: {e}");
            assert!(
                e.to_string().starts_with(&format!("run.csv: line {line}")),
                "{e}"
            );
        }
    }
}
