//! The steady-state tables of the quasi-dynamic method (source paper, Munson paragraphs): fuel
//! burn rate over speed x grade x turn curvature from straight running to the minimum radius,
//! the highest steady speed on each grade, and the highest steady speed in each turn.
//!
//! Every entry is a [`steady_point`](crate::analysis::steady::steady_point_scan): the dynamic model
//! with all accelerations zero. An entry is solved when a lap first reads it and kept for every
//! later read: the laps read the table only at capped metres (at the target, on a grade or in a
//! turn at its limit; recovering metres read the full-throttle table), so of the Munson tables'
//! 2,310 entries the eight Table 1 targets read about 650, one target about 100. The values are the
//! same bits as a table filled in advance. Curvature is tabulated rather than radius because the
//! fuel rate is smooth in `kappa = 1/R` down to straight running (`kappa = 0`), where `R` is
//! infinite. Points the vehicle cannot hold are NaN; the lap calculation never asks for them
//! because its speed is capped by the speed-on-grade and speed-in-turn tables, and at a cap it
//! falls back to an exact steady solve (see [`SteadyTables::fuel_lph`]).

use rustc_hash::FxHashMap;
use std::sync::{Mutex, OnceLock};

use serde::Serialize;

use super::axis::{trilinear_cached, Axis, CellCorners};
use crate::analysis::steady::{
    steady_fuel_rate_lph_scan, steady_point_feasible, QUASI_THROTTLE_SCAN,
};
use crate::vehicle::hull::surface::Surface;
use crate::vehicle::model::Vehicle;

/// Bisection steps of the speed limits (2^-24 of the bracket, below 0.01 km/h).
const SPEED_BISECTION_STEPS: usize = 24;
/// Highest speed searched for the limits, m/s (above any tracked vehicle's governed speed).
const SPEED_SEARCH_MAX_MPS: f64 = 25.0;
/// Lowest speed counted as moving, m/s.
const SPEED_SEARCH_MIN_MPS: f64 = 0.1;
/// Relative speed step of the fallback when an exact point sits beyond a cap.
const EDGE_BACKOFF: f64 = 0.98;
/// Fallback attempts (0.98^35 = 0.49: the caps come from level turns and straight grades, so a
/// turn on a grade can sit well beyond them).
const EDGE_BACKOFF_TRIES: usize = 35;

/// The table axes: speed (m/s), grade (rise/run), |curvature| (1/m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableAxes {
    /// Speeds, m/s.
    pub speed_mps: Axis,
    /// Grades, rise/run.
    pub grade: Axis,
    /// Absolute path curvature, 1/m (0 = straight).
    pub curvature_per_m: Axis,
}

/// How many nodes the default axes get (a few thousand steady points in all).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableResolution {
    /// Speed step, m/s.
    pub speed_step_mps: f64,
    /// Grade nodes.
    pub grades: usize,
    /// Curvature nodes, at least: a course that curves more gets more, so that no curvature
    /// cell is wider than `curvature_step_max_per_m`.
    pub curvatures: usize,
    /// Widest curvature cell, 1/m. The steering share of the fuel is a few per cent of the fuel
    /// rate and grows faster than linearly with curvature, so linear interpolation across a wide
    /// cell overstates it: a course whose tightest turn sets the axis's reach must not coarsen
    /// the cells its gentle turns fall in (docs/model.md, "Table resolution").
    pub curvature_step_max_per_m: f64,
}

impl Default for TableResolution {
    /// 0.5 m/s (1.8 km/h) speed steps, 7 grades, 11 curvatures: interpolation errors below 1 %
    /// of the fuel rate against exact steady points (tests/quasi_tables.rs). Curvature cells of
    /// at most 0.004 1/m (the Munson stand-in's own 11 nodes up to its 25.4 m switchback are
    /// 0.0039 1/m apart): the steering delta of that course is then within 0.02 points of an
    /// eight times finer axis at 15-35 km/h, and within 0.11 at 40-50 km/h (tests/quasi_tables.rs).
    fn default() -> Self {
        Self {
            speed_step_mps: 0.5,
            grades: 7,
            curvatures: 11,
            curvature_step_max_per_m: 0.004,
        }
    }
}

