//! The simulation: plant state, controller state and integrator history stepped together.
//!
//! One step: the driver's controls and the ground under the vehicle go in; the plant is evaluated
//! (controller updated, accelerations solved), the state is advanced by Adams-Bashforth, and the
//! step is checked. A run that goes numerically wrong, stalls the engine or asks for something
//! the transmission cannot do ends with a [`SimError`] that says when, where and why; what was
//! recorded up to then stays recorded.

use drivers::{Controls, Observation, PathPreview, Pose};
use thiserror::Error;

use super::integrator::AdamsBashforth3;
use super::plant::{Plant, StepSignals};
use super::state::{idx, PlantState, N_STATES};
use crate::vehicle::engine::fuel_response::FuelResponse;
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;
use crate::vehicle::transmission::ratio_control::ControllerState;

/// Why a run ended early.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SimError {
    /// The engine fell below its stall speed.
    #[error("engine stalled at t = {t_s:.3} s (x = {x_m:.1} m, y = {y_m:.1} m): {rpm:.0} rpm is below the stall speed; the load exceeded what the engine could pull at that ratio")]
    Stall {
        /// Time, s.
        t_s: f64,
        /// East, m.
        x_m: f64,
        /// North, m.
        y_m: f64,
        /// Engine speed, rpm.
        rpm: f64,
    },
    /// A state or derivative became NaN or infinite.
    #[error("numerical blow-up at t = {t_s:.3} s: state `{what}` is not finite (step size too large for the dynamics?)")]
    NonFinite {
        /// Time, s.
        t_s: f64,
        /// Which state.
        what: &'static str,
    },
    /// The transmission has no solution at the commanded strokes.
    #[error("transmission has no solution at t = {t_s:.3} s (range {range}, strokes {stroke:?})")]
    Transmission {
        /// Time, s.
        t_s: f64,
        /// Range index.
        range: usize,
        /// Strokes.
        stroke: [f64; 2],
    },
}

/// The driver acts every 10 ms (100 Hz) whatever the integration step, holding its controls in
/// between, so the driver's own discretisation does not change with the step size (a human's
/// corrections are slower still; the relay tuning runs at the same rate).
pub const DRIVER_PERIOD_S: f64 = 0.01;

/// Integration steps per driver update at step `dt_s` (the driver period rounded to whole steps).
pub fn driver_steps(dt_s: f64) -> usize {
    (DRIVER_PERIOD_S / dt_s).round().max(1.0) as usize
}

/// Names of the state vector entries, for diagnoses.
const STATE_NAMES: [&str; N_STATES] = [
    "engine speed",
    "x",
    "y",
    "heading",
    "distance",
    "fuel",
    "fuel energy",
    "indicated work",
    "friction work",
    "aux work",
    "transmission loss",
    "rolling work",
    "grade work",
    "aero work",
    "centrifugal work",
    "steering work",
    "slip work",
    "brake work",
];

/// The hull motion of the last step (zero before the first).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Motion {
    speed_mps: f64,
    yaw_rate_radps: f64,
    accel_mps2: f64,
}

/// A running simulation of one vehicle.
pub struct Simulation<'v> {
    /// The plant.
    pub plant: Plant<'v>,
    /// The integrated state.
    pub state: PlantState,
    /// The transmission controller's state.
    pub controller: ControllerState,
    ab: AdamsBashforth3<N_STATES>,
    /// Step size, s.
    pub dt_s: f64,
    /// What the driver observes of the last step: speed, yaw rate, acceleration (the whole
    /// [`StepSignals`], ~700 bytes, is returned to the caller instead of being copied here too).
    motion: Motion,
    deriv: [f64; N_STATES],
    fuel_response: FuelResponse,
    /// Every signal of the last step (all zero before the first), written in place each step.
    signals: StepSignals,
    /// The CPU has AVX: the step runs as code compiled for it ([`Simulation::step`]).
    avx: bool,
}

impl<'v> Simulation<'v> {
    /// A vehicle at rest at the origin heading east, engine idling, range 1, zero stroke.
    pub fn new(vehicle: &'v Vehicle, dt_s: f64) -> Self {
        Self {
            plant: Plant::new(vehicle),
            state: PlantState::at_rest(vehicle.engine.idle_speed_radps()),
            controller: ControllerState::at_rest(),
            ab: AdamsBashforth3::new(),
            dt_s,
            motion: Motion::default(),
            deriv: [0.0; N_STATES],
            fuel_response: FuelResponse::new(&vehicle.engine_response, dt_s),
            signals: StepSignals::default(),
            avx: crate::cpu::has_avx(),
        }
    }

