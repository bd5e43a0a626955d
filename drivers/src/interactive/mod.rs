//! The interactive driver: a person at a keyboard or a gamepad.
//!
//! Input moves **targets**; the controls the plant receives follow them through **rate
//! limits**, so a key press (a step) reaches the plant as a ramp, as a foot or a hand moves a
//! pedal or a yoke:
//!
//! ```text
//! u[k+1] = u[k] + clamp(target - u[k], -r_fall dt, +r_rise dt)
//! ```
//!
//! at every driver update of length `dt`, starting from the update at which the event arrives.
//! A key press moves a pedal target by one notch (1/[`KeySteps::pedal_notches`] of its travel)
//! and the yoke target by 1/[`KeySteps::steer_notches`]. Terminals report key presses and their
//! auto-repeat but not releases, so the yoke stays where it was set until it is moved back or
//! centred; holding a key repeats it (typically after 0.5-0.7 s, 25-30 times a second), faster
//! than the rate limits, so a held key gives the documented ramp. A gamepad sets the targets
//! directly (triggers: pedals; left stick: yoke) and the same limits apply.
//!
//! The driver also projects its pose onto the course (when there is one) for the cross-track
//! error, heading error and station it reports as telemetry; it has no target speed.

pub mod input;
pub mod script;

use crate::observation::{Controls, Observation};
use crate::{Driver, DriverTelemetry};
pub use input::{
    action_for_key, Action, Control, InputEvent, InputSource, Key, SessionCommand, KEY_HELP,
};

/// How fast the controls may follow their targets, in full travel per second.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RampRates {
    /// Throttle being pressed, 1/s.
    pub throttle_rise_per_s: f64,
    /// Throttle being released, 1/s.
    pub throttle_fall_per_s: f64,
    /// Brake being pressed, 1/s.
    pub brake_rise_per_s: f64,
    /// Brake being released, 1/s.
    pub brake_fall_per_s: f64,
    /// Yoke, either way, 1/s (of the travel from centre to a stop).
    pub steer_per_s: f64,
}

impl Default for RampRates {
    /// - throttle 1.0/s pressing (estimate: a smooth press from idle to the floor takes about a
    ///   second; quicker is a stab, which is what the ramp exists to avoid), 2.0/s releasing
    ///   (estimate: lifting off is quicker than pressing);
    /// - brake 2.0/s both ways (estimate: a firm, not panic, brake application reaches full
    ///   pedal in about half a second; panic stops are faster, about 0.2 s);
    /// - yoke 0.5/s (estimate: centre to a stop in 2 s; the scripted maneuver's logistic entry
    ///   peaks at 0.2/s and a person correcting a line moves faster than that script; one
    ///   notch of 1/20 takes 0.1 s).
    fn default() -> Self {
        Self {
            throttle_rise_per_s: 1.0,
            throttle_fall_per_s: 2.0,
            brake_rise_per_s: 2.0,
            brake_fall_per_s: 2.0,
            steer_per_s: 0.5,
        }
    }
}

/// How far one key press moves a target.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KeySteps {
    /// Notches over a pedal's full travel (one press moves a pedal target by 1/this).
    pub pedal_notches: u32,
    /// Notches from the centre to a stop of the yoke.
    pub steer_notches: u32,
}

impl Default for KeySteps {
    /// 10 pedal notches (estimate: ten presses to the floor, 0.1 per press, a useful part-throttle
    /// resolution without tiring the finger) and 20 yoke notches (estimate: 0.05 of yoke is
    /// about the smallest correction that shows on Munson's curves; a held key reaches a stop in
    /// under a second of auto-repeat, so the rate limit, not the notch, sets the speed).
    fn default() -> Self {
        Self {
            pedal_notches: 10,
            steer_notches: 20,
        }
    }
}

/// The interactive driver's settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct InteractiveParams {
    /// Rate limits.
    pub rates: RampRates,
    /// Key notches.
    pub steps: KeySteps,
}

