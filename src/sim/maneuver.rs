//! The scripted steering maneuver of the source paper: accelerate from rest to a set speed, enter
//! steer to a set radius, hold it, exit and continue straight; report the achieved radius, the
//! steady speed and the straight and turning fuel rates, with the run's energy audit.

use drivers::{Driver, DriverTelemetry, ManeuverPlan, Phase, ScriptedManeuver, TuningRule};
use serde::Serialize;

use super::audit::EnergyAudit;
use super::plant::StepSignals;
use super::relay::{speed_loop_gains, RelayError, UltimateGain};
use super::run::{driver_steps, SimError, Simulation};
use super::state::idx;
use crate::units::{kph_to_mps, mps_to_kph};
use crate::validate::SpecError;
use crate::vehicle::hull::resistance::Grade;
use crate::vehicle::hull::surface::SurfaceKind;
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;

/// Script settings of the maneuver (not vehicle parameters).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ManeuverOptions {
    /// Integration step, s.
    pub dt_s: f64,
    /// Time at speed before steering, s.
    pub settle_s: f64,
    /// Time holding the turn, s.
    pub hold_s: f64,
    /// Straight running after the exit, s.
    pub straight_after_s: f64,
    /// Speed band for "at speed", km/h.
    pub speed_tolerance_kph: f64,
    /// Peak yoke rate of the logistic ramps, 1/s.
    pub steer_rate_per_s: f64,
    /// Time constant of the hold-phase radius trim, s.
    pub trim_time_constant_s: f64,
    /// Longest run before giving up, s.
    pub timeout_s: f64,
    /// Rule that turns the relay-measured ultimate gain and period into speed-loop gains.
    pub tuning_rule: TuningRule,
    /// Use this ultimate gain and period instead of measuring them (for step-size studies, where
    /// the relay's own sampling would otherwise change the gains with the step).
    pub speed_loop: Option<UltimateGain>,
}

impl Default for ManeuverOptions {
    /// Settle 10 s, hold 40 s (several seconds of transient, then a long steady window), 10 s
    /// straight after; 0.3 km/h speed band; a yoke ramp peaking at 0.2/s (full entry in a few
    /// seconds, a driver's pace); a 2 s radius trim; a 2 ms step.
    ///
    /// Step size, by the convergence study in `tests/sim_step_size.rs` (25 km/h, 50 m, the same
    /// speed-loop gains at every step, 40 s settling): between 4, 2 and 1 ms the turning fuel
    /// rate changes by 1e-4 % on the calibrated vehicle and the straight fuel rate by 2.5e-3 %
    /// and 1.1e-3 %, the radius by under a millimetre. On the estimate set, whose speed loop keeps
    /// a residual 4.7 s swing in the hold window, they were 0.07 % and 0.14 % turning, 0.03 % and
    /// 0.01 % straight, 4.3 cm and 2.1 cm; with the unfiltered speed-loop derivative of earlier
    /// versions the energy audit closed to 3.3e-4, 1.6e-4 and 7.8e-5; at 8 ms the speed loop
    /// no longer settles (the explicit integrator and the 50 ms stroke
    /// servos run out of margin). 2 ms keeps a factor of 2-4 to that limit.
    ///
    /// The speed-loop rule defaults to "no overshoot", not the paper's Pessen rule: measured on
    /// this plant, the Pessen and "some overshoot" gains put the speed loop into a slow limit
    /// cycle (throttle 0 to 1, speed +-1.5 km/h, period about 50 s) and the maneuver never
    /// settles. The relay finds the fast throttle-to-acceleration mode (fuel delay and boost
    /// lag), while the CVT makes the speed response non-minimum-phase (more throttle first
    /// raises the scheduled engine speed, and revving the engine up takes kinetic energy from the
    /// hull) and nearly integrating, so rules made for self-regulating plants give far too much
    /// integral action. `tests/sim_maneuver.rs` keeps that finding checked. It was made on the
    /// estimate set; the calibrated vehicle, with more drag, settles with Pessen gains too.
    fn default() -> Self {
        Self {
            dt_s: 2e-3,
            settle_s: 10.0,
            hold_s: 40.0,
            straight_after_s: 10.0,
            speed_tolerance_kph: 0.3,
            steer_rate_per_s: 0.2,
            trim_time_constant_s: 2.0,
            timeout_s: 400.0,
            tuning_rule: TuningRule::NoOvershoot,
            speed_loop: None,
        }
    }
}