impl TableResolution {
    /// Curvature nodes of an axis from straight running to `k_max` (1/m, > 0): `curvatures`, or
    /// more where that would make a cell wider than `curvature_step_max_per_m`.
    pub fn curvature_nodes(&self, k_max: f64) -> usize {
        let by_step = if self.curvature_step_max_per_m > 0.0 {
            (k_max / self.curvature_step_max_per_m).ceil() as usize + 1
        } else {
            0
        };
        self.curvatures.max(by_step).max(2)
    }
}

impl TableAxes {
    /// Axes that cover speeds up to `v_max_mps`, grades `[g_min, g_max]` and curvatures up to
    /// `k_max` at resolution `res`. The grade axis always includes level road.
    pub fn covering(
        v_max_mps: f64,
        g_min: f64,
        g_max: f64,
        k_max: f64,
        res: &TableResolution,
    ) -> Self {
        let (g_lo, g_hi) = (g_min.min(0.0), g_max.max(0.0));
        let nv = ((v_max_mps / res.speed_step_mps).ceil() as usize).max(1);
        let grades = if g_hi > g_lo { res.grades.max(2) } else { 1 };
        let curvatures = if k_max > 0.0 {
            res.curvature_nodes(k_max)
        } else {
            1
        };
        Self {
            speed_mps: Axis::new(res.speed_step_mps, nv as f64 * res.speed_step_mps, nv),
            grade: Axis::new(g_lo, g_hi, grades),
            curvature_per_m: Axis::new(0.0, k_max.max(0.0), curvatures),
        }
    }

    /// These axes extended by whole node steps so that they cover grades `[g_min, g_max]` and
    /// curvatures up to `k_max` as well: every node they have stays a node, so a lap on a course
    /// the old axes covered reads the same interpolated values from the new tables. An axis
    /// of one node (a level course) grows to `res`'s node count over the new extent.
    pub fn extended(&self, g_min: f64, g_max: f64, k_max: f64, res: &TableResolution) -> Self {
        Self {
            speed_mps: self.speed_mps,
            grade: extend(self.grade, g_min, g_max, res.grades),
            curvature_per_m: extend(self.curvature_per_m, 0.0, k_max, res.curvature_nodes(k_max)),
        }
    }

    /// Number of table entries.
    pub fn len(&self) -> usize {
        self.speed_mps.n * self.grade.n * self.curvature_per_m.n
    }

    /// Whether the table is empty (never, with the constructors here).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// Counts of a table, for reports.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TableStats {
    /// Table entries (steady points).
    pub entries: usize,
    /// Entries solved so far (each when a lap first read it).
    pub computed: usize,
    /// Solved entries the vehicle cannot hold.
    pub infeasible: usize,
    /// Wall time of the build (the speed limits; the entries are solved as the laps read
    /// them), s.
    pub build_s: f64,
}

/// The exact solves of [`SteadyTables::fuel_lph`], by the bits of `(speed, grade, |k|)`.
/// FxHash (`rustc-hash`) rather than the default SipHash: far cheaper on keys of three words,
/// which are bit patterns of the lap's own inputs, not chosen by an adversary; the memo is never
/// iterated, so the hash only sets where an entry is kept, never a result.
type ExactSolves = FxHashMap<[u64; 3], Option<(f64, f64)>>;

/// Fuel-rate and speed-limit tables of one vehicle on one surface.
#[derive(Debug)]
pub struct SteadyTables {
    axes: TableAxes,
    surface: Surface,
    /// Fuel rate, L/h, `[speed][grade][curvature]`; NaN where infeasible; empty until first
    /// read.
    fuel_lph: Vec<OnceLock<f64>>,
    /// Highest steady straight speed per grade node, m/s (0 if the grade cannot be climbed).
    speed_on_grade_mps: Vec<f64>,
    /// Highest steady level speed per curvature node, m/s.
    speed_in_turn_mps: Vec<f64>,
    /// Wall time of the build, s.
    build_s: f64,
    /// Exact solves done so far. The laps at every target meet the same capped points (a cap
    /// depends on the grade and the curvature, not on the target), so each is solved once per
    /// process; the result is the same function of its inputs either way.
    exact: Mutex<ExactSolves>,
}

