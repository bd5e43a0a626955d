//! Speed-recovery capability: full-throttle acceleration from rest on each grade, as speed and
//! fuel rate versus time, turned into acceleration and fuel rate versus speed.
//!
//! The source paper determined "speed recovery capability ... from the full throttle acceleration
//! speed and distance vs. time profiles, corrected for gradient". Here the gradient correction is
//! not a formula applied to a level run: the dynamic model itself is run at full throttle from
//! rest on every grade node (engine, ratio controller, range shifts and all), so the rotating
//! inertias, the shift transients and the engine's torque curve enter exactly as in a lap. The
//! run gives `a(v) = dv/dt` and the fuel rate `m_f(v)` where the speed first passes each speed
//! node; between grade nodes both are interpolated linearly (grade force is linear in the grade).

use drivers::Controls;

use super::axis::Axis;
use crate::sim::run::{SimError, Simulation};
use crate::vehicle::hull::resistance::Grade;
use crate::vehicle::hull::surface::Surface;
use crate::vehicle::hull::Ground;
use crate::vehicle::model::Vehicle;

/// Longest full-throttle run, s (the vehicle is within 0.1 % of its top speed long before).
const RUN_TIMEOUT_S: f64 = 150.0;
/// The run stops once the acceleration stays below this, m/s² (the terminal speed is reached).
const TERMINAL_ACCEL_MPS2: f64 = 1e-3;
/// Time the acceleration must stay below the terminal value, s.
const TERMINAL_HOLD_S: f64 = 2.0;
/// The run also ends once no speed node has been passed for this long, s: the speed has then
/// gained less than one node step (0.25 m/s) in 20 s, a mean acceleration below 0.0125 m/s²,
/// so the nodes it has not passed lie at or above its terminal speed and stay at zero
/// acceleration either way. Without it a run whose acceleration settles slowly (on 3.6 % the
/// vehicle creeps up on its terminal speed for 120 s) or never settles below the terminal
/// value (on 9.6 % the ratio controller holds a limit cycle of about +-0.04 m/s² with a 25 s
/// period) runs to the timeout. On the embedded defaults Table 1 from runs that end here is
/// within 0.014 % of runs to the terminal acceleration or the timeout (the 50 km/h fuel;
/// `tests/quasi_tables.rs`); `quasi --json` took 216.6 M instructions against 248.6 M.
pub const NODE_WAIT_S: f64 = 20.0;
/// Integration step of the runs, s: five times 2 ms (the same AB3 integrator).
/// The runs hold full throttle and no steer; Table 1 built from 10 ms runs is within 0.01 % of
/// the one built from 2 ms runs, and from 20 ms runs within 0.07 % (step-size study in
/// `tests/quasi_tables.rs`), at a fifth of the cost of 2 ms.
pub const RUN_DT_S: f64 = 1e-2;
/// Speed-node spacing of the recovery table, m/s.
pub const SPEED_STEP_MPS: f64 = 0.25;

/// Full-throttle acceleration and fuel rate over speed x grade.
#[derive(Debug, Clone)]
pub struct Recovery {
    grades: Axis,
    speeds: Axis,
    /// Acceleration, m/s², `[grade][speed]` (0 at and above the terminal speed).
    accel_mps2: Vec<f64>,
    /// Fuel rate, L/h, `[grade][speed]`.
    fuel_lph: Vec<f64>,
    /// Terminal (highest reached) speed per grade, m/s.
    terminal_mps: Vec<f64>,
}