/// A person driving through keys or a gamepad (see the module docs).
#[derive(Debug, Clone)]
pub struct InteractiveDriver {
    params: InteractiveParams,
    target: Controls,
    output: Controls,
    hint: Option<f64>,
    telemetry: DriverTelemetry,
}

/// One notch up or down from `value` on a scale of `notches` per unit, clamped to `[lo, hi]`.
fn notch(value: f64, notches: u32, dir: f64, lo: f64, hi: f64) -> f64 {
    let n = f64::from(notches.max(1));
    (((value * n).round() + dir) / n).clamp(lo, hi)
}

/// Relative slack on the last step of a ramp: a ramp accumulated in steps of `r dt` carries
/// rounding of order 1e-16, which would otherwise leave a remainder of that size for one more
/// update instead of landing on the target (estimate: far above the rounding, far below any
/// step that matters).
const RAMP_SNAP: f64 = 1e-9;

/// `value` moved toward `target` by at most `rise dt` up or `fall dt` down; lands on the target
/// exactly when it is within reach.
fn ramp(value: f64, target: f64, rise: f64, fall: f64, dt: f64) -> f64 {
    let d = target - value;
    if d > 0.0 {
        let step = rise * dt;
        if d <= step * (1.0 + RAMP_SNAP) {
            target
        } else {
            value + step
        }
    } else if d < 0.0 {
        let step = fall * dt;
        if -d <= step * (1.0 + RAMP_SNAP) {
            target
        } else {
            value - step
        }
    } else {
        value
    }
}

impl InteractiveDriver {
    /// A driver at rest: pedals released, yoke centred.
    pub fn new(params: InteractiveParams) -> Self {
        Self {
            params,
            target: Controls::default(),
            output: Controls::default(),
            hint: None,
            telemetry: DriverTelemetry::default(),
        }
    }

    /// The settings.
    pub fn params(&self) -> &InteractiveParams {
        &self.params
    }

    /// Where the controls are heading.
    pub fn target(&self) -> Controls {
        self.target
    }

    /// The controls given at the last update.
    pub fn output(&self) -> Controls {
        self.output
    }

    /// Applies one input event to the targets. Pause, reset and quit are not the driver's
    /// business: they come back as a [`SessionCommand`] for the session to carry out.
    pub fn apply(&mut self, event: InputEvent) -> Option<SessionCommand> {
        let s = self.params.steps;
        let t = &mut self.target;
        match event {
            InputEvent::Set { control, value } => {
                let v = if value.is_nan() { 0.0 } else { value };
                match control {
                    Control::Throttle => t.throttle = v.clamp(0.0, 1.0),
                    Control::Brake => t.brake = v.clamp(0.0, 1.0),
                    Control::Steer => t.steer = v.clamp(-1.0, 1.0),
                }
            }
            InputEvent::Action(a) => match a {
                Action::Accelerate => {
                    if t.brake > 0.0 {
                        t.brake = notch(t.brake, s.pedal_notches, -1.0, 0.0, 1.0);
                    } else {
                        t.throttle = notch(t.throttle, s.pedal_notches, 1.0, 0.0, 1.0);
                    }
                }
                Action::Decelerate => {
                    if t.throttle > 0.0 {
                        t.throttle = notch(t.throttle, s.pedal_notches, -1.0, 0.0, 1.0);
                    } else {
                        t.brake = notch(t.brake, s.pedal_notches, 1.0, 0.0, 1.0);
                    }
                }
                Action::SteerLeft => t.steer = notch(t.steer, s.steer_notches, 1.0, -1.0, 1.0),
                Action::SteerRight => t.steer = notch(t.steer, s.steer_notches, -1.0, -1.0, 1.0),
                Action::CentreSteer => t.steer = 0.0,
                Action::ReleasePedals => {
                    t.throttle = 0.0;
                    t.brake = 0.0;
                }
                Action::FullBrake => {
                    t.throttle = 0.0;
                    t.brake = 1.0;
                }
                Action::Pause => return Some(SessionCommand::Pause),
                Action::Reset => return Some(SessionCommand::Reset),
                Action::Quit => return Some(SessionCommand::Quit),
            },
        }
        None
    }
}

