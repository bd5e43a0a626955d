//! A scripted input source: timed key presses and analogue settings from a text file, so a
//! session can be driven without a person (tests, demonstrations, `--input script:FILE`).
//!
//! One event per line, `TIME EVENT`, `#` starts a comment:
//!
//! ```text
//! # time_s  event
//! 0.0   up*6          # six presses of arrow-up at t = 0 s
//! 12.5  left*2
//! 14.0  c
//! 20.0  steer=-0.25   # an analogue setting, as a gamepad gives: throttle=, brake=, steer=
//! 30.0  q
//! ```
//!
//! `TIME` is simulated time in seconds (non-decreasing down the file); an event is delivered at
//! the first driver update at or after its time. `EVENT` is a key name (see
//! [`Key`](super::Key)'s names; it must be in the key map, [`action_for_key`]), optionally
//! `*N` for N presses, or `CONTROL=VALUE`.

use std::fmt;

use super::input::{action_for_key, Control, InputEvent, InputSource, Key};

/// A script line that could not be read.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ScriptError {
    /// File name as given.
    pub file: String,
    /// Line number, from 1.
    pub line: usize,
    /// What is wrong and what was expected.
    pub message: String,
}

impl fmt::Display for ScriptError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: line {}: {}", self.file, self.line, self.message)
    }
}

impl std::error::Error for ScriptError {}

/// Most presses one script line may ask for (a typo such as `up*1000000` is refused).
const MAX_REPEAT: usize = 1000;

/// Timed input events read from a script.
#[derive(Debug, Clone, PartialEq)]
pub struct ScriptedInput {
    events: Vec<(f64, InputEvent)>,
    next: usize,
}

impl ScriptedInput {
    /// Events at the given simulated times (sorted by time, stable).
    pub fn new(mut events: Vec<(f64, InputEvent)>) -> Self {
        events.sort_by(|a, b| a.0.total_cmp(&b.0));
        Self { events, next: 0 }
    }

    /// Reads a script; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, ScriptError> {
        let mut events = Vec::new();
        let mut last_t = 0.0_f64;
        for (i, raw) in text.lines().enumerate() {
            let err = |message: String| ScriptError {
                file: file.to_string(),
                line: i + 1,
                message,
            };
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.is_empty() {
                continue;
            }
            let mut parts = line.split_whitespace();
            let (Some(t_text), Some(ev_text), None) = (parts.next(), parts.next(), parts.next())
            else {
                return Err(err(format!(
                    "expected `TIME EVENT` (e.g. `1.5 up*3`), found `{line}`"
                )));
            };
            let t: f64 = t_text
                .parse()
                .ok()
                .filter(|t: &f64| t.is_finite() && *t >= 0.0)
                .ok_or_else(|| err(format!("time `{t_text}` is not a time >= 0 in seconds")))?;
            if t < last_t {
                return Err(err(format!(
                    "time {t} s is before the previous line's {last_t} s; times must not decrease"
                )));
            }
            last_t = t;
            if let Some((name, value)) = ev_text.split_once('=') {
                let control = match name {
                    "throttle" => Control::Throttle,
                    "brake" => Control::Brake,
                    "steer" => Control::Steer,
                    _ => {
                        return Err(err(format!(
                            "`{name}` is not a control (expected throttle, brake or steer)"
                        )))
                    }
                };
                let (lo, hi) = if control == Control::Steer {
                    (-1.0, 1.0)
                } else {
                    (0.0, 1.0)
                };
                let v: f64 = value
                    .parse()
                    .ok()
                    .filter(|v: &f64| (lo..=hi).contains(v))
                    .ok_or_else(|| {
                        err(format!("`{value}` is not a {name} value in [{lo}, {hi}]"))
                    })?;
                events.push((t, InputEvent::Set { control, value: v }));
                continue;
            }
            let (key_text, n) = match ev_text.split_once('*') {
                None => (ev_text, 1),
                Some((k, n)) => (
                    k,
                    n.parse::<usize>()
                        .ok()
                        .filter(|n| (1..=MAX_REPEAT).contains(n))
                        .ok_or_else(|| {
                            err(format!(
                                "`*{n}` is not a press count from 1 to {MAX_REPEAT}"
                            ))
                        })?,
                ),
            };
            let key: Key = key_text.parse().map_err(err)?;
            let action = action_for_key(key)
                .ok_or_else(|| err(format!("key `{key}` does nothing in the key map")))?;
            events.extend(std::iter::repeat_n((t, InputEvent::Action(action)), n));
        }
        Ok(Self::new(events))
    }

    /// The events, with their times.
    pub fn events(&self) -> &[(f64, InputEvent)] {
        &self.events
    }

    /// Starts the script again from its first event (after a reset to the start).
    pub fn rewind(&mut self) {
        self.next = 0;
    }
}

impl InputSource for ScriptedInput {
    fn poll(&mut self, sim_time_s: f64, out: &mut Vec<InputEvent>) -> std::io::Result<()> {
        while let Some(&(t, ev)) = self.events.get(self.next) {
            if t > sim_time_s {
                break;
            }
            out.push(ev);
            self.next += 1;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::super::input::Action;
    use super::*;

    #[test]
    fn parses_keys_repeats_settings_and_comments() {
        let s = ScriptedInput::parse(
            "# a comment\n0 up*3\n\n1.5 left # yoke\n2 steer=-0.25\n3 q\n",
            "s.txt",
        )
        .unwrap();
        let ev = s.events();
        assert_eq!(ev.len(), 6);
        assert_eq!(ev[0], (0.0, InputEvent::Action(Action::Accelerate)));
        assert_eq!(ev[3], (1.5, InputEvent::Action(Action::SteerLeft)));
        assert_eq!(
            ev[4],
            (
                2.0,
                InputEvent::Set {
                    control: Control::Steer,
                    value: -0.25
                }
            )
        );
        assert_eq!(ev[5], (3.0, InputEvent::Action(Action::Quit)));
    }

    #[test]
    fn poll_releases_events_by_simulated_time() {
        let mut s = ScriptedInput::parse("0 up\n1 down\n1 down\n2 q\n", "s").unwrap();
        let mut out = Vec::new();
        s.poll(0.5, &mut out).unwrap();
        assert_eq!(out.len(), 1);
        s.poll(0.99, &mut out).unwrap();
        assert_eq!(out.len(), 1);
        s.poll(1.0, &mut out).unwrap();
        assert_eq!(out.len(), 3);
        s.poll(5.0, &mut out).unwrap();
        assert_eq!(out.len(), 4);
        s.rewind();
        out.clear();
        s.poll(0.0, &mut out).unwrap();
        assert_eq!(out.len(), 1);
    }

    #[test]
    fn bad_lines_are_refused_with_their_line_number() {
        for (text, line, needle) in [
            ("0 up\nx up\n", 2, "time `x`"),
            ("1 up\n0.5 up\n", 2, "before the previous"),
            ("0 upp\n", 1, "not a key"),
            ("0 z\n", 1, "does nothing"),
            ("0 up*0\n", 1, "press count"),
            ("0 throttle=2\n", 1, "not a throttle value"),
            ("0 gear=1\n", 1, "not a control"),
            ("0\n", 1, "TIME EVENT"),
            ("0 up down\n", 1, "TIME EVENT"),
            ("-1 up\n", 1, ">= 0"),
        ] {
            let e = ScriptedInput::parse(text, "in.txt").unwrap_err();
            assert_eq!(e.line, line, "{text:?}: {e}");
            assert!(e.to_string().starts_with("in.txt: line "), "{e}");
            assert!(e.message.contains(needle), "{text:?}: {e}");
        }
    }
}