impl Clone for SteadyTables {
    fn clone(&self) -> Self {
        Self {
            axes: self.axes,
            surface: self.surface,
            fuel_lph: self.fuel_lph.clone(),
            speed_on_grade_mps: self.speed_on_grade_mps.clone(),
            speed_in_turn_mps: self.speed_in_turn_mps.clone(),
            build_s: self.build_s,
            exact: Mutex::new(self.exact_solves().clone()),
        }
    }
}

fn radius(k: f64) -> f64 {
    if k > 0.0 {
        1.0 / k
    } else {
        f64::INFINITY
    }
}

/// Highest speed in `(SPEED_SEARCH_MIN_MPS, SPEED_SEARCH_MAX_MPS)` for which `ok` holds
/// (0 when not even the lowest does), by bisection assuming a single change.
fn highest_speed(ok: impl Fn(f64) -> bool) -> f64 {
    if !ok(SPEED_SEARCH_MIN_MPS) {
        return 0.0;
    }
    let (mut a, mut b) = (SPEED_SEARCH_MIN_MPS, SPEED_SEARCH_MAX_MPS);
    if ok(b) {
        return b;
    }
    for _ in 0..SPEED_BISECTION_STEPS {
        let m = 0.5 * (a + b);
        if ok(m) {
            a = m;
        } else {
            b = m;
        }
    }
    a
}

impl SteadyTables {
    /// Builds the speed limits on `threads` threads (results do not depend on the count); the
    /// fuel-rate entries are solved as they are first read ([`SteadyTables::fuel_lph`]).
    pub fn build(v: &Vehicle, surface: &Surface, axes: TableAxes, threads: usize) -> Self {
        let t0 = std::time::Instant::now();
        let (ng, nk) = (axes.grade.n, axes.curvature_per_m.n);
        // The limits need only whether a point can be held, not its throttle.
        let holds = |speed: f64, grade: f64, k: f64| {
            steady_point_feasible(v, speed, grade, radius(k), surface, QUASI_THROTTLE_SCAN)
        };
        let limits = crate::parallel::map(ng + nk, threads, |i| {
            if i < ng {
                let g = axes.grade.node(i);
                highest_speed(|s| holds(s, g, 0.0))
            } else {
                let k = axes.curvature_per_m.node(i - ng);
                highest_speed(|s| holds(s, 0.0, k))
            }
        });
        Self {
            axes,
            surface: *surface,
            speed_on_grade_mps: limits[..ng].to_vec(),
            speed_in_turn_mps: limits[ng..].to_vec(),
            fuel_lph: (0..axes.len()).map(|_| OnceLock::new()).collect(),
            build_s: t0.elapsed().as_secs_f64(),
            exact: Mutex::new(FxHashMap::default()),
        }
    }

    /// Entry `i` (`[speed][grade][curvature]`, curvature fastest), solved on first read: the
    /// steady fuel rate at the nodes, L/h, NaN where the vehicle cannot hold them.
    #[inline]
    fn entry(&self, v: &Vehicle, i: usize) -> f64 {
        *self.fuel_lph[i].get_or_init(|| {
            let ax = &self.axes;
            let (ng, nk) = (ax.grade.n, ax.curvature_per_m.n);
            let (iv, rest) = (i / (ng * nk), i % (ng * nk));
            let (ig, ik) = (rest / nk, rest % nk);
            steady_fuel_rate_lph_scan(
                v,
                ax.speed_mps.node(iv),
                ax.grade.node(ig),
                radius(ax.curvature_per_m.node(ik)),
                &self.surface,
                QUASI_THROTTLE_SCAN,
            )
            .unwrap_or(f64::NAN)
        })
    }

    /// The memo of exact solves (a poisoned lock only means another thread panicked mid-insert
    /// of a complete value, so the map is still consistent).
    fn exact_solves(&self) -> std::sync::MutexGuard<'_, ExactSolves> {
        self.exact.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// The axes.
    pub fn axes(&self) -> &TableAxes {
        &self.axes
    }

    /// Entry counts so far and the build time.
    pub fn stats(&self) -> TableStats {
        let solved = self.fuel_lph.iter().filter_map(|e| e.get());
        let (computed, infeasible) =
            solved.fold((0, 0), |(n, bad), x| (n + 1, bad + usize::from(x.is_nan())));
        TableStats {
            entries: self.fuel_lph.len(),
            computed,
            infeasible,
            build_s: self.build_s,
        }
    }

    /// The surface the tables were built on.
    pub fn surface(&self) -> &Surface {
        &self.surface
    }

