//! A gamepad as an [`InputSource`] (gilrs; Linux evdev through libudev): right trigger throttle,
//! left trigger brake, left stick across the yoke; Start pauses, Select (Back) resets, the Mode
//! (guide) button quits. Trigger and stick positions become control targets, which the
//! interactive driver's rate limits follow as they follow keys. gilrs's default filters apply
//! its dead zone to the stick.

use drivers::interactive::{Action, Control, InputEvent, InputSource};
use gilrs::{Axis, Button, EventType, Gilrs};

/// The first attached gamepad's events.
pub struct GamepadInput {
    gilrs: Gilrs,
}

impl std::fmt::Debug for GamepadInput {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("GamepadInput")
    }
}

impl GamepadInput {
    /// Opens the gamepad subsystem; fails when no gamepad is attached.
    pub fn open() -> anyhow::Result<(Self, String)> {
        let gilrs = Gilrs::new()
            .map_err(|e| anyhow::anyhow!("--input gamepad: cannot open the gamepads: {e}"))?;
        let name = gilrs
            .gamepads()
            .next()
            .map(|(_, g)| g.name().to_string())
            .ok_or_else(|| {
                anyhow::anyhow!(
                    "--input gamepad: no gamepad is attached (or readable: on Linux the user needs \
                     read access to /dev/input/event*)"
                )
            })?;
        Ok((Self { gilrs }, name))
    }
}

/// What matters of a gamepad event (gilrs's events carry a device code that only gilrs makes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PadEvent {
    /// An analogue button (trigger) moved to a value in [0, 1].
    Changed(Button, f32),
    /// A stick axis moved to a value in [-1, 1].
    Axis(Axis, f32),
    /// A button went down.
    Pressed(Button),
}

impl PadEvent {
    /// The gilrs event's content, if it is one of the kinds used.
    pub fn of(ev: EventType) -> Option<Self> {
        Some(match ev {
            EventType::ButtonChanged(b, v, _) => PadEvent::Changed(b, v),
            EventType::AxisChanged(a, v, _) => PadEvent::Axis(a, v),
            EventType::ButtonPressed(b, _) => PadEvent::Pressed(b),
            _ => return None,
        })
    }
}

/// The input event a gamepad event stands for.
pub fn event_of(ev: PadEvent) -> Option<InputEvent> {
    let set = |control, value: f32| InputEvent::Set {
        control,
        value: f64::from(value),
    };
    Some(match ev {
        PadEvent::Changed(Button::RightTrigger2, v) => set(Control::Throttle, v),
        PadEvent::Changed(Button::LeftTrigger2, v) => set(Control::Brake, v),
        // gilrs: stick right is +1; the yoke's +1 is left.
        PadEvent::Axis(Axis::LeftStickX, v) => set(Control::Steer, -v),
        PadEvent::Pressed(Button::Start) => InputEvent::Action(Action::Pause),
        PadEvent::Pressed(Button::Select) => InputEvent::Action(Action::Reset),
        PadEvent::Pressed(Button::Mode) => InputEvent::Action(Action::Quit),
        PadEvent::Pressed(Button::South) => InputEvent::Action(Action::CentreSteer),
        _ => return None,
    })
}

impl InputSource for GamepadInput {
    fn poll(&mut self, _sim_time_s: f64, out: &mut Vec<InputEvent>) -> std::io::Result<()> {
        while let Some(ev) = self.gilrs.next_event() {
            if let Some(e) = PadEvent::of(ev.event).and_then(event_of) {
                out.push(e);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn triggers_and_stick_set_targets() {
        assert_eq!(
            event_of(PadEvent::Changed(Button::RightTrigger2, 0.5)),
            Some(InputEvent::Set {
                control: Control::Throttle,
                value: 0.5
            })
        );
        assert_eq!(
            event_of(PadEvent::Axis(Axis::LeftStickX, 0.25)),
            Some(InputEvent::Set {
                control: Control::Steer,
                value: -0.25
            })
        );
        assert_eq!(
            event_of(PadEvent::Pressed(Button::Mode)),
            Some(InputEvent::Action(Action::Quit))
        );
        assert_eq!(event_of(PadEvent::Axis(Axis::RightStickY, 1.0)), None);
        assert_eq!(PadEvent::of(EventType::Connected), None);
    }
}