/// One full-throttle run from rest on `grade`: `(speed, accel, fuel L/h)` sampled where the speed
/// first passes each node of `speeds`, and the terminal speed.
fn run(
    v: &Vehicle,
    surface: &Surface,
    grade: f64,
    speeds: &Axis,
    dt_s: f64,
    node_wait_s: f64,
) -> Result<(Vec<f64>, Vec<f64>, f64), SimError> {
    let ground = Ground {
        grade: Grade::from_fraction(grade),
        surface: *surface,
    };
    let full = Controls {
        throttle: 1.0,
        brake: 0.0,
        steer: 0.0,
    };
    let lph = 3600.0 / v.engine.fuel_density_kg_per_l();
    let mut accel = vec![0.0; speeds.n];
    let mut fuel = vec![f64::NAN; speeds.n];
    let mut sim = Simulation::new(v, dt_s);
    let (mut next, mut quiet_s, mut v_max) = (0usize, 0.0, 0.0_f64);
    let mut last_node_s = 0.0;
    // fuel rate summed since the last node, L/h, and the steps summed
    let (mut tail_sum, mut tail_n) = (0.0, 0usize);
    let (mut prev_v, mut prev_a, mut prev_f) = (0.0, f64::NAN, f64::NAN);
    while sim.state.t < RUN_TIMEOUT_S && next < speeds.n {
        let s = sim.step(full, ground)?;
        let (vel, a, f) = (s.speed_mps, s.solution.accel_mps2, s.fuel_kgps * lph);
        v_max = v_max.max(vel);
        while next < speeds.n && vel >= speeds.node(next) {
            // linear between the samples either side of the node
            let node = speeds.node(next);
            let t = if vel > prev_v && prev_a.is_finite() {
                (node - prev_v) / (vel - prev_v)
            } else {
                1.0
            };
            let lerp = |p: f64, q: f64| if p.is_finite() { p + (q - p) * t } else { q };
            accel[next] = lerp(prev_a, a).max(0.0);
            fuel[next] = lerp(prev_f, f);
            next += 1;
            last_node_s = sim.state.t;
            (tail_sum, tail_n) = (0.0, 0);
        }
        tail_sum += f;
        tail_n += 1;
        (prev_v, prev_a, prev_f) = (vel, a, f);
        quiet_s = if a.abs() < TERMINAL_ACCEL_MPS2 {
            quiet_s + dt_s
        } else {
            0.0
        };
        if quiet_s > TERMINAL_HOLD_S && sim.state.t > TERMINAL_HOLD_S {
            break;
        }
        if sim.state.t - last_node_s > node_wait_s {
            break;
        }
    }
    // From rest the first sample is the fuelling dead time (no torque yet): use the next node's
    // acceleration at v = 0, or a standing lap would never leave the line.
    if speeds.n > 1 && next > 1 {
        accel[0] = accel[1];
        fuel[0] = fuel[1];
    }
    // Above the terminal speed there is no acceleration, and the fuel rate is the mean of the
    // terminal state: the steps since the last node (a limit cycle's phase at the run's last
    // step would be arbitrary).
    let tail = if tail_n > 0 {
        tail_sum / tail_n as f64
    } else {
        prev_f
    };
    for i in next..speeds.n {
        accel[i] = 0.0;
        fuel[i] = tail;
    }
    Ok((accel, fuel, v_max))
}

impl Recovery {
    /// Runs full throttle from rest on every node of `grades` (in parallel on `threads`), with
    /// speed nodes every 0.25 m/s up to `v_max_mps`.
    pub fn build(
        v: &Vehicle,
        surface: &Surface,
        grades: Axis,
        v_max_mps: f64,
        threads: usize,
    ) -> Result<Self, SimError> {
        Self::build_with_step(v, surface, grades, v_max_mps, RUN_DT_S, threads)
    }

    /// [`Recovery::build`] with integration step `dt_s` (s) for the runs.
    pub fn build_with_step(
        v: &Vehicle,
        surface: &Surface,
        grades: Axis,
        v_max_mps: f64,
        dt_s: f64,
        threads: usize,
    ) -> Result<Self, SimError> {
        Self::build_with_runs(v, surface, grades, v_max_mps, dt_s, NODE_WAIT_S, threads)
    }

