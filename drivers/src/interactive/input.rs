//! Input events, the key map and the input-source abstraction.
//!
//! A terminal, a gamepad or a script produces [`InputEvent`]s; the session polls its
//! [`InputSource`] once per driver update and hands the events to
//! [`InteractiveDriver::apply`](super::InteractiveDriver::apply). Nothing here touches a terminal
//! or a device, so the key-to-ramp logic is tested with injected events.

use std::fmt;
use std::str::FromStr;

/// A key as the terminal layer reports it, independent of any terminal library.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Key {
    /// Arrow up.
    Up,
    /// Arrow down.
    Down,
    /// Arrow left.
    Left,
    /// Arrow right.
    Right,
    /// Space bar.
    Space,
    /// Escape.
    Esc,
    /// Ctrl-C (in raw mode the terminal delivers it as a key, not as a signal).
    CtrlC,
    /// A printable character, as typed (lower case for letters without shift).
    Char(char),
}

impl FromStr for Key {
    type Err = String;

    /// Key names as scripts write them: `up`, `down`, `left`, `right`, `space`, `esc`,
    /// `ctrl-c`, or one character (`q`, `p`, `w`, ...).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s {
            "up" => Key::Up,
            "down" => Key::Down,
            "left" => Key::Left,
            "right" => Key::Right,
            "space" => Key::Space,
            "esc" => Key::Esc,
            "ctrl-c" => Key::CtrlC,
            _ => {
                let mut chars = s.chars();
                match (chars.next(), chars.next()) {
                    (Some(c), None) => Key::Char(c),
                    _ => {
                        return Err(format!(
                            "`{s}` is not a key (expected up, down, left, right, space, esc, \
                             ctrl-c or one character)"
                        ))
                    }
                }
            }
        })
    }
}

impl fmt::Display for Key {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Key::Up => f.write_str("up"),
            Key::Down => f.write_str("down"),
            Key::Left => f.write_str("left"),
            Key::Right => f.write_str("right"),
            Key::Space => f.write_str("space"),
            Key::Esc => f.write_str("esc"),
            Key::CtrlC => f.write_str("ctrl-c"),
            Key::Char(c) => write!(f, "{c}"),
        }
    }
}

/// What a key press or a button asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Action {
    /// One notch toward more throttle: releases the brake first if it is applied (one foot
    /// moving between the pedals).
    Accelerate,
    /// One notch toward more brake: releases the throttle first if it is applied.
    Decelerate,
    /// One notch of yoke to the left.
    SteerLeft,
    /// One notch of yoke to the right.
    SteerRight,
    /// Yoke back to the centre.
    CentreSteer,
    /// Both pedals released.
    ReleasePedals,
    /// Throttle released and the brake floored.
    FullBrake,
    /// Pause or resume the session.
    Pause,
    /// Start again from the start line, at rest.
    Reset,
    /// End the session.
    Quit,
}

/// The three controls, for absolute settings from an analogue input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Accelerator pedal, 0 to 1.
    Throttle,
    /// Service brake, 0 to 1.
    Brake,
    /// Yoke, -1 (right) to +1 (left).
    Steer,
}

/// One input event.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum InputEvent {
    /// A discrete action (a key press, a button).
    Action(Action),
    /// An analogue input moved: the target of `control` is now `value` (clamped to its range).
    Set {
        /// Which control.
        control: Control,
        /// New target.
        value: f64,
    },
}

/// A command the session (not the driver) carries out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SessionCommand {
    /// Pause or resume.
    Pause,
    /// Back to the start at rest.
    Reset,
    /// End the session.
    Quit,
}

/// The key map: arrows or WASD for the pedals and the yoke, `c` centres the yoke, `x` releases
/// both pedals, space brakes hard, `p` pauses, `r` resets, `q`, Esc or Ctrl-C quit.
pub fn action_for_key(key: Key) -> Option<Action> {
    Some(match key {
        Key::Up | Key::Char('w') => Action::Accelerate,
        Key::Down | Key::Char('s') => Action::Decelerate,
        Key::Left | Key::Char('a') => Action::SteerLeft,
        Key::Right | Key::Char('d') => Action::SteerRight,
        Key::Char('c') => Action::CentreSteer,
        Key::Char('x') => Action::ReleasePedals,
        Key::Space => Action::FullBrake,
        Key::Char('p') => Action::Pause,
        Key::Char('r') => Action::Reset,
        Key::Char('q') | Key::Esc | Key::CtrlC => Action::Quit,
        _ => return None,
    })
}

/// The key map as (keys, what they do) lines, for the heads-up display and `--help`.
pub const KEY_HELP: &[(&str, &str)] = &[
    ("up / w", "more throttle (releases the brake first)"),
    ("down / s", "more brake (releases the throttle first)"),
    ("left / a, right / d", "yoke one notch left, right"),
    ("c", "centre the yoke"),
    ("x", "release both pedals"),
    ("space", "full brake"),
    ("p", "pause / resume"),
    ("r", "reset to the start"),
    ("q / Esc / Ctrl-C", "quit"),
];

/// Where input events come from: a terminal, a gamepad, a script.
pub trait InputSource {
    /// Appends the events that arrived since the last call to `out`, at simulated time
    /// `sim_time_s` (a script uses it to release its events; live sources ignore it and return
    /// what is pending without waiting).
    fn poll(&mut self, sim_time_s: f64, out: &mut Vec<InputEvent>) -> std::io::Result<()>;

    /// Waits up to `timeout` for an event (while paused, say) and appends what arrived. The
    /// default does not wait.
    fn wait(
        &mut self,
        sim_time_s: f64,
        timeout: std::time::Duration,
        out: &mut Vec<InputEvent>,
    ) -> std::io::Result<()> {
        let _ = timeout;
        self.poll(sim_time_s, out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn key_names_round_trip() {
        for k in [
            Key::Up,
            Key::Down,
            Key::Left,
            Key::Right,
            Key::Space,
            Key::Esc,
            Key::CtrlC,
            Key::Char('q'),
        ] {
            assert_eq!(k.to_string().parse::<Key>(), Ok(k));
        }
        assert!("upp".parse::<Key>().is_err());
        assert!("".parse::<Key>().is_err());
    }

    #[test]
    fn quit_keys() {
        for k in [Key::Char('q'), Key::Esc, Key::CtrlC] {
            assert_eq!(action_for_key(k), Some(Action::Quit));
        }
        assert_eq!(action_for_key(Key::Char('z')), None);
    }
}
