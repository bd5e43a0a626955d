//! Dynamic laps: the PID path follower drives the fully dynamic model around a course.

use std::sync::Arc;

use drivers::{Driver, DriverTelemetry, PathFollower, PathPreview, PidGains, Pose, ProjectedPath};
use serde::Serialize;

use super::audit::EnergyAudit;
use super::files::driver_file::DriverFile;
use super::lap_splits::{LapSplit, LapSplits};
use super::maneuver::StepHook;
use super::pace::RealtimePacer;
use super::pedals::PedalCrossings;
use super::relay::{robust_speed_loop_gains, RelayError, UltimateGain, RELAY_STEP_S};
use super::run::{driver_steps, SimError, Simulation};
use super::state::idx;
use crate::course::Course;
use crate::units::{kph_to_mps, mps_to_kph};
use crate::validate::SpecError;
use crate::vehicle::hull::resistance::Grade;
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;

/// Why a lap could not be driven.
#[derive(Debug, thiserror::Error)]
pub enum LapError {
    /// The simulation ended early.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The speed loop could not be measured.
    #[error(transparent)]
    Relay(#[from] RelayError),
    /// The vehicle file's default surface is missing.
    #[error(transparent)]
    Surface(#[from] SpecError),
    /// The target speed is not a positive number.
    #[error("the target speed must be a positive speed in km/h, found {target_kph}")]
    TargetSpeed {
        /// The target speed, km/h.
        target_kph: f64,
    },
    /// The run-in ended before the start line (a closed course) or the start (an open one).
    #[error("the vehicle never reached the start line ({driven_m:.0} m driven in {time_s:.0} s)")]
    NoStart {
        /// Distance driven, m.
        driven_m: f64,
        /// Time driven, s.
        time_s: f64,
    },
}

/// Default integration step of a lap, s: two steps per driver update ([`super::run::DRIVER_PERIOD_S`]).
/// The step-size study (`tests/sim_lap_step_size.rs`; `compare --json` at 1, 2, 2.5, 5 and 10 ms)
/// moves each Munson lap's fuel from the 2 ms step by at most 0.12 % (50 km/h; 0.02 % up to
/// 40 km/h) and its cross-track RMS and maximum by at most 0.8 % and 1.2 %; 2 ms against 1 ms
/// moves them by 0.07 %, 0.1 % and 0.3 %. At 10 ms (one step per driver update) the 45 and
/// 50 km/h laps burn 7 % more fuel, so 5 ms is the longest step that keeps the laps. The
/// integrator is the source paper's three-step Adams-Bashforth at any step
/// (`tracksim lap --step-ms`).
pub const LAP_STEP_S: f64 = 5e-3;

/// Lap settings.
#[derive(Debug, Clone, PartialEq)]
pub struct LapOptions {
    /// Integration step, s.
    pub dt_s: f64,
    /// Laps to measure (closed courses).
    pub laps: usize,
    /// Run-in before the start line on a closed course, m: the measured lap is flying.
    pub run_in_m: f64,
    /// The driver file: lateral and speed-planning parameters, the speed-loop rule and gain
    /// schedule (shared, so cloning options for parallel laps is cheap).
    pub driver: Arc<DriverFile>,
    /// Use this ultimate gain and period instead of the driver file's schedule (or, outside the
    /// schedule, a relay measurement).
    pub speed_loop: Option<UltimateGain>,
    /// Pace the run to the wall clock (sleeping at the driver rate), for watching it live.
    /// Results are the same bits either way; only the wall time changes.
    pub realtime: bool,
}

impl Default for LapOptions {
    /// [`LAP_STEP_S`] step, one lap, 300 m run-in (enough to reach 50 km/h at
    /// full throttle), the embedded driver file `drivers/pid-follower.toml`.
    fn default() -> Self {
        Self {
            dt_s: LAP_STEP_S,
            laps: 1,
            run_in_m: 300.0,
            driver: Arc::new(DriverFile::embedded().clone()),
            speed_loop: None,
            realtime: false,
        }
    }
}

impl LapOptions {
    /// A standing start with `driver`: from rest on the start line, one lap, no run-in (how
    /// `tracksim compare` and the dynamic ensemble drive, as the quasi-dynamic lap starts).
    pub fn standing_start(driver: Arc<DriverFile>) -> Self {
        Self {
            run_in_m: 0.0,
            driver,
            ..Self::default()
        }
    }

    /// The speed loop's ultimate gain and period at `target_kph`: [`LapOptions::speed_loop`] if
    /// given, else the driver file's schedule interpolated at the target, else (outside the
    /// schedule) relay measurements on level ground and mild climbs
    /// ([`robust_speed_loop_gains`]); `level` gives the surface.
    pub fn speed_loop_at(
        &self,
        vehicle: &Vehicle,
        level: Ground,
        target_kph: f64,
    ) -> Result<SpeedLoopReport, LapError> {
        let (given, source) = match self.speed_loop {
            Some(ug) => (Some(ug), SpeedLoopSource::Given),
            None => match self.driver.ultimate_gain_at(target_kph) {
                Some(ug) => (Some(ug), SpeedLoopSource::Schedule),
                None => (None, SpeedLoopSource::Relay),
            },
        };
        let ug = match given {
            Some(ug) => ug,
            None => robust_speed_loop_gains(vehicle, level.surface, target_kph, RELAY_STEP_S)?,
        };
        let g = self.driver.speed_gains(ug);
        Ok(SpeedLoopReport {
            source,
            rule: self.driver.rule.name(),
            ku: ug.ku,
            tu_s: ug.tu,
            tu_slowest_s: ug.tu_slowest,
            bias_throttle: ug.bias_throttle,
            kp: g.kp,
            ki: g.ki,
            kd: g.kd,
        })
    }
}

/// Where a lap's speed-loop ultimate gain and period came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SpeedLoopSource {
    /// [`LapOptions::speed_loop`].
    Given,
    /// The driver file's schedule, interpolated at the target speed.
    Schedule,
    /// A relay test run before the lap (the target is outside the schedule).
    Relay,
}

/// The speed loop a lap used: ultimate gain and period, their source and the PID gains.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SpeedLoopReport {
    /// Where `ku` and `tu_s` came from.
    pub source: SpeedLoopSource,
    /// Tuning rule name.
    pub rule: &'static str,
    /// Ultimate gain, throttle per m/s.
    pub ku: f64,
    /// Ultimate period of the least-Ku relay test, s (sets the derivative time).
    pub tu_s: f64,
    /// Longest ultimate period of the relay tests, s (sets the integral time).
    pub tu_slowest_s: f64,
    /// Bias throttle of the relay test.
    pub bias_throttle: f64,
    /// Proportional gain, throttle per m/s.
    pub kp: f64,
    /// Integral gain, throttle per m.
    pub ki: f64,
    /// Derivative gain, throttle per m/s².
    pub kd: f64,
}

