//! The validation sweeps of `tracksim performance`: level top speed, speed on grade, 0-48 km/h
//! acceleration, and the constant-speed radius sweep of the source paper's figure 5.

use drivers::Controls;
use serde::Serialize;

use super::steady::steady_point;
use crate::sim::run::{SimError, Simulation};
use crate::units::{kph_to_mps, mps_to_kph};
use crate::validate::SpecError;
use crate::vehicle::hull::resistance::Grade;
use crate::vehicle::hull::surface::{Surface, SurfaceKind};
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;

/// Bisection steps on speed or radius (2^-30 of the bracket).
const BISECTION_STEPS: usize = 30;
/// Largest speed searched, km/h (above any tracked vehicle's governed speed).
const SPEED_SEARCH_MAX_KPH: f64 = 120.0;
/// Smallest speed counted as moving on a grade, km/h.
const SPEED_SEARCH_MIN_KPH: f64 = 0.5;
/// Longest full-throttle run for the acceleration figure, s.
const ACCEL_TIMEOUT_S: f64 = 120.0;
/// Speed the acceleration figure is timed to, km/h (30 mph, the usual military figure).
pub const ACCEL_TARGET_KPH: f64 = 48.0;

/// One grade point.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct GradePoint {
    /// Grade, percent.
    pub grade_pct: f64,
    /// Highest steady speed, km/h (0 when the grade cannot be climbed).
    pub speed_kph: f64,
}

/// One radius point.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct RadiusPoint {
    /// Radius, m (infinite for straight).
    pub radius_m: f64,
    /// Steady fuel rate, L/h.
    pub fuel_rate_lph: f64,
}

/// What `tracksim performance --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct PerformanceReport {
    /// Surface the sweeps run on.
    pub surface: SurfaceKind,
    /// Highest steady level-road speed, km/h.
    pub top_speed_kph: f64,
    /// Highest steady speed per grade.
    pub speed_on_grade: Vec<GradePoint>,
    /// Full-throttle time from rest to 48 km/h, s.
    pub accel_0_48_s: f64,
    /// Full-throttle run from rest: (time s, speed km/h), on to near top speed (not in the JSON:
    /// it is for the plot).
    #[serde(skip)]
    pub accel_trace: Vec<(f64, f64)>,
    /// Speed of the radius sweep, km/h.
    pub radius_sweep_speed_kph: f64,
    /// Smallest radius held in steady state at that speed, m.
    pub min_radius_m: f64,
    /// Fuel rate from straight to the minimum radius.
    pub radius_sweep: Vec<RadiusPoint>,
    /// Fuel rate at the minimum radius over the straight-ahead rate.
    pub min_radius_fuel_ratio: f64,
}

