//! Steady operating points: the dynamic model with every acceleration zero.
//!
//! At speed `V` on grade `theta` in a turn of radius `R` (infinite when straight), the belt speeds
//! are fixed by the Merritt kinematics, `r S_{L,R} = V -+ Omega B_eff / 2` with `Omega = V / R`.
//! For a throttle `th` the controller holds the engine at its scheduled speed `w_cmd(th)`, so the
//! sprocket ratios `G_i = S_i / w_cmd` fix the range and both strokes. With zero accelerations
//! the track forces balance the resistances, `F_L + F_R = R_x` and `(F_R - F_L) W/2 = -M_z`, the
//! sprocket torques are `r F_i`, and the transmission returns the input torque it needs
//! (losses included). The operating point is the lowest throttle at which the engine's net torque
//! on its schedule equals that input torque (found by a scan and bisection). It is infeasible when
//! no throttle delivers enough torque, when the strokes would exceed the HSU limits, when a track
//! force exceeds adhesion, or when the turn makes the footprint slide (`a_y >= mu g`).

use std::cell::Cell;
use std::fmt;

use serde::Serialize;

use crate::bracket::Bracket;
use crate::units::{mps_to_kph, radps_to_rpm};
use crate::vehicle::engine::LookupHints;
use crate::vehicle::hull::resistance::{Grade, Resistance};
use crate::vehicle::hull::steering::{SprocketForces, Steering, TurnInput};
use crate::vehicle::hull::surface::Surface;
use crate::vehicle::model::Vehicle;
use crate::vehicle::transmission::controller::RangeSlot;
use crate::vehicle::transmission::ratio_control::RatioController;

/// Throttle scan resolution before bisection.
const THROTTLE_SCAN: usize = 200;
/// Relative margin that keeps a ratio-limited point just inside the top range's span.
const RATIO_EDGE: f64 = 1e-9;
/// Differential stroke of the probe that measures `d(g_R - g_L)/dd` (exact for any size: the
/// ratio is linear in the strokes).
const PROBE_D: f64 = 0.1;
/// The engine-speed searches of the steer-boost fixed point and the speed-yield point end at
/// 2^-50 of their bracket (a ~250 rad/s bracket: below round-off of the strokes that depend on
/// it), the width 50 bisection steps would leave.
const SPEED_BISECTION_STEPS: i32 = 50;
/// Stroke (and yoke) slack accepted at a limit: round-off of the bisections, not a physical margin.
const STROKE_TOLERANCE: f64 = 1e-9;
/// The throttle search ends at 2^-20 of the scan interval it starts from (the width 20
/// bisection steps would leave): 4e-8 of full throttle with the quasi tables' 1/24 scan, where
/// the fuel rate changes by less than 1e-7 of itself. Against 2^-40, Table 1's columns move by
/// at most 1.1e-7 % and the quasi method takes 5 % fewer instructions. (2^-14 moves a point's
/// fuel rate by 2e-5 of itself, beyond what `tests/quasi_tables.rs` allows between the coarse
/// and the fine scan.)
const BISECTION_STEPS: i32 = 20;

/// A steady operating point, or why there is none.
#[derive(Debug, Clone, Serialize)]
pub struct SteadyPoint {
    /// Whether the vehicle can hold this speed, grade and radius.
    pub feasible: bool,
    /// Why not, when infeasible.
    pub reason: Option<String>,
    /// Speed, km/h.
    pub speed_kph: f64,
    /// Grade, percent.
    pub grade_pct: f64,
    /// Turn radius, m (infinite when straight).
    pub radius_m: f64,
    /// Throttle.
    pub throttle: f64,
    /// Engine speed, rpm.
    pub engine_rpm: f64,
    /// Transmission range name.
    pub range: String,
    /// HSU strokes, left and right.
    pub stroke: [f64; 2],
    /// HSU pressures, bar.
    pub pressure_bar: [f64; 2],
    /// Fuel rate, L/h.
    pub fuel_rate_lph: f64,
    /// Sprocket (track) forces, kN, left and right.
    pub track_force_kn: [f64; 2],
    /// Turning-resistance moment, kN·m.
    pub turn_moment_knm: f64,
    /// Transmission loss, kW.
    pub transmission_loss_kw: f64,
}