impl SpeedLoopReport {
    /// The PID gains.
    pub fn gains(&self) -> PidGains {
        PidGains {
            kp: self.kp,
            ki: self.ki,
            kd: self.kd,
        }
    }
}

/// What `tracksim lap --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct LapReport {
    /// Course name.
    pub course: String,
    /// The driver's name (`pid-path-follower`, `replay`, `interactive`).
    pub driver: String,
    /// Target speed, km/h (null for a driver without one: replay, interactive).
    pub target_kph: f64,
    /// Whether the measured distance was completed.
    pub completed: bool,
    /// Measured distance along the course, m.
    pub distance_m: f64,
    /// Time for the measured distance, s (per lap on a loop: total / laps).
    pub lap_time_s: f64,
    /// Average speed over the measured distance, km/h.
    pub avg_speed_kph: f64,
    /// Fuel over the measured distance, L.
    pub fuel_l: f64,
    /// Fuel economy, L/100 km.
    pub fuel_l_per_100km: f64,
    /// RMS cross-track error over the measured distance, m.
    pub cross_track_rms_m: f64,
    /// Largest cross-track error over the measured distance, m.
    pub cross_track_max_m: f64,
    /// Crossings between throttle and brake over the measured distance (`sim::pedals`): a few
    /// per lap are driving; hundreds are a chattering speed loop.
    pub pedal_crossings: usize,
    /// Simulated time of the whole run including the run-in, s.
    pub sim_time_s: f64,
    /// Wall-clock time, s (filled in by the caller).
    pub wall_time_s: f64,
    /// Energy audit of the measured part.
    pub audit: EnergyAudit,
    /// Hull pose at the end of the run (east m, north m, heading rad).
    pub end_pose: EndPose,
    /// The speed loop's gains and where they came from (null for a driver without one).
    pub speed_loop: Option<SpeedLoopReport>,
    /// Each completed measured lap (one for an open course), so drift from lap to lap shows.
    pub laps: Vec<LapSplit>,
}

/// Hull pose at the end of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndPose {
    /// East, m.
    pub x_m: f64,
    /// North, m.
    pub y_m: f64,
    /// Heading, rad, counter-clockwise from east (not wrapped: turns add up).
    pub heading_rad: f64,
}