impl Driver for InteractiveDriver {
    fn name(&self) -> &str {
        "interactive"
    }

    fn reset(&mut self) {
        *self = Self::new(self.params);
    }

    fn act(&mut self, obs: &Observation<'_>, dt_s: f64) -> Controls {
        let r = self.params.rates;
        let (o, t) = (&mut self.output, self.target);
        o.throttle = ramp(
            o.throttle,
            t.throttle,
            r.throttle_rise_per_s,
            r.throttle_fall_per_s,
            dt_s,
        );
        o.brake = ramp(
            o.brake,
            t.brake,
            r.brake_rise_per_s,
            r.brake_fall_per_s,
            dt_s,
        );
        o.steer = ramp(o.steer, t.steer, r.steer_per_s, r.steer_per_s, dt_s);
        if let Some(path) = obs.path {
            let p = obs.pose;
            let proj = path.project(p.x_m, p.y_m, p.heading_rad, self.hint);
            self.hint = Some(proj.station_m);
            self.telemetry.cross_track_m = proj.lateral_m;
            self.telemetry.heading_error_rad = proj.heading_error_rad;
            self.telemetry.station_m = proj.station_m;
        }
        self.output
    }

    fn telemetry(&self) -> DriverTelemetry {
        self.telemetry
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::Pose;

    const DT: f64 = 0.01;

    fn obs(t: f64) -> Observation<'static> {
        Observation {
            time_s: t,
            pose: Pose::default(),
            speed_mps: 0.0,
            yaw_rate_rps: 0.0,
            accel_mps2: 0.0,
            path: None,
        }
    }

    fn press(d: &mut InteractiveDriver, a: Action, n: usize) {
        for _ in 0..n {
            assert_eq!(d.apply(InputEvent::Action(a)), None);
        }
    }

    /// Runs `n` updates and returns the outputs.
    fn run(d: &mut InteractiveDriver, n: usize) -> Vec<Controls> {
        (0..n).map(|k| d.act(&obs(k as f64 * DT), DT)).collect()
    }

    #[test]
    fn a_throttle_notch_ramps_at_the_rise_rate_and_stops_on_the_target() {
        let mut d = InteractiveDriver::new(InteractiveParams::default());
        press(&mut d, Action::Accelerate, 3);
        assert_eq!(d.target().throttle, 0.3);
        let out = run(&mut d, 40);
        // 1.0/s at 10 ms: 0.01 per update, reaching 0.3 after 30 updates and staying there.
        for (k, c) in out.iter().enumerate() {
            let want = (0.01 * (k + 1) as f64).min(0.3);
            assert!(
                (c.throttle - want).abs() < 1e-12,
                "update {k}: {}",
                c.throttle
            );
            assert_eq!(c.brake, 0.0);
        }
        assert_eq!(out[29].throttle, 0.3);
        assert_eq!(out[39].throttle, 0.3);
    }

    #[test]
    fn decelerate_releases_throttle_before_braking_and_brake_ramps_at_its_rate() {
        let mut d = InteractiveDriver::new(InteractiveParams::default());
        press(&mut d, Action::Accelerate, 2);
        run(&mut d, 30);
        assert_eq!(d.output().throttle, 0.2);
        press(&mut d, Action::Decelerate, 2);
        assert_eq!(d.target().throttle, 0.0);
        assert_eq!(d.target().brake, 0.0);
        press(&mut d, Action::Decelerate, 5);
        assert_eq!(d.target().brake, 0.5);
        let out = run(&mut d, 30);
        // throttle falls at 2.0/s (0.02 per update): 0.2 -> 0 in 10 updates
        assert!((out[4].throttle - 0.1).abs() < 1e-12);
        assert_eq!(out[9].throttle, 0.0);
        // brake rises at 2.0/s: 0.5 in 25 updates
        assert!((out[9].brake - 0.2).abs() < 1e-12);
        assert_eq!(out[24].brake, 0.5);
        // accelerate now lifts the brake a notch at a time
        press(&mut d, Action::Accelerate, 1);
        assert_eq!(d.target().brake, 0.4);
        assert_eq!(d.target().throttle, 0.0);
    }

