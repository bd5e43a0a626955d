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

/// The input event a gamepad event stands for.
pub fn event_of(ev: EventType) -> Option<InputEvent> {
    let set = |control, value: f32| InputEvent::Set {
        control,
        value: f64::from(value),
    };
    Some(match ev {
        EventType::ButtonChanged(Button::RightTrigger2, v, _) => set(Control::Throttle, v),
        EventType::ButtonChanged(Button::LeftTrigger2, v, _) => set(Control::Brake, v),
        // gilrs: stick right is +1; the yoke's +1 is left.
        EventType::AxisChanged(Axis::LeftStickX, v, _) => set(Control::Steer, -v),
        EventType::ButtonPressed(Button::Start, _) => InputEvent::Action(Action::Pause),
        EventType::ButtonPressed(Button::Select, _) => InputEvent::Action(Action::Reset),
        EventType::ButtonPressed(Button::Mode, _) => InputEvent::Action(Action::Quit),
        EventType::ButtonPressed(Button::South, _) => InputEvent::Action(Action::CentreSteer),
        _ => return None,
    })
}

impl InputSource for GamepadInput {
    fn poll(&mut self, _sim_time_s: f64, out: &mut Vec<InputEvent>) -> std::io::Result<()> {
        while let Some(ev) = self.gilrs.next_event() {
            if let Some(e) = event_of(ev.event) {
                out.push(e);
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gilrs::ev::Code;

    #[test]
    fn triggers_and_stick_set_targets() {
        let code = Code::default();
        assert_eq!(
            event_of(EventType::ButtonChanged(Button::RightTrigger2, 0.5, code)),
            Some(InputEvent::Set {
                control: Control::Throttle,
                value: 0.5
            })
        );
        assert_eq!(
            event_of(EventType::AxisChanged(Axis::LeftStickX, 0.25, code)),
            Some(InputEvent::Set {
                control: Control::Steer,
                value: -0.25
            })
        );
        assert_eq!(
            event_of(EventType::ButtonPressed(Button::Mode, code)),
            Some(InputEvent::Action(Action::Quit))
        );
        assert_eq!(event_of(EventType::Connected), None);
    }
}