/// Where a lap starts, what it measures and when it gives up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LapPlan {
    /// Station the vehicle starts at, at rest, m.
    pub start_station_m: f64,
    /// Progress along the course at which measuring starts, m.
    pub measure_from_m: f64,
    /// Measured distance, m; the run ends when it is covered.
    pub measure_len_m: f64,
    /// The run ends at this simulated time if it has not covered the distance, s.
    pub timeout_s: f64,
}

impl LapPlan {
    /// From rest on the start line, measured from there, `laps` laps (1 on an open course), no
    /// time limit: how a person drives a course and how a replayed run starts.
    pub fn from_start(course: &Course, laps: usize) -> Self {
        let laps = if course.is_closed() { laps.max(1) } else { 1 };
        Self {
            start_station_m: 0.0,
            measure_from_m: 0.0,
            measure_len_m: laps as f64 * course.length_m(),
            timeout_s: f64::INFINITY,
        }
    }
}

/// What a caller sees at each driver update, before the driver acts.
pub struct LapUpdate<'a, 'v> {
    /// The simulation.
    pub sim: &'a Simulation<'v>,
    /// Progress along the course since the start, m (negative when reversing behind it).
    pub progress_m: f64,
    /// The plan being run.
    pub plan: &'a LapPlan,
    /// The pose projected onto the course.
    pub projection: &'a drivers::Projection,
}

/// Whether a run goes on after a driver update.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LapFlow {
    /// Keep driving.
    Continue,
    /// End the run here (before the driver acts): the report covers the run so far.
    Stop,
}

/// Drives `course` at `target_kph` with the PID path follower.
pub fn run_lap(
    vehicle: &Vehicle,
    course: &Course,
    target_kph: f64,
    opts: &LapOptions,
    hook: &mut StepHook<'_>,
) -> Result<LapReport, LapError> {
    if !(target_kph.is_finite() && target_kph > 0.0) {
        return Err(LapError::TargetSpeed { target_kph });
    }
    let surface = vehicle.surface(vehicle.default_surface)?;
    let level = Ground {
        grade: Grade::LEVEL,
        surface,
    };
    let v_set = kph_to_mps(target_kph);
    let speed_loop = opts.speed_loop_at(vehicle, level, target_kph)?;
    let mut driver = PathFollower::new(opts.driver.follower_params(v_set, speed_loop.gains()));
    let length = course.length_m();
    let plan = if course.is_closed() {
        let run_in = opts.run_in_m.min(length);
        LapPlan {
            start_station_m: length - run_in,
            measure_from_m: run_in,
            measure_len_m: opts.laps as f64 * length,
            // A generous time limit: the measured distance at a quarter of the target speed.
            timeout_s: (run_in + opts.laps as f64 * length) / (0.25 * v_set) + 120.0,
        }
    } else {
        LapPlan {
            start_station_m: 0.0,
            measure_from_m: 0.0,
            measure_len_m: length,
            timeout_s: length / (0.25 * v_set) + 120.0,
        }
    };
    let mut rep = run_lap_with(
        vehicle,
        course,
        &mut driver,
        &plan,
        opts,
        hook,
        &mut |_, _| LapFlow::Continue,
    )?;
    rep.target_kph = target_kph;
    rep.speed_loop = Some(speed_loop);
    Ok(rep)
}

