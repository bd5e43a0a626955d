//! The quasi-dynamic lap (source paper, Munson paragraphs): the course speed at each metre is
//!
//! ```text
//! v(s) = min( v_target, v_grade(g(s)), v_turn(kappa(s)), v_recovery(s) )
//! v_recovery(s + ds)^2 = v(s)^2 + 2 a_ft(v, g) ds        (full-throttle recovery, RK2 in v^2)
//! ```
//!
//! The time per metre is `ds / v` (the mean of the two ends while accelerating), and the fuel
//! per metre is the rate times that time: the steady-table rate at `(v, g, kappa)` where the speed
//! is held, the full-throttle rate while recovering. Without steering the curvature of the whole
//! course is set to zero and everything else is the same. As in the paper the vehicle never
//! exceeds the target and slows instantly where a grade or a turn caps the speed (no braking
//! approach; it only affects the time spent, not fuel, to first order).
//!
//! Start: a *standing* lap begins at rest on the start line; a *flying* lap begins at the speed
//! the previous lap ended with (found by running the course twice). The paper does not say which
//! it used; its Table 1 without-steering average speeds fall below target by a fraction growing
//! like `V^2` (0.7 % at 15 km/h to 9.8 % at 50 km/h), which is what a standing start gives (the
//! time lost accelerating is `V / 2a` against a lap time `L / V`), so the standing lap is the
//! default for the comparison with the paper.

use serde::Serialize;

use super::axis::CellCorners;
use super::recovery::Recovery;
use super::tables::SteadyTables;
use crate::course::Course;
use crate::units::mps_to_kph;
use crate::vehicle::model::Vehicle;

/// How the lap starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// From rest on the start line.
    #[default]
    Standing,
    /// At the speed the lap ends with (a lap of a continuous run).
    Flying,
}

/// What capped the speed at a metre.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Limit {
    /// The target speed.
    Target,
    /// The highest steady speed on the grade.
    Grade,
    /// The highest steady speed in the turn.
    Turn,
    /// Full-throttle recovery (accelerating).
    Recovery,
}

/// One metre of the profile.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct ProfilePoint {
    /// Station, m.
    pub station_m: f64,
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Fuel rate, L/h.
    pub fuel_rate_lph: f64,
    /// What capped the speed.
    pub limit: Limit,
}

/// Metres spent under each limit.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct LimitShares {
    /// At the target speed, m.
    pub target_m: f64,
    /// Capped by a grade, m.
    pub grade_m: f64,
    /// Capped by a turn, m.
    pub turn_m: f64,
    /// Recovering at full throttle, m.
    pub recovery_m: f64,
}

/// One quasi-dynamic lap.
#[derive(Debug, Clone, Serialize)]
pub struct QuasiLap {
    /// Target speed, km/h.
    pub target_kph: f64,
    /// Whether the course curvature was used.
    pub steering: bool,
    /// Lap distance, m.
    pub distance_m: f64,
    /// Lap time, s.
    pub time_s: f64,
    /// Average speed, km/h.
    pub avg_speed_kph: f64,
    /// Fuel, L.
    pub fuel_l: f64,
    /// Fuel economy, L/100 km.
    pub fuel_l_per_100km: f64,
    /// Metres under each limit.
    pub limits: LimitShares,
    /// Metres whose fuel came from an exact steady solve (a table corner was infeasible).
    pub exact_points: usize,
    /// The per-metre profile (station, speed, fuel rate, limit).
    #[serde(skip)]
    pub profile: Vec<ProfilePoint>,
}

/// Why a quasi lap cannot be computed.
#[derive(Debug, thiserror::Error)]
pub enum QuasiError {
    /// The target is not a positive speed.
    #[error("the target speed must be positive, found {0} km/h")]
    BadTarget(f64),
    /// A grade the vehicle cannot climb.
    #[error("course `{course}`: at {station_m:.0} m the {grade_pct:.1} % grade cannot be climbed")]
    Unclimbable {
        /// Course name.
        course: String,
        /// Station, m.
        station_m: f64,
        /// Grade, %.
        grade_pct: f64,
    },
    /// No steady fuel rate near a capped point.
    #[error("course `{course}`: at {station_m:.0} m no steady point near {speed_kph:.1} km/h on {grade_pct:.1} % grade, radius {radius_m:.0} m")]
    NoSteadyPoint {
        /// Course name.
        course: String,
        /// Station, m.
        station_m: f64,
        /// Speed, km/h.
        speed_kph: f64,
        /// Grade, %.
        grade_pct: f64,
        /// Radius, m.
        radius_m: f64,
    },
}

