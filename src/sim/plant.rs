//! One evaluation of the plant: from the state, the controls and the ground under the vehicle to
//! the state derivatives and every signal of the step.
//!
//! Order of evaluation (the synchronize half of Chrono's synchronize/advance split):
//! engine torque on its command schedule -> transmission controller (range, strokes, rates) ->
//! ratios `G`, `G'` -> hull speed and yaw rate from the sprockets (Merritt kinematics) ->
//! resistances and the Merritt moment -> simultaneous accelerations ([`DrivetrainParams::solve`])
//! with the transmission loss torque -> transmission torque solve and losses at the new sprocket
//! torques -> accelerations again with those losses (one fixed-point pass: the loss depends on
//! the torques it changes only weakly).

use std::cell::Cell;

use crate::units::G;
use crate::vehicle::drivetrain::{DrivetrainInput, DrivetrainParams, DrivetrainSolution};
use crate::vehicle::engine::LookupHints;
use crate::vehicle::hull::resistance::Resistance;
use crate::vehicle::hull::steering::{TurnInput, TurnResistance};
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;
use crate::vehicle::transmission::controller::StrokeLimit;
use crate::vehicle::transmission::ratio_control::{ControllerState, RatioController};
use crate::vehicle::transmission::OperatingPoint;
use drivers::Controls;

use super::state::{idx, PlantState, N_STATES};

/// Service brake and rolling resistance reverse sign over this much sprocket speed (rad/s) or
/// hull speed (m/s): a smooth stand-in for Coulomb friction at rest, so an explicit integrator
/// needs no event handling. 0.5 rad/s of sprocket is 0.14 m/s of track.
pub const REVERSAL_SMOOTHING: f64 = 0.5;

/// Above this argument `tanh` rounds to exactly 1 in double precision (`1 - tanh x < 2^-54` from
/// x = 19.06; libm computes it up to 22 all the same), so [`tanh_saturating`] skips the call.
const TANH_IS_ONE: f64 = 19.1;

/// `tanh(x)`, the same bits as `x.tanh()`, without the libm call where the result is +-1 (a
/// hull at more than 9.6 m/s has saturated its [`REVERSAL_SMOOTHING`]).
#[inline]
pub fn tanh_saturating(x: f64) -> f64 {
    tanh_saturated_beyond(x, TANH_IS_ONE)
}

/// `tanh(x)`, taken as +-1 beyond `+-cut` (without the libm call there).
#[inline]
fn tanh_saturated_beyond(x: f64, cut: f64) -> f64 {
    if x > cut {
        1.0
    } else if x < -cut {
        -1.0
    } else {
        x.tanh()
    }
}

/// Above this argument the reversal factor is taken as fully saturated: `1 - tanh x` is
/// `2 e^(-2x) / (1 + e^(-2x))`, below `1e-12` from `x = ln(2e12) / 2 = 14.2`, a hull speed of
/// 7.1 m/s at [`REVERSAL_SMOOTHING`] (25.6 km/h).
const REVERSAL_SATURATED: f64 = 14.2;

/// The direction factor of rolling resistance and the shifted centre's drag, `tanh(x)` for
/// `x = V / REVERSAL_SMOOTHING`, taken as +-1 where it is within `1e-12` of it
/// (`REVERSAL_SATURATED`): a factor that close to 1 changes no force beyond the rounding of
/// the forces it scales, and a lap at cruise no longer calls libm's `tanh` every step.
#[inline]
pub fn reversal_factor(x: f64) -> f64 {
    tanh_saturated_beyond(x, REVERSAL_SATURATED)
}