/// Longest steer entry before the set radius counts as unreachable, s (a normal entry takes a
/// few seconds at the default yoke rate).
pub const ENTRY_TIMEOUT_S: f64 = 30.0;

/// What `tracksim maneuver` reports.
#[derive(Debug, Clone, Serialize)]
pub struct ManeuverReport {
    /// Set speed, km/h.
    pub speed_kph: f64,
    /// Set radius, m.
    pub radius_m: f64,
    /// Surface.
    pub surface: SurfaceKind,
    /// Radius of the circle fitted to the path over the second half of the hold, m.
    pub achieved_radius_m: f64,
    /// Mean speed over the second half of the hold, km/h.
    pub steady_speed_kph: f64,
    /// Mean fuel rate over the settle window before the entry, L/h.
    pub fuel_rate_straight_lph: f64,
    /// Mean fuel rate over the second half of the hold, L/h.
    pub fuel_rate_turn_lph: f64,
    /// Mean turning-resistance moment over the second half of the hold, N·m.
    pub turn_moment_nm: f64,
    /// Relay-measured ultimate gain and period of the speed loop.
    pub speed_loop: UltimateGain,
    /// Pessen integral-rule gains used.
    pub speed_gains: [f64; 3],
    /// Total simulated time, s.
    pub sim_time_s: f64,
    /// Energy audit of the whole run.
    pub audit: EnergyAudit,
    /// Steps on which a track force exceeded adhesion.
    pub adhesion_exceeded_steps: usize,
}

/// Why a maneuver could not be flown.
#[derive(Debug, thiserror::Error)]
pub enum ManeuverError {
    /// The simulation ended early.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The speed loop could not be measured.
    #[error(transparent)]
    Relay(#[from] RelayError),
    /// The vehicle file has no such surface.
    #[error(transparent)]
    Surface(#[from] SpecError),
    /// The set speed is not a positive number.
    #[error("the set speed must be a positive speed in km/h, found {speed_kph}")]
    SetSpeed {
        /// The set speed, km/h.
        speed_kph: f64,
    },
    /// The set radius is not a positive number.
    #[error("the set radius must be a positive radius in m, found {radius_m}")]
    SetRadius {
        /// The set radius, m.
        radius_m: f64,
    },
    /// The set radius is tighter than the vehicle turns at the set speed.
    #[error(
        "the set radius of {radius_m} m was not reached at {speed_kph} km/h: it is below what \
         the vehicle can turn at that speed"
    )]
    RadiusNotReached {
        /// The set radius, m.
        radius_m: f64,
        /// The set speed, km/h.
        speed_kph: f64,
    },
    /// The request is outside what the vehicle can do.
    #[error("{0}")]
    Infeasible(String),
}

/// Called for every step with the simulation, the step's signals and the driver's telemetry.
pub type StepHook<'a> = dyn FnMut(&Simulation<'_>, &StepSignals, &DriverTelemetry) + 'a;