/// The tables a quasi lap reads: steady points and full-throttle recovery.
#[derive(Debug, Clone)]
pub struct QuasiModel<'v> {
    /// The vehicle (for exact solves at the caps).
    pub vehicle: &'v Vehicle,
    /// Steady fuel rate and speed limits.
    pub tables: SteadyTables,
    /// Full-throttle acceleration and fuel rate.
    pub recovery: Recovery,
    /// Optional cap on the lateral acceleration in turns, m/s² (`INFINITY`: none, the paper's
    /// method, where a turn is limited only by what the steady solver finds feasible). Set it to
    /// a driver's planned limit to see how much of a dynamic lap's extra fuel is its slower turns.
    pub turn_lateral_limit_mps2: f64,
}

/// Laps the flying start runs before the measured one (the second converges: the speed at the
/// line depends only on the end of the course).
const FLYING_PASSES: usize = 2;

/// The speed limits at each sample of a course for one steering setting, m/s: the highest
/// steady speed on its grade and, with steering, in its turn (infinite without). They depend on
/// the course, the tables and the steering switch, not on the target, so a table of targets
/// computes them once per setting ([`QuasiModel::metre_limits`]).
#[derive(Debug, Clone)]
pub struct MetreLimits {
    steering: bool,
    grade_mps: Vec<f64>,
    turn_mps: Vec<f64>,
}