/// Every signal of one step (SI), for recording and audits.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StepSignals {
    /// Throttle, brake, yoke as applied.
    pub controls: Controls,
    /// Throttle after the fuelling response (dead time and boost lag).
    pub fuel_throttle: f64,
    /// Transmission range index.
    pub range: usize,
    /// HSU strokes.
    pub stroke: [f64; 2],
    /// Stroke rates, 1/s.
    pub stroke_rate: [f64; 2],
    /// Where the stroke allocation cut a request (recorded as [`StrokeLimit::code`]).
    pub stroke_limit: StrokeLimit,
    /// True when the range changed this step.
    pub shifted: bool,
    /// Scheduled engine speed, rad/s.
    pub engine_cmd_radps: f64,
    /// Engine speed, rad/s.
    pub engine_radps: f64,
    /// Gross, net, friction, fan+accessory and indicated engine torque, N·m.
    pub engine_gross_nm: f64,
    /// Net torque to the transmission, N·m.
    pub engine_net_nm: f64,
    /// Friction torque, N·m.
    pub engine_friction_nm: f64,
    /// Fan plus accessory torque, N·m.
    pub engine_aux_nm: f64,
    /// Indicated torque, N·m.
    pub engine_indicated_nm: f64,
    /// Fuel mass rate, kg/s.
    pub fuel_kgps: f64,
    /// Fuel power (mass rate x heating value), W.
    pub fuel_power_w: f64,
    /// Transmission operating point (ratios, pressures, losses).
    pub op: OperatingPoint,
    /// Sprocket speeds, rad/s.
    pub sprocket_radps: [f64; 2],
    /// Sprocket torques, N·m.
    pub sprocket_nm: [f64; 2],
    /// Track tractive forces, N.
    pub track_force_n: [f64; 2],
    /// Brake torques, N·m.
    pub brake_nm: [f64; 2],
    /// Adhesion exceeded on either track.
    pub adhesion_exceeded: bool,
    /// Adhesion margins (left, right), N.
    pub adhesion_margin_n: [f64; 2],
    /// Resistances: rolling, grade, aero, centrifugal (longitudinal, shifted centre), N.
    pub rolling_n: f64,
    /// Grade force, N.
    pub grade_n: f64,
    /// Aerodynamic drag, N.
    pub aero_n: f64,
    /// Longitudinal drag of the shifted centre of rotation, N.
    pub centrifugal_n: f64,
    /// The Merritt turn evaluation.
    pub turn: TurnResistance,
    /// Track slip power of the effective tread, W.
    pub slip_w: f64,
    /// Hull speed and yaw rate.
    pub speed_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Lateral (sideslip) velocity of the CG, m/s.
    pub lateral_mps: f64,
    /// Accelerations.
    pub solution: DrivetrainSolution,
}

/// What the plant needs each step besides the state.
pub struct Plant<'v> {
    /// The vehicle.
    pub vehicle: &'v Vehicle,
    /// Its transmission controller.
    pub controller: RatioController,
    /// The last pedal position and its scheduled engine speed (rad/s). The driver holds its
    /// controls for several steps (it acts every 10 ms), so the schedule table is looked up
    /// only when the pedal moves; the cached value is the table's own, so results are
    /// bit-identical. NaN at start: no pedal equals it.
    schedule_cache: Cell<[f64; 2]>,
    /// The same for the fuelling throttle and the schedule's indicated torque there (N·m): it
    /// settles to the pedal within a second of a pedal move and then stays put.
    fuelling_cache: Cell<[f64; 2]>,
    /// Where this run's engine-table lookups fell last (the engine speed and the fuelling
    /// throttle move little per step, so the tables' searches are skipped; same bits).
    engine_hints: LookupHints,
}

impl<'v> Plant<'v> {
    /// A plant for `vehicle`.
    pub fn new(vehicle: &'v Vehicle) -> Self {
        Self {
            vehicle,
            controller: RatioController::new(&vehicle.transmission.control, &vehicle.schedule),
            schedule_cache: Cell::new([f64::NAN; 2]),
            fuelling_cache: Cell::new([f64::NAN; 2]),
            engine_hints: LookupHints::default(),
        }
    }