impl SteadyPoint {
    fn infeasible(speed_kph: f64, grade_pct: f64, radius_m: f64, reason: String) -> Self {
        Self {
            feasible: false,
            reason: Some(reason),
            speed_kph,
            grade_pct,
            radius_m,
            throttle: f64::NAN,
            engine_rpm: f64::NAN,
            range: String::new(),
            stroke: [f64::NAN; 2],
            pressure_bar: [f64::NAN; 2],
            fuel_rate_lph: f64::NAN,
            track_force_kn: [f64::NAN; 2],
            turn_moment_knm: f64::NAN,
            transmission_loss_kw: f64::NAN,
        }
    }
}

/// Why a throttle cannot hold the point. Kept as numbers and written out only for the point
/// finally reported (the scans meet dozens of these per point).
#[derive(Debug, Clone, Copy)]
enum Reject {
    /// The mean sprocket/engine ratio is outside the forward span.
    RatioSpan { g_mean: f64, w: f64 },
    /// The transmission has no solution.
    NoSolution,
    /// More yoke than the yoke gives.
    Yoke { yoke: f64, d: f64 },
    /// HSU strokes beyond the limit.
    Strokes { e: [f64; 2], e_max: f64 },
    /// The footprint slides laterally.
    Skid { a_y: f64 },
    /// A track force exceeds adhesion.
    Adhesion { f: [f64; 2] },
    /// Full throttle short of the torque the transmission needs.
    NotEnoughPower { deficit_nm: f64 },
    /// Nothing was found (no throttle evaluated to anything).
    NoThrottle,
}

impl fmt::Display for Reject {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Reject::RatioSpan { g_mean, w } => write!(
                f,
                "the speed needs a sprocket/engine ratio of {g_mean:.4}, outside the forward ratio span at {:.0} rpm",
                radps_to_rpm(w)
            ),
            Reject::NoSolution => f.write_str("transmission has no solution"),
            Reject::Yoke { yoke, d } => write!(
                f,
                "the turn needs {:.2} of full yoke (differential stroke {:.2}), more than the yoke gives",
                yoke.abs(),
                d
            ),
            Reject::Strokes { e, e_max } => write!(
                f,
                "the turn needs HSU strokes {:.2} / {:.2}, beyond the {:.2} limit",
                e[0], e[1], e_max
            ),
            Reject::Skid { a_y } => write!(
                f,
                "lateral acceleration {a_y:.2} m/s² exceeds what the surface holds (mu g): the footprint slides"
            ),
            Reject::Adhesion { f: t } => write!(
                f,
                "a track force ({:.1} / {:.1} kN) exceeds adhesion",
                t[0] / 1e3,
                t[1] / 1e3
            ),
            Reject::NotEnoughPower { deficit_nm } => write!(
                f,
                "not enough power: at full throttle the engine delivers {deficit_nm:.0} N·m less than the transmission needs"
            ),
            Reject::NoThrottle => f.write_str("no throttle holds this point"),
        }
    }
}

/// A held point in numbers (the [`SteadyPoint`] without its strings).
#[derive(Debug, Clone, Copy)]
struct Held {
    throttle: f64,
    engine_radps: f64,
    range: usize,
    stroke: [f64; 2],
    pressure_pa: [f64; 2],
    fuel_kgps: f64,
    track_force_n: [f64; 2],
    turn_moment_nm: f64,
    transmission_loss_w: f64,
}

impl Held {
    /// The fuel rate, L/h.
    fn fuel_rate_lph(&self, v: &Vehicle) -> f64 {
        self.fuel_kgps * 3600.0 / v.engine.fuel_density_kg_per_l()
    }

