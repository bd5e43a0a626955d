//! The source paper's scripted maneuver (Model outputs section, [@paper-maneuver]): accelerate from rest to a set
//! speed, enter steer at a rate shaped by the first derivative of the logistic function until the
//! set radius is achieved, hold it while keeping the speed, exit, continue straight.
//!
//! - **Speed:** PID on speed error to throttle (output >= 0) and brake (output < 0), gains from
//!   the Pessen integral rule on a measured ultimate gain and period.
//! - **Entry:** the yoke moves along a logistic S from its start value toward the yoke the turn
//!   needs; that yoke is re-estimated continuously from the curvature the vehicle shows per unit
//!   yoke, so the S ends where the radius is reached; the entry terminates when the measured
//!   radius `|V / Omega|` reaches the set radius.
//! - **Hold:** the yoke is trimmed slowly on the curvature error (an integral action with a time
//!   constant of seconds, like a driver keeping a line), so speed control does not let the radius
//!   drift.
//! - **Exit:** a logistic ramp back to zero yoke at the same peak rate.

use crate::logistic::ramp_rate;
use crate::observation::{Controls, Observation};
use crate::pid::{Pid, PidGains};
use crate::{Driver, DriverTelemetry};

/// What to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManeuverPlan {
    /// Set speed, m/s.
    pub speed_mps: f64,
    /// Set turn radius, m (> 0).
    pub radius_m: f64,
    /// Turn left (counter-clockwise) when true.
    pub left: bool,
    /// How long the speed must stay within `speed_tolerance_mps` before the entry starts, s.
    pub settle_s: f64,
    /// Speed band for "at speed", m/s.
    pub speed_tolerance_mps: f64,
    /// How long the turn is held, s.
    pub hold_s: f64,
    /// How long to drive straight after the exit, s.
    pub straight_after_s: f64,
    /// Peak yoke rate of the logistic entry and exit ramps, 1/s.
    pub steer_rate_per_s: f64,
    /// Speed-loop gains (throttle per m/s of error).
    pub speed_gains: PidGains,
    /// Time constant of the hold-phase curvature trim, s.
    pub trim_time_constant_s: f64,
}

/// The maneuver's phases, in order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Accelerating to and settling at the set speed.
    Accelerate,
    /// Logistic steer entry until the radius is reached.
    Enter,
    /// Holding the radius.
    Hold,
    /// Logistic steer exit.
    Exit,
    /// Straight running after the exit.
    Straight,
    /// Finished.
    Done,
}

/// The yoke fraction the logistic entry starts from (S = 2 %): the logistic never leaves zero
/// on its own, so the ramp starts a little way up its foot.
const ENTRY_START_FRACTION: f64 = 0.02;
/// Below this yaw-rate response per unit yoke the curvature gain is not yet measurable and the
/// entry uses its peak rate.
const MIN_CURVATURE_GAIN: f64 = 1e-6;

/// The scripted-maneuver driver.
#[derive(Debug, Clone)]
pub struct ScriptedManeuver {
    plan: ManeuverPlan,
    pid: Pid,
    phase: Phase,
    phase_start_s: f64,
    settled_since_s: Option<f64>,
    yoke: f64,
    exit_from: f64,
    telemetry: DriverTelemetry,
}

impl ScriptedManeuver {
    /// A driver that will fly `plan`.
    pub fn new(plan: ManeuverPlan) -> Self {
        Self {
            plan,
            pid: Pid::new(plan.speed_gains, -1.0, 1.0),
            phase: Phase::Accelerate,
            phase_start_s: 0.0,
            settled_since_s: None,
            yoke: 0.0,
            exit_from: 0.0,
            telemetry: DriverTelemetry::default(),
        }
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Time the current phase started, s.
    pub fn phase_start_s(&self) -> f64 {
        self.phase_start_s
    }

    fn enter(&mut self, p: Phase, t: f64) {
        self.phase = p;
        self.phase_start_s = t;
    }

    fn target_curvature(&self) -> f64 {
        let k = 1.0 / self.plan.radius_m;
        if self.plan.left {
            k
        } else {
            -k
        }
    }
}

impl Driver for ScriptedManeuver {
    fn name(&self) -> &str {
        "scripted-maneuver"
    }

    fn reset(&mut self) {
        *self = Self::new(self.plan);
    }

    fn act(&mut self, obs: &Observation<'_>, dt: f64) -> Controls {
        let t = obs.time_s;
        let p = self.plan;
        let v = obs.speed_mps;
        let u = self.pid.update(p.speed_mps, v, dt);
        let kappa = if v.abs() > p.speed_tolerance_mps {
            obs.yaw_rate_rps / v
        } else {
            0.0
        };
        let k_target = self.target_curvature();
        let dir = k_target.signum();
        match self.phase {
            Phase::Accelerate => {
                if (v - p.speed_mps).abs() <= p.speed_tolerance_mps {
                    let since = *self.settled_since_s.get_or_insert(t);
                    if t - since >= p.settle_s {
                        self.enter(Phase::Enter, t);
                        self.yoke = 0.0;
                    }
                } else {
                    self.settled_since_s = None;
                }
            }
            Phase::Enter => {
                // Estimated yoke for the target curvature from the curvature per yoke seen now.
                let gain = if self.yoke.abs() > 0.0 {
                    kappa / self.yoke
                } else {
                    0.0
                };
                let needed = if gain.abs() > MIN_CURVATURE_GAIN {
                    (k_target / gain).clamp(-1.0, 1.0)
                } else {
                    dir
                };
                let s =
                    (self.yoke / needed).clamp(ENTRY_START_FRACTION, 1.0 - ENTRY_START_FRACTION);
                let rate = ramp_rate(needed, p.steer_rate_per_s, s);
                self.yoke = (self.yoke + rate * dt).clamp(-1.0, 1.0);
                if kappa * dir >= k_target * dir {
                    self.enter(Phase::Hold, t);
                }
            }
            Phase::Hold => {
                let gain = if self.yoke.abs() > 0.0 {
                    kappa / self.yoke
                } else {
                    0.0
                };
                if gain.abs() > MIN_CURVATURE_GAIN {
                    let dy = (k_target - kappa) / gain;
                    self.yoke = (self.yoke + dy * dt / p.trim_time_constant_s).clamp(-1.0, 1.0);
                }
                if t - self.phase_start_s >= p.hold_s {
                    self.exit_from = self.yoke;
                    self.enter(Phase::Exit, t);
                }
            }
            Phase::Exit => {
                let du = -self.exit_from;
                let s = (1.0 - self.yoke / self.exit_from)
                    .clamp(ENTRY_START_FRACTION, 1.0 - ENTRY_START_FRACTION);
                let rate = ramp_rate(du, p.steer_rate_per_s, s);
                let next = self.yoke + rate * dt;
                if next * self.exit_from <= 0.0 || self.yoke.abs() < 1e-3 {
                    self.yoke = 0.0;
                    self.enter(Phase::Straight, t);
                } else {
                    self.yoke = next;
                }
            }
            Phase::Straight => {
                if t - self.phase_start_s >= p.straight_after_s {
                    self.enter(Phase::Done, t);
                }
            }
            Phase::Done => {}
        }
        self.telemetry.target_speed_mps = p.speed_mps;
        Controls::from_longitudinal(u, self.yoke)
    }

    fn telemetry(&self) -> DriverTelemetry {
        self.telemetry
    }
}