    #[test]
    fn yoke_notches_ramp_at_the_steer_rate_and_clamp_at_the_stops() {
        let mut d = InteractiveDriver::new(InteractiveParams::default());
        press(&mut d, Action::SteerLeft, 4);
        assert_eq!(d.target().steer, 0.2);
        let out = run(&mut d, 50);
        // 0.5/s: 0.005 per update, 0.2 after 40 updates
        assert!((out[19].steer - 0.1).abs() < 1e-12);
        assert_eq!(out[39].steer, 0.2);
        press(&mut d, Action::SteerRight, 100);
        assert_eq!(d.target().steer, -1.0);
        let out = run(&mut d, 250);
        // from 0.2 to -1.0 at 0.005 per update: 240 updates
        assert!(out[238].steer > -1.0);
        assert_eq!(out[239].steer, -1.0);
        assert!(out
            .windows(2)
            .all(|w| w[0].steer - w[1].steer <= 0.005 + 1e-12));
        press(&mut d, Action::CentreSteer, 1);
        assert_eq!(d.target().steer, 0.0);
    }

    #[test]
    fn full_brake_and_release() {
        let mut d = InteractiveDriver::new(InteractiveParams::default());
        press(&mut d, Action::Accelerate, 10);
        assert_eq!(d.target().throttle, 1.0);
        press(&mut d, Action::Accelerate, 1);
        assert_eq!(d.target().throttle, 1.0);
        press(&mut d, Action::FullBrake, 1);
        assert_eq!(
            d.target(),
            Controls {
                throttle: 0.0,
                brake: 1.0,
                steer: 0.0
            }
        );
        press(&mut d, Action::ReleasePedals, 1);
        assert_eq!(d.target(), Controls::default());
    }

    #[test]
    fn gamepad_settings_are_clamped_and_rate_limited() {
        let mut d = InteractiveDriver::new(InteractiveParams::default());
        d.apply(InputEvent::Set {
            control: Control::Throttle,
            value: 1.7,
        });
        d.apply(InputEvent::Set {
            control: Control::Steer,
            value: -0.3,
        });
        d.apply(InputEvent::Set {
            control: Control::Brake,
            value: f64::NAN,
        });
        assert_eq!(
            d.target(),
            Controls {
                throttle: 1.0,
                brake: 0.0,
                steer: -0.3
            }
        );
        let c = run(&mut d, 1)[0];
        assert!((c.throttle - 0.01).abs() < 1e-12);
        assert!((c.steer + 0.005).abs() < 1e-12);
    }

    #[test]
    fn session_commands_pass_through_and_reset_returns_to_rest() {
        let mut d = InteractiveDriver::new(InteractiveParams::default());
        assert_eq!(
            d.apply(InputEvent::Action(Action::Pause)),
            Some(SessionCommand::Pause)
        );
        assert_eq!(
            d.apply(InputEvent::Action(Action::Reset)),
            Some(SessionCommand::Reset)
        );
        assert_eq!(
            d.apply(InputEvent::Action(Action::Quit)),
            Some(SessionCommand::Quit)
        );
        press(&mut d, Action::Accelerate, 5);
        run(&mut d, 10);
        d.reset();
        assert_eq!(d.target(), Controls::default());
        assert_eq!(d.output(), Controls::default());
    }
}