    fn point(&self, v: &Vehicle, speed_mps: f64, grade: f64, radius_m: f64) -> SteadyPoint {
        SteadyPoint {
            feasible: true,
            reason: None,
            speed_kph: mps_to_kph(speed_mps),
            grade_pct: grade * 100.0,
            radius_m,
            throttle: self.throttle,
            engine_rpm: radps_to_rpm(self.engine_radps),
            range: v.transmission.network.ranges[self.range].name.clone(),
            stroke: self.stroke,
            pressure_bar: [self.pressure_pa[0] / 1e5, self.pressure_pa[1] / 1e5],
            fuel_rate_lph: self.fuel_rate_lph(v),
            track_force_kn: [self.track_force_n[0] / 1e3, self.track_force_n[1] / 1e3],
            turn_moment_knm: self.turn_moment_nm / 1e3,
            transmission_loss_kw: self.transmission_loss_w / 1e3,
        }
    }
}

/// Everything a throttle gives at a fixed (V, grade, R): the torque residual and the point.
#[derive(Debug, Clone, Copy)]
struct Candidate {
    residual_nm: f64,
    point: Held,
}

/// The steady operating point at `speed_mps` (> 0), `grade` (rise/run) and `radius_m` (> 0;
/// `f64::INFINITY` for straight running; a left turn) on `surface`.
pub fn steady_point(
    v: &Vehicle,
    speed_mps: f64,
    grade: f64,
    radius_m: f64,
    surface: &Surface,
) -> SteadyPoint {
    steady_point_scan(v, speed_mps, grade, radius_m, surface, THROTTLE_SCAN)
}

/// Throttle scan of the quasi-dynamic tables: the residual is continuous in the throttle, so a
/// coarser scan finds the same lowest root unless two roots lie within 1/24 of full throttle
/// (tested against the fine scan in `tests/quasi_tables.rs`); 5x fewer evaluations.
pub const QUASI_THROTTLE_SCAN: usize = 24;

/// What the throttle scan found at a fixed (V, grade, R).
enum Scan {
    /// Idle fuelling already holds the point (downhill).
    Idle(Candidate),
    /// The residual changes sign from `lo` (below) to `hi` (at or above zero) between two scan
    /// throttles: `(throttle, candidate)` at each end.
    Change((f64, Candidate), (f64, Candidate)),
    /// No throttle holds the point; the last reason met.
    Infeasible(Reject),
}

/// Scans `scan + 1` throttles from closed to full for the first sign change of the residual
/// (the lowest throttle that holds the point).
fn scan_throttle(eval: impl Fn(f64) -> Result<Candidate, Reject>, scan: usize) -> Scan {
    let mut prev: Option<(f64, Candidate)> = None;
    let mut last_reason = Reject::NoThrottle;
    for i in 0..=scan {
        let th = i as f64 / scan as f64;
        match eval(th) {
            Err(reason) => {
                last_reason = reason;
                prev = None;
            }
            Ok(c) => {
                if let Some((th0, c0)) = prev {
                    if c0.residual_nm < 0.0 && c.residual_nm >= 0.0 {
                        return Scan::Change((th0, c0), (th, c));
                    }
                }
                if c.residual_nm >= 0.0 && prev.is_none() && i == 0 {
                    return Scan::Idle(c); // even idle fuelling holds it (downhill)
                }
                if c.residual_nm < 0.0 {
                    last_reason = Reject::NotEnoughPower {
                        deficit_nm: -c.residual_nm,
                    };
                }
                prev = Some((th, c));
            }
        }
    }
    Scan::Infeasible(last_reason)
}

/// Checks a steady point's inputs; the reason when they are not usable.
fn invalid_input(speed_mps: f64, grade: f64, radius_m: f64) -> Option<&'static str> {
    let valid = speed_mps.is_finite() && speed_mps > 0.0 && grade.is_finite() && radius_m > 0.0;
    (!valid).then_some("speed must be positive and finite, grade finite, radius positive")
}

/// [`steady_point`] with a throttle scan of `scan` intervals (at least 1) before the search for
/// the lowest throttle that holds the point (a safeguarded regula falsi, [`Bracket`], down to
/// 2^-20 of the scan interval, `BISECTION_STEPS`).
pub fn steady_point_scan(
    v: &Vehicle,
    speed_mps: f64,
    grade: f64,
    radius_m: f64,
    surface: &Surface,
    scan: usize,
) -> SteadyPoint {
    let (kph, gpct) = (mps_to_kph(speed_mps), grade * 100.0);
    match solve_scan(v, speed_mps, grade, radius_m, surface, scan) {
        Solved::Held(held) => held.point(v, speed_mps, grade, radius_m),
        Solved::Invalid(reason) => SteadyPoint::infeasible(kph, gpct, radius_m, reason.into()),
        Solved::Rejected(reason) => {
            SteadyPoint::infeasible(kph, gpct, radius_m, reason.to_string())
        }
    }
}