    /// Evaluates the plant: `fuel_throttle` is the throttle after the fuelling response (it sets
    /// the engine torque; the pedal in `controls` sets the schedule the transmission holds).
    /// Updates the controller state `ctl` (sample and hold over `dt`),
    /// writes the state derivatives into `deriv` and returns the step's signals. `None` when the
    /// transmission has no solution at the commanded strokes (a modelling error).
    #[inline(always)] // so the AVX step (`Simulation::step`) compiles it for AVX
    #[allow(clippy::too_many_arguments)] // every argument is a distinct input of the step: state, controller, two throttles, ground, dt, output
    pub fn evaluate(
        &self,
        x: &PlantState,
        ctl: &mut ControllerState,
        controls: Controls,
        fuel_throttle: f64,
        ground: Ground,
        dt: f64,
        deriv: &mut [f64; N_STATES],
        signals: &mut StepSignals,
    ) -> Option<()> {
        let v = self.vehicle;
        let controls = controls.clamped();
        let w = x.y[idx::ENGINE];
        let [fuelling, ind_sched] = self.fuelling_cache.get();
        let ind_sched = if fuelling == fuel_throttle {
            ind_sched
        } else {
            let t = v
                .engine
                .scheduled_indicated_near(fuel_throttle, &self.engine_hints);
            self.fuelling_cache.set([fuel_throttle, t]);
            t
        };
        let eng = v.engine.torque_near(w, ind_sched, &self.engine_hints);
        let [pedal, w_sched] = self.schedule_cache.get();
        let w_sched = if pedal == controls.throttle {
            w_sched
        } else {
            let w = v.engine.scheduled_speed_radps(controls.throttle);
            self.schedule_cache.set([controls.throttle, w]);
            w
        };
        let w_cmd = self.controller.engine_target_radps(w_sched, controls.steer);
        let out = self
            .controller
            .update(&v.schedule, ctl, w, w_cmd, controls.steer, dt);
        let t = &v.transmission;
        let dp: &DrivetrainParams = &v.drivetrain;
        let r = dp.sprocket_radius_m;
        // Kinematics from the strokes (a first evaluation with zero torque gives the ratios).
        let q = t.ratios(out.range, out.e)?;
        let fd = t.final_drive_ratio;
        let ratio = [q.output[0] / fd, q.output[1] / fd];
        let ratio_rate = [
            (q.doutput_de[0][0] * out.e_rate[0] + q.doutput_de[0][1] * out.e_rate[1]) / fd,
            (q.doutput_de[1][0] * out.e_rate[0] + q.doutput_de[1][1] * out.e_rate[1]) / fd,
        ];
        let s = [ratio[0] * w, ratio[1] * w];
        let speed = 0.5 * r * (s[0] + s[1]);
        let yaw_rate = r * (s[1] - s[0]) / dp.effective_tread_m;
        // Resistances and the Merritt moment.
        let m = v.hull.mass_kg;
        let c_rr = v.resistance.c_rr_pct(speed, &ground.surface);
        let turn = v.steering.turn(&TurnInput {
            mass_kg: m,
            cos_grade: ground.grade.cos,
            mu: ground.surface.mu_lateral,
            c_rr_pct: c_rr,
            speed_mps: speed,
            yaw_rate_radps: yaw_rate,
        });
        let dir = reversal_factor(speed / REVERSAL_SMOOTHING);
        let rolling = v
            .resistance
            .rolling_force_n(m, speed, ground.grade, &ground.surface)
            * dir;
        let grade_n = Resistance::grade_force_n(m, ground.grade);
        let aero = v.resistance.aero_force_n(speed);
        let centrifugal = turn.longitudinal_drag_n * dir;
        let brake_max = controls.brake * v.hull.brake_torque_max_nm;
        // Off the brake (most steps) the two tanh calls would only be multiplied by zero.
        let brake = if brake_max == 0.0 {
            [0.0; 2]
        } else {
            [
                brake_max * tanh_saturating(s[0] / REVERSAL_SMOOTHING),
                brake_max * tanh_saturating(s[1] / REVERSAL_SMOOTHING),
            ]
        };
        let mut input = DrivetrainInput {
            engine_speed_radps: w,
            engine_torque_nm: eng.net_nm,
            loss_torque_nm: x.loss_torque_nm,
            ratio,
            ratio_rate,
            resistance_n: rolling + grade_n + aero + centrifugal,
            yaw_moment_nm: turn.yaw_moment_nm,
            brake_torque_nm: brake,
        };
        let first = dp.solve(&input);
        let op = t.evaluate_with(out.range, w, out.e, &q, first.sprocket_torque_nm)?;
        input.loss_torque_nm = op.input_torque_nm - op.ideal.input_nm;
        let sol = dp.solve(&input);
        // Derivatives.
        let lateral = -yaw_rate * turn.dy_m;
        let (sin_h, cos_h) = x.y[idx::HEADING].sin_cos();
        let fuel = v.engine.fuel_rate_kgps(w, &eng);
        let fuel_power = fuel * v.engine.lhv_j_per_kg();
        let [fl, fr] = sol.track_force_n;
        let slip = fl * r * s[0] + fr * r * s[1]
            - (fl + fr) * speed
            - (fr - fl) * 0.5 * dp.tread_m * yaw_rate;
        deriv[idx::ENGINE] = sol.engine_accel_radps2;
        deriv[idx::X] = speed * cos_h - lateral * sin_h;
        deriv[idx::Y] = speed * sin_h + lateral * cos_h;
        deriv[idx::HEADING] = yaw_rate;
        deriv[idx::DISTANCE] = speed;
        deriv[idx::FUEL] = fuel;
        deriv[idx::E_FUEL] = fuel_power;
        deriv[idx::E_INDICATED] = eng.indicated_nm * w;
        deriv[idx::E_FRICTION] = eng.friction_nm * w;
        deriv[idx::E_AUX] = (eng.fan_nm + eng.accessory_nm) * w;
        deriv[idx::E_TRANSMISSION] = input.loss_torque_nm * w;
        deriv[idx::E_ROLLING] = rolling * speed;
        deriv[idx::E_GRADE] = grade_n * speed;
        deriv[idx::E_AERO] = aero * speed;
        deriv[idx::E_CENTRIFUGAL] = centrifugal * speed;
        deriv[idx::E_STEER] = -turn.yaw_moment_nm * yaw_rate;
        deriv[idx::E_SLIP] = slip;
        deriv[idx::E_BRAKE] = brake[0] * s[0] + brake[1] * s[1];
        let adhesion = crate::vehicle::hull::steering::Steering::adhesion(
            &crate::vehicle::hull::steering::SprocketForces {
                left_n: fl,
                right_n: fr,
            },
            &turn,
            ground.surface.mu_adhesion,
        );
        // Written in place: the struct is ~700 bytes, and returning it by value cost two copies
        // per step.
        *signals = StepSignals {
            controls,
            fuel_throttle,
            range: out.range,
            stroke: out.e,
            stroke_rate: out.e_rate,
            stroke_limit: out.limit,
            shifted: out.shifted,
            engine_cmd_radps: w_cmd,
            engine_radps: w,
            engine_gross_nm: eng.gross_nm,
            engine_net_nm: eng.net_nm,
            engine_friction_nm: eng.friction_nm,
            engine_aux_nm: eng.fan_nm + eng.accessory_nm,
            engine_indicated_nm: eng.indicated_nm,
            fuel_kgps: fuel,
            fuel_power_w: fuel_power,
            op,
            sprocket_radps: s,
            sprocket_nm: sol.sprocket_torque_nm,
            track_force_n: sol.track_force_n,
            brake_nm: brake,
            adhesion_exceeded: adhesion.left_exceeded || adhesion.right_exceeded,
            adhesion_margin_n: [adhesion.margin_left_n, adhesion.margin_right_n],
            rolling_n: rolling,
            grade_n,
            aero_n: aero,
            centrifugal_n: centrifugal,
            turn,
            slip_w: slip,
            speed_mps: speed,
            yaw_rate_radps: yaw_rate,
            lateral_mps: lateral,
            solution: sol,
        };
        Some(())
    }