    /// Places the vehicle at `pose` (heading along the path's start, say).
    pub fn set_pose(&mut self, pose: Pose) {
        self.state.y[idx::X] = pose.x_m;
        self.state.y[idx::Y] = pose.y_m;
        self.state.y[idx::HEADING] = pose.heading_rad;
    }

    /// The vehicle as the driver sees it now.
    pub fn observation<'a>(&self, path: Option<&'a dyn PathPreview>) -> Observation<'a> {
        let m = self.motion;
        Observation {
            time_s: self.state.t,
            pose: self.pose(),
            speed_mps: m.speed_mps,
            yaw_rate_rps: m.yaw_rate_radps,
            accel_mps2: m.accel_mps2,
            path,
        }
    }

    /// Current pose.
    pub fn pose(&self) -> Pose {
        Pose {
            x_m: self.state.y[idx::X],
            y_m: self.state.y[idx::Y],
            heading_rad: self.state.y[idx::HEADING],
        }
    }

    /// Every signal of the last step (all zero before the first).
    pub fn signals(&self) -> &StepSignals {
        &self.signals
    }

    /// Advances one step with `controls` on `ground` and returns its signals (also kept as
    /// [`Simulation::signals`]). Allocation-free and copy-free.
    ///
    /// On a CPU with AVX the same code runs compiled for AVX (checked once, in
    /// [`Simulation::new`]): the plant's row-by-row loops (transmission losses, the integrator)
    /// then take four values per instruction instead of two. AVX without FMA rounds every
    /// operation as SSE2 does, so the results are the same bits either way.
    #[inline]
    pub fn step(&mut self, controls: Controls, ground: Ground) -> Result<&StepSignals, SimError> {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `self.avx` is true only when the CPU reported AVX (`cpu::has_avx`).
            return unsafe { self.step_avx(controls, ground) };
        }
        self.step_portable(controls, ground)
    }

    /// [`Simulation::step`] compiled for AVX; the caller checks that the CPU has it.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn step_avx(&mut self, controls: Controls, ground: Ground) -> Result<&StepSignals, SimError> {
        self.step_portable(controls, ground)
    }

    /// The step itself, inlined into both [`Simulation::step`] variants.
    #[inline(always)]
    fn step_portable(
        &mut self,
        controls: Controls,
        ground: Ground,
    ) -> Result<&StepSignals, SimError> {
        let t = self.state.t;
        self.plant
            .evaluate(
                &self.state,
                &mut self.controller,
                controls,
                self.fuel_response.update(controls.clamped().throttle),
                ground,
                self.dt_s,
                &mut self.deriv,
                &mut self.signals,
            )
            .ok_or(SimError::Transmission {
                t_s: t,
                range: 0,
                stroke: [
                    self.controller.e_avg - self.controller.d,
                    self.controller.e_avg + self.controller.d,
                ],
            })?;
        // One pass without early exit over all derivatives (it compiles to a few vector
        // compares); the first bad one is looked for only when there is one.
        if !self.deriv.iter().fold(true, |ok, d| ok & d.is_finite()) {
            let i = self.deriv.iter().position(|d| !d.is_finite()).unwrap_or(0);
            return Err(SimError::NonFinite {
                t_s: t,
                what: STATE_NAMES[i],
            });
        }
        self.ab.step(&mut self.state.y, &self.deriv, self.dt_s);
        self.state.t += self.dt_s;
        let sig = &self.signals;
        self.state.loss_torque_nm = sig.op.input_torque_nm - sig.op.ideal.input_nm;
        let w = self.state.y[idx::ENGINE];
        if !w.is_finite() {
            return Err(SimError::NonFinite {
                t_s: self.state.t,
                what: STATE_NAMES[idx::ENGINE],
            });
        }
        if w < self.plant.vehicle.engine.stall_speed_radps() {
            return Err(SimError::Stall {
                t_s: self.state.t,
                x_m: self.state.y[idx::X],
                y_m: self.state.y[idx::Y],
                rpm: crate::units::radps_to_rpm(w),
            });
        }
        self.motion = Motion {
            speed_mps: sig.speed_mps,
            yaw_rate_radps: sig.yaw_rate_radps,
            accel_mps2: sig.solution.accel_mps2,
        };
        Ok(&self.signals)
    }

    /// Kinetic energy now (engine, sprockets, hull), J.
    pub fn kinetic_energy_j(&self) -> f64 {
        let v = self.plant.vehicle;
        let c = &self.controller;
        let range = v.schedule.ratio(c.slot).range;
        let ratio = v
            .transmission
            .sprocket_ratio(range, [c.e_avg - c.d, c.e_avg + c.d])
            .unwrap_or([0.0, 0.0]);
        self.plant
            .kinetic_energy_j(self.state.y[idx::ENGINE], ratio)
    }
}