impl QuasiModel<'_> {
    /// The quasi-dynamic lap of `course` at `target_mps`, with or without `steering`.
    pub fn lap(
        &self,
        course: &Course,
        target_mps: f64,
        steering: bool,
        start: Start,
    ) -> Result<QuasiLap, QuasiError> {
        let limits = self.metre_limits(course, steering)?;
        self.lap_within(course, &limits, target_mps, start)
    }

    /// The speed limits of every sample of `course` with or without `steering`; an error at
    /// the first grade the vehicle cannot climb.
    pub fn metre_limits(&self, course: &Course, steering: bool) -> Result<MetreLimits, QuasiError> {
        let (st, g, k) = (
            course.stations_m(),
            course.grade(),
            course.curvature_per_m(),
        );
        let n = st.len();
        let (mut grade_mps, mut turn_mps) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for i in 0..n {
            let vg = self.tables.speed_on_grade_mps(g[i]);
            if vg <= 0.0 {
                return Err(QuasiError::Unclimbable {
                    course: course.name().to_string(),
                    station_m: st[i],
                    grade_pct: 100.0 * g[i],
                });
            }
            let vt = if steering {
                // v = sqrt(a_y / |kappa|) under the cap (INFINITY at kappa = 0 or without a cap)
                let v_cap = (self.turn_lateral_limit_mps2 / k[i].abs()).sqrt();
                self.tables.speed_in_turn_mps(k[i]).min(v_cap)
            } else {
                f64::INFINITY
            };
            grade_mps.push(vg);
            turn_mps.push(vt);
        }
        Ok(MetreLimits {
            steering,
            grade_mps,
            turn_mps,
        })
    }

    /// [`QuasiModel::lap`] within limits from [`QuasiModel::metre_limits`] for this `course`
    /// (they carry the steering setting).
    pub fn lap_within(
        &self,
        course: &Course,
        limits: &MetreLimits,
        target_mps: f64,
        start: Start,
    ) -> Result<QuasiLap, QuasiError> {
        if !(target_mps.is_finite() && target_mps > 0.0) {
            return Err(QuasiError::BadTarget(mps_to_kph(target_mps)));
        }
        let k = course.curvature_per_m();
        let steering = limits.steering;
        let kappa = |i: usize| if steering { k[i].abs() } else { 0.0 };
        // the cap at each sample
        let cap: Vec<(f64, Limit)> = limits
            .grade_mps
            .iter()
            .zip(&limits.turn_mps)
            .map(|(&vg, &vt)| {
                if target_mps <= vg.min(vt) {
                    (target_mps, Limit::Target)
                } else if vg <= vt {
                    (vg, Limit::Grade)
                } else {
                    (vt, Limit::Turn)
                }
            })
            .collect();
        let passes = match start {
            Start::Standing => 1,
            Start::Flying => FLYING_PASSES,
        };
        let mut v0 = 0.0;
        let mut out = None;
        for _ in 0..passes {
            let lap = self.pass(course, &cap, &kappa, v0, target_mps, steering)?;
            v0 = lap.profile.last().map(|p| p.speed_mps).unwrap_or(0.0);
            out = Some(lap);
        }
        Ok(out.expect("at least one pass"))
    }

    fn pass(
        &self,
        course: &Course,
        cap: &[(f64, Limit)],
        kappa: &dyn Fn(usize) -> f64,
        v_start: f64,
        target_mps: f64,
        steering: bool,
    ) -> Result<QuasiLap, QuasiError> {
        let (st, g) = (course.stations_m(), course.grade());
        let n = st.len();
        let mut profile = Vec::with_capacity(n);
        let mut v = v_start.min(cap[0].0);
        profile.push(ProfilePoint {
            station_m: st[0],
            speed_mps: v,
            fuel_rate_lph: f64::NAN,
            limit: if v < cap[0].0 {
                Limit::Recovery
            } else {
                cap[0].1
            },
        });
        let (mut time, mut fuel_l, mut exact) = (0.0, 0.0, 0usize);
        let mut shares = LimitShares::default();
        let mut cell = CellCorners::default();
        for i in 0..n - 1 {
            let ds = st[i + 1] - st[i];
            let gm = 0.5 * (g[i] + g[i + 1]);
            let rec = self.recovery.on_grade(gm);
            let a0 = rec.accel_mps2(v);
            let v_half = (v * v + a0 * ds).sqrt();
            let v_acc = (v * v + 2.0 * rec.accel_mps2(v_half) * ds).sqrt();
            let (c, lim) = cap[i + 1];
            let (v_next, limit, dt, rate) = if v_acc < c {
                let dt = 2.0 * ds / (v + v_acc);
                let rate = rec.fuel_lph(0.5 * (v + v_acc));
                (v_acc, Limit::Recovery, dt, rate)
            } else {
                let k = kappa(i + 1);
                let (rate, c, from_table) = self
                    .tables
                    .fuel_lph_in(self.vehicle, c, g[i + 1], k, &mut cell)
                    .ok_or_else(|| QuasiError::NoSteadyPoint {
                        course: course.name().to_string(),
                        station_m: st[i + 1],
                        speed_kph: mps_to_kph(c),
                        grade_pct: 100.0 * g[i + 1],
                        radius_m: if k > 0.0 { 1.0 / k } else { f64::INFINITY },
                    })?;
                if !from_table {
                    exact += 1;
                }
                // accelerating up to the cap within the metre: mean speed; otherwise held or dropped
                let dt = if c > v { 2.0 * ds / (v + c) } else { ds / c };
                (c, lim, dt, rate)
            };
            match limit {
                Limit::Target => shares.target_m += ds,
                Limit::Grade => shares.grade_m += ds,
                Limit::Turn => shares.turn_m += ds,
                Limit::Recovery => shares.recovery_m += ds,
            }
            time += dt;
            fuel_l += rate * dt / 3600.0;
            v = v_next;
            profile.push(ProfilePoint {
                station_m: st[i + 1],
                speed_mps: v,
                fuel_rate_lph: rate,
                limit,
            });
        }
        let dist = st[n - 1] - st[0];
        Ok(QuasiLap {
            target_kph: mps_to_kph(target_mps),
            steering,
            distance_m: dist,
            time_s: time,
            avg_speed_kph: mps_to_kph(dist / time),
            fuel_l,
            fuel_l_per_100km: fuel_l / (dist / 1e5),
            limits: shares,
            exact_points: exact,
            profile,
        })
    }
}