    /// Kinetic energy of the whole vehicle at engine speed `w` with sprocket ratios `ratio`:
    /// engine and transmission input, sprockets and tracks, hull translation and yaw, J.
    pub fn kinetic_energy_j(&self, w: f64, ratio: [f64; 2]) -> f64 {
        let dp = &self.vehicle.drivetrain;
        let s = [ratio[0] * w, ratio[1] * w];
        let r = dp.sprocket_radius_m;
        let v = 0.5 * r * (s[0] + s[1]);
        let om = r * (s[1] - s[0]) / dp.effective_tread_m;
        0.5 * dp.engine_inertia_kgm2 * w * w
            + 0.5 * dp.sprocket_inertia_kgm2 * (s[0] * s[0] + s[1] * s[1])
            + 0.5 * dp.mass_kg * v * v
            + 0.5 * dp.yaw_inertia_kgm2 * om * om
    }
}

/// Standard gravity re-exported for the runners' feasibility checks.
pub const GRAVITY: f64 = G;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_saturating_tanh_is_the_bits_of_tanh() {
        for k in 0..=60_000 {
            let x = k as f64 * 5e-4;
            for x in [x, -x] {
                assert_eq!(tanh_saturating(x).to_bits(), x.tanh().to_bits(), "{x}");
            }
        }
        assert_eq!(tanh_saturating(f64::NAN).is_nan(), f64::NAN.tanh().is_nan());
    }

    #[test]
    fn the_reversal_factor_is_tanh_within_1e_12_and_its_bits_below_the_cut() {
        for k in 0..=60_000 {
            let x = k as f64 * 5e-4;
            for x in [x, -x] {
                let f = reversal_factor(x);
                if x.abs() <= REVERSAL_SATURATED {
                    assert_eq!(f.to_bits(), x.tanh().to_bits(), "{x}");
                } else {
                    assert!((f - x.tanh()).abs() < 1e-12, "{x}");
                }
            }
        }
    }
}