/// The fuel rate (L/h) of [`steady_point_scan`]'s point, `None` where it is infeasible: the
/// same solve and the same bits, without building the report of the point (its range name,
/// units, the reason it fails).
pub fn steady_fuel_rate_lph_scan(
    v: &Vehicle,
    speed_mps: f64,
    grade: f64,
    radius_m: f64,
    surface: &Surface,
    scan: usize,
) -> Option<f64> {
    match solve_scan(v, speed_mps, grade, radius_m, surface, scan) {
        Solved::Held(held) => Some(held.fuel_rate_lph(v)),
        Solved::Invalid(_) | Solved::Rejected(_) => None,
    }
}

/// What [`solve_scan`] found.
enum Solved {
    /// The lowest throttle that holds the point.
    Held(Held),
    /// The inputs are not usable.
    Invalid(&'static str),
    /// No throttle holds the point; the reason.
    Rejected(Reject),
}

crate::cpu::avx_dispatch! {
    /// The solve of [`steady_point_scan`]. Where the CPU has AVX the same code runs compiled for
    /// it (see [`crate::cpu`]): the transmission's loss rows of every throttle tried then take
    /// four values per instruction. AVX without FMA rounds as SSE2 does, so both give the same
    /// bits.
    fn solve_scan / solve_scan_avx => solve_scan_portable(
        v: &Vehicle,
        speed_mps: f64,
        grade: f64,
        radius_m: f64,
        surface: &Surface,
        scan: usize,
    ) -> Solved;
}

/// The solve itself, inlined into both [`solve_scan`] variants.
#[inline(always)]
fn solve_scan_portable(
    v: &Vehicle,
    speed_mps: f64,
    grade: f64,
    radius_m: f64,
    surface: &Surface,
    scan: usize,
) -> Solved {
    let scan = scan.max(1);
    if let Some(reason) = invalid_input(speed_mps, grade, radius_m) {
        return Solved::Invalid(reason);
    }
    let cands = Candidates::new(v, speed_mps, grade, radius_m, surface);
    if cands.load.reject.is_some() {
        // No throttle lifts a slide or a lost adhesion: every throttle of the scan fails, and
        // the reason reported is the last one's (full throttle), as the scan would find it.
        return Solved::Rejected(cands.at(1.0).err().unwrap_or(Reject::NoThrottle));
    }
    let eval = |th: f64| cands.at(th);
    let held = match scan_throttle(eval, scan) {
        Scan::Idle(c) => c.point,
        Scan::Change((th0, c0), (th1, c1)) => {
            let tol = (th1 - th0) * 2f64.powi(-BISECTION_STEPS);
            let mut b = Bracket::new(th0, c0.residual_nm, th1, c1.residual_nm, tol);
            let mut best = c1;
            while !b.done() {
                let th = b.next();
                match eval(th) {
                    Ok(m) if m.residual_nm >= 0.0 => {
                        b.high(th, m.residual_nm);
                        best = m;
                    }
                    Ok(m) => b.low(th, m.residual_nm),
                    Err(_) => b.low_unknown(th),
                }
            }
            best.point
        }
        Scan::Infeasible(reason) => return Solved::Rejected(reason),
    };
    Solved::Held(held)
}

/// Whether [`steady_point_scan`] finds the point feasible, without solving for its throttle
/// (the same scan; feasibility is settled once the scan brackets a throttle that holds it).
pub fn steady_point_feasible(
    v: &Vehicle,
    speed_mps: f64,
    grade: f64,
    radius_m: f64,
    surface: &Surface,
    scan: usize,
) -> bool {
    if invalid_input(speed_mps, grade, radius_m).is_some() {
        return false;
    }
    let cands = Candidates::new(v, speed_mps, grade, radius_m, surface);
    if cands.load.reject.is_some() {
        return false;
    }
    let eval = |th: f64| cands.at(th);
    !matches!(scan_throttle(eval, scan.max(1)), Scan::Infeasible(_))
}

/// Range, mean and differential stroke for sprocket speeds `s` at engine speed `w`.
struct Kin {
    slot: RangeSlot,
    rr: crate::vehicle::transmission::controller::RangeRatio,
    e_avg: f64,
    d: f64,
}

impl Kin {
    /// Stroke the two HSUs need together, `|e_avg| + |d|` (the allocation's budget is `e_max`).
    fn stroke_sum(&self) -> f64 {
        self.e_avg.abs() + self.d.abs()
    }
}

/// The forward range whose ratio span holds the mean sprocket/engine ratio of `s` at `w`.
fn slot_for(v: &Vehicle, s: [f64; 2], w: f64) -> Result<RangeSlot, Reject> {
    let g_mean = 0.5 * (s[0] + s[1]) / w;
    let sched = &v.schedule;
    (0..sched.forward.len())
        .map(RangeSlot::Forward)
        .find(|&sl| {
            let rr = sched.ratio(sl);
            let (lo, hi) = (rr.g_start().min(rr.g_end()), rr.g_start().max(rr.g_end()));
            (lo..=hi).contains(&g_mean)
        })
        .ok_or(Reject::RatioSpan { g_mean, w })
}

/// Mean and differential stroke in `slot` for sprocket speeds `s` at engine speed `w`.
fn kinematics_in(v: &Vehicle, slot: RangeSlot, s: [f64; 2], w: f64) -> Result<Kin, Reject> {
    let g = [s[0] / w, s[1] / w];
    let g_mean = 0.5 * (g[0] + g[1]);
    let rr = *v.schedule.ratio(slot);
    let e_avg = rr.stroke_for(g_mean);
    // Differential stroke for the wanted sprocket ratio difference (linear in d): strokes
    // e_avg -+ d give g_R - g_L = per_d * d. (Up to this fix the probe's difference was divided
    // by 2 * PROBE_D, which doubled every steady turn's differential stroke: at 25 km/h on R 16 m
    // it asked for d = 0.85 where the dynamic maneuver holds the turn with 0.43.)
    let probe = v
        .transmission
        .sprocket_ratio(rr.range, [e_avg - PROBE_D, e_avg + PROBE_D])
        .ok_or(Reject::NoSolution)?;
    let per_d = (probe[1] - probe[0]) / PROBE_D;
    Ok(Kin {
        slot,
        rr,
        e_avg,
        d: (g[1] - g[0]) / per_d,
    })
}

fn kinematics(v: &Vehicle, s: [f64; 2], w: f64) -> Result<Kin, Reject> {
    kinematics_in(v, slot_for(v, s, w)?, s, w)
}

/// The yoke that commands differential stroke `kin.d` (the controller's `d = yoke * scale`).
fn yoke_for(v: &Vehicle, kin: &Kin) -> f64 {
    kin.d / v.schedule.yoke_scale(kin.slot, kin.e_avg)
}

/// The engine speed the controller settles at in a steady turn, and the strokes there.
///
/// The controller's engine target is `h(w) = max(w_base, min(1, |yoke(w)|) * w_boost)`
/// (`RatioController::engine_target_radps`), and the yoke a steady turn needs falls as the engine
/// speeds up (`d ~ 1/w`, the HSU pumps are geared to the input). The steady speed is the fixed
/// point `w = h(w)`. Iterating `w <- h(w)` does not converge: `h ~ 1/w` has slope -1 at the fixed
/// point, so the iteration cycles between two speeds (it did, up to this fix: a 2-cycle between
/// e.g. 1750 and 2400 rpm at 25 km/h on R 22 m, and the point came out at whichever the 30th
/// iterate was). `w - h(w)` rises monotonically with `w`, so bisection on `[w_base, h_max]` finds
/// the fixed point.
fn boost_fixed_point(
    v: &Vehicle,
    controller: &RatioController,
    s: [f64; 2],
    w_base: f64,
) -> Result<(f64, Kin), Reject> {
    let target = |kin: &Kin| controller.engine_target_radps(w_base, yoke_for(v, kin));
    let kin = kinematics(v, s, w_base)?;
    let t0 = target(&kin);
    if t0 <= w_base {
        return Ok((w_base, kin));
    }
    // f(w) = w - h(w): negative at w_base, not negative at the largest target.
    let hi = controller.engine_target_radps(w_base, 1.0);
    let tol = (hi - w_base) * 2f64.powi(-SPEED_BISECTION_STEPS);
    let mut b = Bracket::new(w_base, w_base - t0, hi, f64::NAN, tol);
    let mut kin_hi = None;
    while !b.done() {
        let w = b.next();
        let k = kinematics(v, s, w)?;
        let f = w - target(&k);
        if f < 0.0 {
            b.low(w, f);
        } else {
            b.high(w, f);
            kin_hi = Some(k);
        }
    }
    let w = b.hi();
    Ok((w, kin_hi.map_or_else(|| kinematics(v, s, w), Ok)?))
}

/// The steady state of the allocation's speed-yield rule (`RangeSchedule::allocate`).
///
/// Near a range's high-speed end, when propulsion and steering together ask for more than `e_max`,
/// the controller holds the mean stroke at `e_max - |d|` and the upshift waits: the vehicle keeps
/// its speed only with the engine above its target, `w > h(w)`, where the ratio it can apply
/// carries the vehicle. In steady state that is the lowest `w >= w_fp` at which
/// `|e_avg(w)| + |d(w)| <= e_max` in the yielding range `slot`: raising `w` lowers the ratio, so
/// `e_avg` backs away from the range end and `d ~ 1/w` shrinks, and the stroke sum falls
/// monotonically down to the middle of the range. `None` when even the middle does not fit.
fn speed_yield_point(
    v: &Vehicle,
    slot: RangeSlot,
    s: [f64; 2],
    w_fp: f64,
) -> Result<Option<(f64, Kin)>, Reject> {
    let rr = *v.schedule.ratio(slot);
    let e_max = v.schedule.e_max;
    let s_mean = 0.5 * (s[0] + s[1]);
    // inside the range: g below its high-speed end; at most the middle of its stroke sweep
    let w_end = s_mean / rr.g_end() * (1.0 + RATIO_EDGE);
    let w_mid = s_mean / rr.g(0.5 * (rr.stroke_start + rr.stroke_end));
    let lo0 = w_fp.max(w_end);
    if lo0 >= w_mid {
        return Ok(None);
    }
    let sum_mid = kinematics_in(v, slot, s, w_mid)?.stroke_sum();
    if sum_mid > e_max {
        return Ok(None);
    }
    let k0 = kinematics_in(v, slot, s, lo0)?;
    let over = k0.stroke_sum() - e_max;
    if over <= 0.0 {
        return Ok(Some((lo0, k0)));
    }
    // f(w) = e_max - stroke_sum(w): negative at lo0, not negative at w_mid.
    let tol = (w_mid - lo0) * 2f64.powi(-SPEED_BISECTION_STEPS);
    let mut b = Bracket::new(lo0, -over, w_mid, e_max - sum_mid, tol);
    let mut kin_hi = None;
    while !b.done() {
        let w = b.next();
        let k = kinematics_in(v, slot, s, w)?;
        let f = e_max - k.stroke_sum();
        if f < 0.0 {
            b.low(w, f);
        } else {
            b.high(w, f);
            kin_hi = Some(k);
        }
    }
    let w = b.hi();
    Ok(Some((
        w,
        kin_hi.map_or_else(|| kinematics_in(v, slot, s, w), Ok)?,
    )))
}

/// Whether mean stroke `e_avg` is on the high-speed side of its range (the allocation's test).
fn toward_end(kin: &Kin) -> bool {
    (kin.e_avg - kin.rr.stroke_start).abs() > (kin.e_avg - kin.rr.stroke_end).abs()
}

/// What a steady point at fixed (V, grade, R) asks of the drivetrain whatever the throttle: the
/// sprocket speeds, the engine-speed floor the top ratio imposes, the turn and the sprocket torques
/// that balance the resistances, and the rejection (footprint sliding, adhesion) that no throttle
/// can lift. Every term here is the same at each throttle of a scan, so it is evaluated once.
#[derive(Debug, Clone, Copy)]
struct Load {
    /// Sprocket speeds, rad/s.
    s: [f64; 2],
    /// The engine speed the vehicle imposes with the ratio at its top, rad/s.
    w_floor: f64,
    /// Turning-resistance moment, N·m.
    turn_moment_nm: f64,
    /// Track forces, N.
    f: [f64; 2],
    /// Sprocket torques, N·m.
    ts: [f64; 2],
    /// Why no throttle holds the point, when the turn or the adhesion says so.
    reject: Option<Reject>,
}

fn load(
    v: &Vehicle,
    controller: &RatioController,
    speed: f64,
    grade: f64,
    radius: f64,
    surface: &Surface,
) -> Load {
    let dp = &v.drivetrain;
    let r = dp.sprocket_radius_m;
    let omega = if radius.is_finite() {
        speed / radius
    } else {
        0.0
    };
    let s = [
        (speed - 0.5 * omega * dp.effective_tread_m) / r,
        (speed + 0.5 * omega * dp.effective_tread_m) / r,
    ];
    // With the ratio at its top the controller cannot hold the schedule: the engine runs at the
    // speed the vehicle imposes (on the governor droop at full throttle, as at top speed).
    let w_floor = 0.5 * (s[0] + s[1]) / controller.g_max() * (1.0 + RATIO_EDGE);
    let m = v.hull.mass_kg;
    let gr = Grade::from_fraction(grade);
    let c_rr = v.resistance.c_rr_pct(speed, surface);
    let turn = v.steering.turn(&TurnInput {
        mass_kg: m,
        cos_grade: gr.cos,
        mu: surface.mu_lateral,
        c_rr_pct: c_rr,
        speed_mps: speed,
        yaw_rate_radps: omega,
    });
    let rx = v.resistance.rolling_force_n(m, speed, gr, surface)
        + Resistance::grade_force_n(m, gr)
        + v.resistance.aero_force_n(speed)
        + turn.longitudinal_drag_n;
    let diff = -2.0 * turn.yaw_moment_nm / dp.tread_m;
    let f = [0.5 * (rx - diff), 0.5 * (rx + diff)];
    let reject = if turn.lateral_skid {
        Some(Reject::Skid {
            a_y: turn.lateral_accel_mps2,
        })
    } else {
        let adh = Steering::adhesion(
            &SprocketForces {
                left_n: f[0],
                right_n: f[1],
            },
            &turn,
            surface.mu_adhesion,
        );
        (adh.left_exceeded || adh.right_exceeded).then_some(Reject::Adhesion { f })
    };
    Load {
        s,
        w_floor,
        turn_moment_nm: turn.moment_nm,
        f,
        ts: [r * f[0], r * f[1]],
        reject,
    }
}

/// The drivetrain's side of a candidate at engine base speed `w_base`: the engine speed the
/// controller settles at, the range, the strokes and the transmission's operating point.
#[derive(Debug, Clone, Copy)]
struct Drive {
    w: f64,
    /// Full-load fuelling at `w` (indicated torque), N·m.
    ind_full_nm: f64,
    range: usize,
    e: [f64; 2],
    /// The transmission's input torque, N·m.
    input_torque_nm: f64,
    /// HSU pressures, Pa.
    pressure_pa: [f64; 2],
    /// Transmission loss, W.
    loss_w: f64,
}

#[inline(always)] // compiled into the AVX solve (`solve_scan`)
fn drive(
    v: &Vehicle,
    controller: &RatioController,
    load: &Load,
    w_base: f64,
) -> Result<Drive, Reject> {
    let s = load.s;
    // The controller raises the engine target with the steer demand, and the demand (the yoke
    // for the needed differential stroke) falls as the engine speeds up: a fixed point.
    let (mut w, mut kin) = boost_fixed_point(v, controller, s, w_base)?;
    let sched = &v.schedule;
    if kin.stroke_sum() > sched.e_max + STROKE_TOLERANCE {
        // Mirror the allocation: at a range's high-speed end speed yields (the engine runs above
        // its target); at the low-speed end of range i + 1 steering yields there, but the
        // controller may hold range i with speed yielded (the upshift waits while the driver
        // steers), which is the state that can hold the turn.
        let yielding = if toward_end(&kin) {
            Some(kin.slot)
        } else {
            match kin.slot {
                RangeSlot::Forward(i) if i > 0 => Some(RangeSlot::Forward(i - 1)),
                _ => None,
            }
        };
        if let Some(slot) = yielding {
            if let Some((w_y, kin_y)) = speed_yield_point(v, slot, s, w)? {
                w = w_y;
                kin = kin_y;
            }
        }
    }
    let yoke = yoke_for(v, &kin);
    if yoke.abs() > 1.0 + STROKE_TOLERANCE {
        return Err(Reject::Yoke { yoke, d: kin.d });
    }
    let (rr, e_avg, d) = (kin.rr, kin.e_avg, kin.d);
    let e = [e_avg - d, e_avg + d];
    if e.iter().any(|x| x.abs() > sched.e_max + STROKE_TOLERANCE) {
        return Err(Reject::Strokes {
            e,
            e_max: sched.e_max,
        });
    }
    if let Some(reason) = load.reject {
        return Err(reason);
    }
    let op = v
        .transmission
        .evaluate(rr.range, w, e, load.ts)
        .ok_or(Reject::NoSolution)?;
    Ok(Drive {
        w,
        ind_full_nm: v.engine.indicated_full_load_nm(w),
        range: rr.range,
        e,
        input_torque_nm: op.input_torque_nm,
        pressure_pa: op.pressure_pa,
        loss_w: op.losses.total_w(),
    })
}

/// The candidates of one steady point: the throttle-free [`Load`], and the last [`Drive`] with
/// the base speed it was found at (neighbouring throttles whose scheduled speed lies under the
/// top-ratio floor share one base speed, and with it the whole drivetrain side).
struct Candidates<'a> {
    v: &'a Vehicle,
    controller: RatioController,
    load: Load,
    last: Cell<Option<(f64, Result<Drive, Reject>)>>,
    /// Where the engine-table lookups of the last throttle fell (neighbouring throttles of a
    /// scan or a bracket fall in the same intervals; the same bits as a full search).
    hints: LookupHints,
}