    /// [`Recovery::build_with_step`] with the runs ending once no speed node has been passed
    /// for `node_wait_s` (s; [`NODE_WAIT_S`] by default, `f64::INFINITY` for runs that end
    /// only at the terminal acceleration or the timeout).
    pub fn build_with_runs(
        v: &Vehicle,
        surface: &Surface,
        grades: Axis,
        v_max_mps: f64,
        dt_s: f64,
        node_wait_s: f64,
        threads: usize,
    ) -> Result<Self, SimError> {
        let n = ((v_max_mps / SPEED_STEP_MPS).ceil() as usize + 1).max(2);
        let speeds = Axis::new(0.0, (n - 1) as f64 * SPEED_STEP_MPS, n);
        let runs = crate::parallel::map(grades.n, threads, |i| {
            run(v, surface, grades.node(i), &speeds, dt_s, node_wait_s)
        });
        let (mut accel, mut fuel, mut terminal) = (Vec::new(), Vec::new(), Vec::new());
        for r in runs {
            let (a, f, t) = r?;
            accel.extend(a);
            fuel.extend(f);
            terminal.push(t);
        }
        Ok(Self {
            grades,
            speeds,
            accel_mps2: accel,
            fuel_lph: fuel,
            terminal_mps: terminal,
        })
    }

    /// The table on `grade`: the grade's cell located once for several speeds.
    #[inline]
    pub fn on_grade(&self, grade: f64) -> OnGrade<'_> {
        let (ig, tg) = self.grades.locate(grade);
        OnGrade {
            recovery: self,
            ig,
            tg,
        }
    }

    /// Full-throttle acceleration at `speed` on `grade`, m/s² (never negative).
    pub fn accel_mps2(&self, speed: f64, grade: f64) -> f64 {
        self.on_grade(grade).accel_mps2(speed)
    }

    /// Full-throttle fuel rate at `speed` on `grade`, L/h.
    pub fn fuel_lph(&self, speed: f64, grade: f64) -> f64 {
        self.on_grade(grade).fuel_lph(speed)
    }

    /// The highest speed node, m/s (at least the `v_max_mps` it was built for; building again
    /// with it gives the same speed nodes).
    pub fn speed_span_mps(&self) -> f64 {
        self.speeds.hi
    }

    /// Highest speed each grade node's run reached, m/s.
    pub fn terminal_mps(&self) -> &[f64] {
        &self.terminal_mps
    }
}

/// The recovery table on one grade ([`Recovery::on_grade`]): bilinear in speed and grade.
#[derive(Debug, Clone, Copy)]
pub struct OnGrade<'r> {
    recovery: &'r Recovery,
    ig: usize,
    tg: f64,
}

impl OnGrade<'_> {
    #[inline]
    fn bilinear(&self, table: &[f64], speed: f64) -> f64 {
        let r = self.recovery;
        let n = r.speeds.n;
        // Axis::interpolate on each row, with the speed cell located once for both rows
        let (is, ts) = r.speeds.locate(speed);
        // `is + 1 < n` when `n > 1` (`locate`), so the pair lies in row `i`
        let row = |i: usize| {
            if n == 1 {
                table[i]
            } else {
                let k = i * n + is;
                table[k] * (1.0 - ts) + table[k + 1] * ts
            }
        };
        if r.grades.n == 1 {
            row(0)
        } else {
            row(self.ig) * (1.0 - self.tg) + row(self.ig + 1) * self.tg
        }
    }

    /// Full-throttle acceleration at `speed`, m/s² (never negative).
    #[inline]
    pub fn accel_mps2(&self, speed: f64) -> f64 {
        self.bilinear(&self.recovery.accel_mps2, speed).max(0.0)
    }

    /// Full-throttle fuel rate at `speed`, L/h.
    #[inline]
    pub fn fuel_lph(&self, speed: f64) -> f64 {
        self.bilinear(&self.recovery.fuel_lph, speed)
    }
}