/// Drives `course` with `driver` along `plan`: the runner behind [`run_lap`], for any driver
/// (replay, interactive). `on_update` is called at every driver update before the driver acts,
/// with the driver (to feed it input, say), and may end the run. The report's target speed is
/// NaN and its speed loop `None`.
pub fn run_lap_with<D: Driver + ?Sized>(
    vehicle: &Vehicle,
    course: &Course,
    driver: &mut D,
    plan: &LapPlan,
    opts: &LapOptions,
    hook: &mut StepHook<'_>,
    on_update: &mut dyn FnMut(&LapUpdate<'_, '_>, &mut D) -> LapFlow,
) -> Result<LapReport, LapError> {
    let surface = vehicle.surface(vehicle.default_surface)?;
    let level = Ground {
        grade: Grade::LEVEL,
        surface,
    };
    let length = course.length_m();
    let closed = course.is_closed();
    let (start, measure_from, measure_len) = (
        plan.start_station_m,
        plan.measure_from_m,
        plan.measure_len_m,
    );
    let p0 = course.point_at(start);
    let mut sim = Simulation::new(vehicle, opts.dt_s);
    sim.set_pose(Pose {
        x_m: p0.x_m,
        y_m: p0.y_m,
        heading_rad: p0.heading_rad,
    });
    let driver_every = driver_steps(opts.dt_s);
    let mut controls = drivers::Controls::default();
    let mut hint = Some(start);
    let mut station = start;
    let mut progress = 0.0;
    let mut measuring: Option<(f64, [f64; super::state::N_STATES], f64)> = None;
    let (mut ct_sq, mut ct_max, mut ct_n) = (0.0, 0.0_f64, 0usize);
    let mut pedals = PedalCrossings::default();
    let density = vehicle.engine.fuel_density_kg_per_l();
    let lap_m = if closed { length } else { measure_len };
    let n_laps = if closed {
        (measure_len / length).round().max(1.0) as usize
    } else {
        1
    };
    let mut splits = LapSplits::new(measure_from, lap_m, n_laps, density);
    let timeout = plan.timeout_s;
    let mut k = 0usize;
    let mut ground = level;
    let mut tel = DriverTelemetry::default();
    let pacer = opts.realtime.then(|| RealtimePacer::new(sim.state.t));
    loop {
        if sim.state.t > timeout {
            break;
        }
        if !k.is_multiple_of(driver_every) {
            // Between driver updates only the plant advances; the runner's bookkeeping (station,
            // grade, cross-track statistics) runs at the driver rate too.
            sim.step(controls, ground)?;
            hook(&sim, sim.signals(), &tel);
            k += 1;
            continue;
        }
        if let Some(p) = &pacer {
            p.pace(sim.state.t);
        }
        let pose = sim.pose();
        let proj = course.project(pose.x_m, pose.y_m, pose.heading_rad, hint);
        hint = Some(proj.station_m);
        let mut ds = proj.station_m - station;
        if closed {
            if ds > 0.5 * length {
                ds -= length;
            } else if ds < -0.5 * length {
                ds += length;
            }
        }
        station = proj.station_m;
        progress += ds;
        splits.update(
            progress,
            sim.state.t,
            sim.state.y[idx::FUEL],
            proj.lateral_m,
        );
        if measuring.is_none() && progress >= measure_from {
            measuring = Some((sim.state.t, sim.state.y, sim.kinetic_energy_j()));
        }
        if measuring.is_some() {
            ct_sq += proj.lateral_m * proj.lateral_m;
            ct_max = ct_max.max(proj.lateral_m.abs());
            ct_n += 1;
            if progress >= measure_from + measure_len {
                break;
            }
        }
        let update = LapUpdate {
            sim: &sim,
            progress_m: progress,
            plan,
            projection: &proj,
        };
        if on_update(&update, driver) == LapFlow::Stop {
            break;
        }
        ground = Ground {
            grade: Grade::from_fraction(proj.point.grade),
            surface,
        };
        // The driver's own projection of this pose is the one just made (no second search).
        let preview = ProjectedPath::new(course, pose.x_m, pose.y_m, pose.heading_rad, proj);
        let obs = sim.observation(Some(&preview as &dyn PathPreview));
        controls = driver.act(&obs, driver_every as f64 * opts.dt_s);
        if measuring.is_some() {
            pedals.update(controls.clamped());
        }
        tel = driver.telemetry();
        sim.step(controls, ground)?;
        hook(&sim, sim.signals(), &tel);
        k += 1;
    }
    let Some((t0, y0, ke0)) = measuring else {
        return Err(LapError::NoStart {
            driven_m: progress,
            time_s: sim.state.t,
        });
    };
    let completed = progress >= measure_from + measure_len - 1e-6;
    let dist = (progress - measure_from).max(0.0);
    let time = sim.state.t - t0;
    let fuel_l = (sim.state.y[idx::FUEL] - y0[idx::FUEL]) / density;
    let audit = EnergyAudit::between(&y0, &sim.state.y, ke0, sim.kinetic_energy_j());
    let laps = if closed { opts.laps.max(1) as f64 } else { 1.0 };
    let end = sim.pose();
    Ok(LapReport {
        course: course.name().to_string(),
        driver: driver.name().to_string(),
        target_kph: f64::NAN,
        completed,
        distance_m: dist,
        lap_time_s: time / laps,
        avg_speed_kph: mps_to_kph(dist / time),
        fuel_l,
        fuel_l_per_100km: fuel_l / (dist / 1e5),
        cross_track_rms_m: (ct_sq / ct_n.max(1) as f64).sqrt(),
        cross_track_max_m: ct_max,
        pedal_crossings: pedals.count,
        sim_time_s: sim.state.t,
        wall_time_s: f64::NAN,
        audit,
        end_pose: EndPose {
            x_m: end.x_m,
            y_m: end.y_m,
            heading_rad: end.heading_rad,
        },
        speed_loop: None,
        laps: splits.into_laps(),
    })
}