/// Flies the maneuver at `speed_kph` to radius `radius_m` (left turn) on `surface`.
pub fn run_maneuver(
    vehicle: &Vehicle,
    speed_kph: f64,
    radius_m: f64,
    surface: SurfaceKind,
    opts: &ManeuverOptions,
    hook: &mut StepHook<'_>,
) -> Result<ManeuverReport, ManeuverError> {
    if !(speed_kph.is_finite() && speed_kph > 0.0) {
        return Err(ManeuverError::SetSpeed { speed_kph });
    }
    if !(radius_m.is_finite() && radius_m > 0.0) {
        return Err(ManeuverError::SetRadius { radius_m });
    }
    let surf = vehicle.surface(surface)?;
    let ground = Ground {
        grade: Grade::LEVEL,
        surface: surf,
    };
    let v_set = kph_to_mps(speed_kph);
    let ug = speed_loop_gains(vehicle, ground, speed_kph, opts.dt_s, opts.speed_loop)?;
    let gains = opts
        .tuning_rule
        .gains_with_periods(ug.ku, ug.tu_slowest, ug.tu);
    let plan = ManeuverPlan {
        speed_mps: v_set,
        radius_m,
        left: true,
        settle_s: opts.settle_s,
        speed_tolerance_mps: kph_to_mps(opts.speed_tolerance_kph),
        hold_s: opts.hold_s,
        straight_after_s: opts.straight_after_s,
        steer_rate_per_s: opts.steer_rate_per_s,
        speed_gains: gains,
        trim_time_constant_s: opts.trim_time_constant_s,
    };
    let mut driver = ScriptedManeuver::new(plan);
    let mut sim = Simulation::new(vehicle, opts.dt_s);
    let y0 = sim.state.y;
    let ke0 = sim.kinetic_energy_j();
    let mut fuel_at: Vec<(f64, f64)> = Vec::with_capacity((opts.timeout_s * 10.0) as usize + 8);
    let mut hold_path: Vec<(f64, f64)> = Vec::with_capacity((opts.hold_s * 10.0) as usize + 8);
    let mut enter_t: Option<f64> = None;
    let mut hold_t: Option<f64> = None;
    let mut window: Option<(f64, f64)> = None; // (t, fuel) at the start of the hold window
    let mut turn_fuel_kgps = f64::NAN;
    let mut hold_speed_sum = 0.0;
    let mut hold_moment_sum = 0.0;
    let mut hold_n = 0usize;
    let mut adhesion = 0usize;
    let mut tightest = f64::INFINITY;
    let sample_every = (0.1 / opts.dt_s).round().max(1.0) as usize;
    let driver_every = driver_steps(opts.dt_s);
    let mut controls = drivers::Controls::default();
    let mut k = 0usize;
    loop {
        if sim.state.t > opts.timeout_s {
            return Err(ManeuverError::Infeasible(format!(
                "the maneuver did not finish in {} s (phase {:?}): the speed or radius is not \
                 reachable",
                opts.timeout_s,
                driver.phase()
            )));
        }
        if k.is_multiple_of(driver_every) {
            let obs = sim.observation(None);
            controls = driver.act(&obs, driver_every as f64 * opts.dt_s);
        }
        sim.step(controls, ground)?;
        let sig = sim.signals();
        if sig.adhesion_exceeded {
            adhesion += 1;
        }
        hook(&sim, sig, &driver.telemetry());
        if k.is_multiple_of(sample_every) {
            fuel_at.push((sim.state.t, sim.state.y[idx::FUEL]));
        }
        match driver.phase() {
            Phase::Accelerate => {}
            Phase::Enter => {
                let t_enter = *enter_t.get_or_insert(driver.phase_start_s());
                if sig.turn.radius_m.is_finite() {
                    tightest = tightest.min(sig.turn.radius_m);
                }
                if sim.state.t - t_enter > ENTRY_TIMEOUT_S {
                    return Err(ManeuverError::Infeasible(format!(
                        "a {radius_m} m radius is not reachable at {speed_kph} km/h on {surface}: \
                         after {ENTRY_TIMEOUT_S} s of steering the tightest radius was {tightest:.1} m \
                         (yoke {:.2})",
                        controls.steer
                    )));
                }
            }
            Phase::Hold => {
                let t_hold = *hold_t.get_or_insert(driver.phase_start_s());
                if sim.state.t - t_hold >= 0.5 * opts.hold_s {
                    window.get_or_insert((sim.state.t, sim.state.y[idx::FUEL]));
                    hold_speed_sum += sig.speed_mps;
                    hold_moment_sum += sig.turn.moment_nm;
                    hold_n += 1;
                    if k.is_multiple_of(sample_every) {
                        hold_path.push((sim.state.y[idx::X], sim.state.y[idx::Y]));
                    }
                }
            }
            Phase::Exit | Phase::Straight => {
                if let (Some((t0, f0)), true) = (window, turn_fuel_kgps.is_nan()) {
                    turn_fuel_kgps = (sim.state.y[idx::FUEL] - f0) / (sim.state.t - t0);
                }
            }
            Phase::Done => break,
        }
        k += 1;
    }
    let enter_t = enter_t
        .ok_or_else(|| ManeuverError::Infeasible("the maneuver never started its turn".into()))?;
    if hold_n == 0 || turn_fuel_kgps.is_nan() {
        return Err(ManeuverError::RadiusNotReached {
            radius_m,
            speed_kph,
        });
    }
    // straight fuel: the settle window just before the entry
    let fuel_near = |t: f64| {
        fuel_at
            .iter()
            .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()))
            .copied()
            .unwrap_or((t, 0.0))
    };
    let (ta, fa) = fuel_near(enter_t - opts.settle_s);
    let (tb, fb) = fuel_near(enter_t);
    let straight_kgps = (fb - fa) / (tb - ta);
    let density = vehicle.engine.fuel_density_kg_per_l();
    let audit = EnergyAudit::between(&y0, &sim.state.y, ke0, sim.kinetic_energy_j());
    Ok(ManeuverReport {
        speed_kph,
        radius_m,
        surface,
        achieved_radius_m: fit_circle_radius(&hold_path).unwrap_or(f64::NAN),
        steady_speed_kph: mps_to_kph(hold_speed_sum / hold_n as f64),
        fuel_rate_straight_lph: straight_kgps * 3600.0 / density,
        fuel_rate_turn_lph: turn_fuel_kgps * 3600.0 / density,
        turn_moment_nm: hold_moment_sum / hold_n as f64,
        speed_loop: ug,
        speed_gains: [gains.kp, gains.ki, gains.kd],
        sim_time_s: sim.state.t,
        audit,
        adhesion_exceeded_steps: adhesion,
    })
}