/// Highest `x` in `[lo, hi]` for which `ok(x)` holds, assuming `ok(lo)` and a single change.
fn highest(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    let (mut a, mut b) = (lo, hi);
    for _ in 0..BISECTION_STEPS {
        let m = 0.5 * (a + b);
        if ok(m) {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

/// Highest steady speed (km/h) on `grade` (rise/run), 0 when even the slowest speed fails.
pub fn max_speed_kph(v: &Vehicle, grade: f64, surface: &Surface) -> f64 {
    let ok = |kph: f64| steady_point(v, kph_to_mps(kph), grade, f64::INFINITY, surface).feasible;
    if !ok(SPEED_SEARCH_MIN_KPH) {
        return 0.0;
    }
    highest(SPEED_SEARCH_MIN_KPH, SPEED_SEARCH_MAX_KPH, ok)
}

/// Smallest radius (m) held in steady state at `speed_kph`, searched down from `r_max_m`.
pub fn min_radius_m(v: &Vehicle, speed_kph: f64, surface: &Surface, r_max_m: f64) -> Option<f64> {
    let ok = |r: f64| steady_point(v, kph_to_mps(speed_kph), 0.0, r, surface).feasible;
    if !ok(r_max_m) {
        return None;
    }
    // bisection on 1/R (curvature), which is where the constraints are smooth
    let k = highest(1.0 / r_max_m, 1.0, |k| ok(1.0 / k));
    Some(1.0 / k)
}

/// A full-throttle run from rest on level ground.
#[derive(Debug, Clone, Default)]
pub struct AccelRun {
    /// Time the speed first reached the target, s (`None` when it never did).
    pub time_to_target_s: Option<f64>,
    /// (time s, speed km/h) every [`ACCEL_TRACE_INTERVAL_S`], from rest to the end of the run.
    pub trace: Vec<(f64, f64)>,
}

/// Sampling interval of the acceleration trace, s (smooth at plot scale: the run lasts tens of
/// seconds, range shifts take about a second).
pub const ACCEL_TRACE_INTERVAL_S: f64 = 0.1;
/// The full-throttle run goes on past the target until this fraction of the level top speed, so
/// the plotted curve shows the approach to top speed (the last few percent take very long).
pub const ACCEL_TRACE_TOP_FRACTION: f64 = 0.95;

/// Full-throttle run from rest on level `surface`: the time to `target_kph`, and a speed trace
/// that goes on until `stop_kph` (or [`ACCEL_TIMEOUT_S`]).
pub fn accel_run(
    v: &Vehicle,
    target_kph: f64,
    stop_kph: f64,
    surface: &Surface,
    dt_s: f64,
) -> Result<AccelRun, SimError> {
    let ground = Ground {
        grade: Grade::LEVEL,
        surface: *surface,
    };
    let mut sim = Simulation::new(v, dt_s);
    let full = Controls {
        throttle: 1.0,
        brake: 0.0,
        steer: 0.0,
    };
    let every = ((ACCEL_TRACE_INTERVAL_S / dt_s).round() as usize).max(1);
    let mut run = AccelRun {
        time_to_target_s: None,
        trace: vec![(0.0, 0.0)],
    };
    let mut n = 0usize;
    while sim.state.t < ACCEL_TIMEOUT_S {
        let s = sim.step(full, ground)?;
        let kph = mps_to_kph(s.speed_mps);
        n += 1;
        if n.is_multiple_of(every) {
            run.trace.push((sim.state.t, kph));
        }
        if run.time_to_target_s.is_none() && kph >= target_kph {
            run.time_to_target_s = Some(sim.state.t);
        }
        if run.time_to_target_s.is_some() && kph >= stop_kph {
            break;
        }
    }
    Ok(run)
}

/// Full-throttle time from rest to `target_kph` on level `surface`, s.
pub fn accel_time_s(
    v: &Vehicle,
    target_kph: f64,
    surface: &Surface,
    dt_s: f64,
) -> Result<Option<f64>, SimError> {
    Ok(accel_run(v, target_kph, target_kph, surface, dt_s)?.time_to_target_s)
}

/// Why the sweeps could not run.
#[derive(Debug, thiserror::Error)]
pub enum PerformanceError {
    /// The vehicle file has no such surface.
    #[error(transparent)]
    Surface(#[from] SpecError),
    /// The acceleration run ended early.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// The radius sweep's speed cannot be held on a straight.
    #[error("the radius sweep speed {speed_kph} km/h cannot be held straight: {reason}")]
    SweepSpeed {
        /// The sweep speed, km/h.
        speed_kph: f64,
        /// Why not.
        reason: String,
    },
}

/// Runs every sweep on `surface_kind`; the radius sweep at `sweep_speed_kph`.
pub fn performance(
    v: &Vehicle,
    surface_kind: SurfaceKind,
    sweep_speed_kph: f64,
    grades_pct: &[f64],
    dt_s: f64,
) -> Result<PerformanceReport, PerformanceError> {
    let surface = v.surface(surface_kind)?;
    let top = max_speed_kph(v, 0.0, &surface);
    let speed_on_grade = grades_pct
        .iter()
        .map(|&g| GradePoint {
            grade_pct: g,
            speed_kph: max_speed_kph(v, g / 100.0, &surface),
        })
        .collect();
    let accel = accel_run(
        v,
        ACCEL_TARGET_KPH,
        ACCEL_TRACE_TOP_FRACTION * top,
        &surface,
        dt_s,
    )?;
    let straight = steady_point(v, kph_to_mps(sweep_speed_kph), 0.0, f64::INFINITY, &surface);
    if !straight.feasible {
        return Err(PerformanceError::SweepSpeed {
            speed_kph: sweep_speed_kph,
            reason: straight.reason.unwrap_or_default(),
        });
    }
    let r_min =
        min_radius_m(v, sweep_speed_kph, &surface, RADIUS_SWEEP_START_M).unwrap_or(f64::NAN);
    let mut radius_sweep = vec![RadiusPoint {
        radius_m: f64::INFINITY,
        fuel_rate_lph: straight.fuel_rate_lph,
    }];
    if r_min.is_finite() {
        // geometric steps from the start radius down to the minimum
        for i in 0..RADIUS_SWEEP_POINTS {
            let f = i as f64 / (RADIUS_SWEEP_POINTS - 1) as f64;
            let r = RADIUS_SWEEP_START_M * (r_min / RADIUS_SWEEP_START_M).powf(f);
            let p = steady_point(v, kph_to_mps(sweep_speed_kph), 0.0, r, &surface);
            if p.feasible {
                radius_sweep.push(RadiusPoint {
                    radius_m: r,
                    fuel_rate_lph: p.fuel_rate_lph,
                });
            }
        }
    }
    let last = radius_sweep
        .last()
        .map(|p| p.fuel_rate_lph)
        .unwrap_or(f64::NAN);
    Ok(PerformanceReport {
        surface: surface_kind,
        top_speed_kph: top,
        speed_on_grade,
        accel_0_48_s: accel.time_to_target_s.unwrap_or(f64::NAN),
        accel_trace: accel.trace,
        radius_sweep_speed_kph: sweep_speed_kph,
        min_radius_m: r_min,
        radius_sweep,
        min_radius_fuel_ratio: last / straight.fuel_rate_lph,
    })
}

/// Default speed of the radius sweep, km/h (the paper's figure 5 does not state its speed).
///
/// Measured with `tracksim performance --sweep-speed-kph V` (steady solver, paper-form eq. 8;
/// the consistent form gives the same picture within 0.3x) on the estimate set (the vehicle
/// before its calibration against Table 1; `tests/common::estimate_vehicle`), minimum radius
/// and fuel rate there over straight ahead, dry paved / secondary road:
///
/// | km/h | R_min dry (m) | ratio dry | ratio secondary | what sets R_min |
/// |---|---|---|---|---|
/// | 10 | 4.6 | 7.5 | 6.9 | engine power (HSU stroke at e_max, engine above 2600 rpm) |
/// | 15 | 4.8 | 6.1 | 5.5 | full yoke (differential stroke 0.6 at the 2400 rpm steer boost) |
/// | 20 | 6.4 | 5.1 | 4.7 | full yoke |
/// | 25 | 8.5 | 4.9 | 4.7 | engine power (range 2 with speed yielded at the 2-3 sync) |
/// | 30 | 11.4 | 3.9 | 3.4 | engine power / lateral adhesion |
/// | 35 | 15.0 | 3.1 | 2.5 | lateral adhesion, a_y = mu g |
/// | 40 | 19.6 | 2.4 | 2.05 | lateral adhesion |
/// | 45 | 24.8 | 1.9 | 1.7 | lateral adhesion |
///
/// Below about 35 km/h the straight-ahead rate is small (rolling resistance only: 10-25 L/h)
/// while a minimum-radius turn drives the engine to 2400-2700 rpm against the turning moment
/// (M·Omega), the longitudinal drag of the shifted centre of rotation (m·Omega²·dY) and HSU
/// losses of 45-85 kW, so the ratio is 4-10x, well above the paper's "about double". From
/// 35 km/h the minimum radius is set by adhesion (the vehicle's own limit rather than the
/// estimated yoke authority and steer boost), and there the ratio falls through 2 between 40 and
/// 45 km/h. 40 km/h is the default: the lowest speed of that regime at which the ratio is about
/// twice on both surfaces. This is a choice of operating point, not a validation: the ratio moves
/// steeply with speed and the paper's speed is unknown.
///
/// On the calibrated default (19 kW accessory load, rolling resistance 4.46 %) the straight-ahead
/// rate is higher and the steering margin smaller: dry paved, R_min 4.6 / 4.8 / 6.4 / 8.7 / 12.0
/// / 15.7 / 20.1 / 25.2 m with ratios 3.75 / 4.28 / 3.77 / 3.58 / 2.97 / 2.58 / 2.24 / 1.95 at
/// 10-45 km/h, engine power setting R_min up to 45 km/h and adhesion from 50. 40 km/h still gives
/// about twice (2.24x).
pub const DEFAULT_SWEEP_SPEED_KPH: f64 = 40.0;

/// Largest radius of the sweep, m (beyond it the turn costs next to nothing).
pub const RADIUS_SWEEP_START_M: f64 = 500.0;
/// Points of the sweep between the start radius and the minimum.
pub const RADIUS_SWEEP_POINTS: usize = 12;