    /// Highest steady straight speed on `grade`, m/s (interpolated between grade nodes).
    pub fn speed_on_grade_mps(&self, grade: f64) -> f64 {
        self.axes.grade.interpolate(&self.speed_on_grade_mps, grade)
    }

    /// Highest steady level speed in a turn of curvature `|k|`, m/s (interpolated).
    pub fn speed_in_turn_mps(&self, k: f64) -> f64 {
        self.axes
            .curvature_per_m
            .interpolate(&self.speed_in_turn_mps, k.abs())
    }

    /// Highest steady speed per grade node, m/s.
    pub fn speed_on_grade_nodes_mps(&self) -> &[f64] {
        &self.speed_on_grade_mps
    }

    /// Highest steady level speed per curvature node, m/s.
    pub fn speed_in_turn_nodes_mps(&self) -> &[f64] {
        &self.speed_in_turn_mps
    }

    /// Steady fuel rate at `(speed, grade, |k|)`, L/h, the speed it holds (m/s) and whether it
    /// came from the table (`true`) or from an exact solve. Near a cap a table corner can be
    /// infeasible, and the caps (level turns, straight grades) do not know a turn on a grade;
    /// then the point is solved exactly, backing the speed off in 2 % steps until it can be
    /// held. `None` if not even half the speed can be held. `v` is the vehicle the tables were
    /// built for (exact solves are kept for the next call at the same point).
    pub fn fuel_lph(
        &self,
        v: &Vehicle,
        speed: f64,
        grade: f64,
        k: f64,
    ) -> Option<(f64, f64, bool)> {
        self.fuel_lph_in(v, speed, grade, k, &mut CellCorners::default())
    }

    /// [`SteadyTables::fuel_lph`] keeping the corners of the cell it reads in `cell` for the
    /// next call (a lap's consecutive metres mostly fall in one cell); the same values.
    pub fn fuel_lph_in(
        &self,
        v: &Vehicle,
        speed: f64,
        grade: f64,
        k: f64,
        cell: &mut CellCorners,
    ) -> Option<(f64, f64, bool)> {
        let ax = [
            &self.axes.speed_mps,
            &self.axes.grade,
            &self.axes.curvature_per_m,
        ];
        let x = [speed, grade, k.abs()];
        if let Some(f) = trilinear_cached(ax, x, |i| self.entry(v, i), cell) {
            return Some((f, speed, true));
        }
        let key = [speed.to_bits(), grade.to_bits(), k.abs().to_bits()];
        if let Some(&found) = self.exact_solves().get(&key) {
            return found.map(|(f, s)| (f, s, false));
        }
        let found = self.exact_fuel_lph(v, speed, grade, k.abs());
        self.exact_solves().insert(key, found);
        found.map(|(f, s)| (f, s, false))
    }

    /// The exact steady fuel rate near `(speed, grade, |k|)`, backing the speed off in 2 % steps
    /// until it can be held: `(L/h, m/s)`.
    fn exact_fuel_lph(&self, v: &Vehicle, speed: f64, grade: f64, k: f64) -> Option<(f64, f64)> {
        let mut s = speed;
        for _ in 0..EDGE_BACKOFF_TRIES {
            let rate = steady_fuel_rate_lph_scan(
                v,
                s,
                grade,
                radius(k),
                &self.surface,
                QUASI_THROTTLE_SCAN,
            );
            if let Some(f) = rate {
                return Some((f, s));
            }
            s *= EDGE_BACKOFF;
        }
        None
    }
}

/// `a` extended by whole steps to reach `lo` and `hi` (see [`TableAxes::extended`]).
fn extend(a: Axis, lo: f64, hi: f64, nodes: usize) -> Axis {
    let (lo, hi) = (lo.min(a.lo), hi.max(a.hi));
    if a.n < 2 || a.hi <= a.lo {
        return if hi > lo {
            Axis::new(lo, hi, nodes.max(2))
        } else {
            a
        };
    }
    let step = (a.hi - a.lo) / (a.n - 1) as f64;
    let below = ((a.lo - lo) / step).ceil().max(0.0) as usize;
    let above = ((hi - a.hi) / step).ceil().max(0.0) as usize;
    Axis::new(
        a.lo - below as f64 * step,
        a.hi + above as f64 * step,
        a.n + below + above,
    )
}