impl<'a> Candidates<'a> {
    fn new(v: &'a Vehicle, speed: f64, grade: f64, radius: f64, surface: &Surface) -> Self {
        let controller = RatioController::new(&v.transmission.control, &v.schedule);
        let load = load(v, &controller, speed, grade, radius, surface);
        Self {
            v,
            controller,
            load,
            last: Cell::new(None),
            hints: LookupHints::default(),
        }
    }

    /// The candidate at throttle `th`.
    #[inline(always)] // compiled into the AVX solve (`solve_scan`)
    fn at(&self, th: f64) -> Result<Candidate, Reject> {
        let v = self.v;
        let w_sched = v.engine.scheduled_speed_near(th, &self.hints);
        let w_base = w_sched.max(self.load.w_floor);
        let dr = match self.last.get() {
            Some((w, dr)) if w.to_bits() == w_base.to_bits() => dr,
            _ => {
                let dr = drive(v, &self.controller, &self.load, w_base);
                self.last.set(Some((w_base, dr)));
                dr
            }
        }?;
        let eng = v.engine.torque_at_full_load(
            dr.w,
            dr.ind_full_nm,
            v.engine
                .scheduled_indicated_at_near(th, w_sched, &self.hints),
        );
        let fuel = v.engine.fuel_rate_kgps(dr.w, &eng);
        Ok(Candidate {
            residual_nm: eng.net_nm - dr.input_torque_nm,
            point: Held {
                throttle: th,
                engine_radps: dr.w,
                range: dr.range,
                stroke: dr.e,
                pressure_pa: dr.pressure_pa,
                fuel_kgps: fuel,
                track_force_n: self.load.f,
                turn_moment_nm: self.load.turn_moment_nm,
                transmission_loss_w: dr.loss_w,
            },
        })
    }
}