/// Radius of the least-squares circle through `pts` (Kasa's algebraic fit:
/// `x^2 + y^2 + D x + E y + F = 0`, linear in `D, E, F`). `None` for fewer than three points or
/// collinear points.
pub fn fit_circle_radius(pts: &[(f64, f64)]) -> Option<f64> {
    if pts.len() < 3 {
        return None;
    }
    // Centre the data for conditioning.
    let n = pts.len() as f64;
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |a, p| (a.0 + p.0 / n, a.1 + p.1 / n));
    let mut m = nalgebra::Matrix3::<f64>::zeros();
    let mut b = nalgebra::Vector3::<f64>::zeros();
    for &(x, y) in pts {
        let (u, v) = (x - mx, y - my);
        let row = nalgebra::Vector3::new(u, v, 1.0);
        let rhs = -(u * u + v * v);
        m += row * row.transpose();
        b += row * rhs;
    }
    let sol = m.lu().solve(&b)?;
    let (d, e, f) = (sol[0], sol[1], sol[2]);
    let r2 = 0.25 * (d * d + e * e) - f;
    (r2 > 0.0).then(|| r2.sqrt())
}

#[cfg(test)]
mod tests {
    use super::fit_circle_radius;

    #[test]
    fn circle_fit_recovers_a_known_arc() {
        let pts: Vec<(f64, f64)> = (0..50)
            .map(|i| {
                let a = i as f64 * 0.03;
                (120.0 + 50.0 * a.cos(), -40.0 + 50.0 * a.sin())
            })
            .collect();
        assert!((fit_circle_radius(&pts).unwrap() - 50.0).abs() < 1e-9);
        assert!(fit_circle_radius(&pts[..2]).is_none());
    }
}
