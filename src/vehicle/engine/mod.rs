//! The engine: Cummins VTA-903T (600 gross hp at 2600 rpm) on its command schedule.
//!
//! Sources (docs/sources.md): the rating [@vta903-rating]; fan and accessories
//! [@est-accessory-share]; torque curve [@est-full-load-curve], idle [@est-idle], BSFC targets
//! [@est-bsfc-targets], inertia [@est-engine-inertia]; command schedule [@est-command-schedule];
//! the source paper [@paper-command-schedule]: "The engine is modeled using lookup tables for torque and fuel
//! consumption vs. speed when operating on the Command Schedule … enforced by the transmission
//! controller in response to the driver throttle".
//!
//! # Model
//!
//! Torques are about the crankshaft at speed `ω` (rad/s), `n` = the same speed in rpm.
//!
//! * **Friction (motoring) torque** (Chen–Flynn-like, estimate [@est-engine-friction]): `T_fric(n) = f0 + f2·n²`.
//! * **Full-load brake torque** `T_full(n)`: the [@est-full-load-curve] table, linear between breakpoints, end
//!   value held below the first breakpoint. The table ends at high idle with `T_full = 0`
//!   (governor droop 2600 → 2850 rpm).
//! * **Fuelling is expressed as indicated torque** `T_ind ≥ 0` (what the burnt fuel produces
//!   before friction). The full-load fuelling is `T_ind,full(n) = T_full(n) + T_fric(n)`; past high
//!   idle the governor's droop line (the table's last segment, in indicated torque) is continued
//!   until the fuelling reaches zero at the *fuel-cut speed*; below `stall_rpm` there is no fuel.
//! * **Throttle.** The throttle `θ ∈ [0, 1]` sets the scheduled speed `n_cmd(θ)` ([@est-command-schedule]) and a
//!   fuelling `T_ind,sched(θ) = φ(θ)·T_ind,full(n_cmd(θ))`, with `φ` the schedule's
//!   `fuelling_fraction` table. The transmission controller holds `n = n_cmd`, where the engine
//!   delivers the scheduled brake torque `T_sched(θ) = T_ind,sched(θ) − T_fric(n_cmd)`. With
//!   `φ(0) = 0` the first few percent of throttle (≈ 2.5 % with the default file) fuel less than
//!   the friction at `n_cmd`, so `T_sched` is slightly negative there: a small dead band, the
//!   price of a closed throttle meaning overrun fuel cut.
//! * **Idle governor** (droop): `T_ind,idle(n) = T_ind,full(n)·clamp((n_idle − n)/Δn_idle, 0, 1)`,
//!   full fuel at `n ≤ n_idle − Δn_idle`, none at `n_idle`, so the engine holds just below idle
//!   against its friction, fan and accessories.
//! * **Stall**: below `stall_rpm` nothing fires (`T_ind = 0`), a deliberate step: reaching it
//!   ends a run (an engine stall is a diagnosed failure, not a state to integrate through).
//! * **Fuelling at actual speed**: `T_ind = min(T_ind,full(n), max(T_ind,sched(θ), T_ind,idle(n)))`.
//!   Brake (gross) torque `T_gross = T_ind − T_fric`: positive when fuelled above friction,
//!   `−T_fric` when the fuel is cut (the engine is motored and absorbs its friction).
//! * **Fan and accessories**: `P_fan = P_fan,ref·(n/n_ref)³`, so `T_fan = P_fan/ω`; a constant
//!   accessory power `P_acc`, `T_acc = P_acc/max(ω, ω_idle)` (constant torque below idle, so it
//!   does not diverge as the engine slows). Net torque to the transmission
//!   `T_net = T_gross − T_fan − T_acc`.
//! * **Fuel** (Willans-type, estimate [@est-indicated-efficiency]): indicated efficiency
//!   `η_ind(n) = η_peak − c·((n − n_best)/Δn)²`; fuel power `P_fuel = T_ind·ω/η_ind(n)`; mass rate
//!   `ṁ = P_fuel/LHV`; volume rate `ṁ/ρ_fuel`.
//!
//! ## Why the `min` is taken on indicated torque
//!
//! The simpler form `T_gross = min(T_sched(θ), T_full(n))` with "fuelled while `T_gross > 0`,
//! motored (`−T_fric`) at zero" makes the net torque jump by `T_fric` (~160–270 N·m) whenever the
//! brake torque reaches zero (closed throttle, high idle, the idle set point). Fuelling expressed
//! as indicated torque reaches zero continuously instead, and at the schedule point `n = n_cmd` the
//! two forms agree exactly (`T_gross = T_sched(θ)`). Off the schedule point the fuel per cycle is
//! held (a fuel-rack model) rather than the brake torque; the two differ by
//! `T_fric(n_cmd) − T_fric(n)`.
//!
//! ## Energy audit (exact identities, tested)
//!
//! `P_fuel·η_ind = T_ind·ω`, `T_ind = T_gross + T_fric`, `T_gross = T_net + T_fan + T_acc`.

pub mod fuel_response;
pub mod spec;
pub mod table;

pub use spec::{AccessorySpec, EngineSpec, FrictionSpec, FuelSpec, FullLoadSpec, ScheduleSpec};

use std::cell::Cell;

use crate::units::RADPS_PER_RPM;
use crate::validate::{Checker, SpecError};
use table::Table1;

/// Grams per kilogram (BSFC is quoted in g/kWh).
const G_PER_KG: f64 = 1000.0;
/// Seconds per hour (L/h, g/kWh).
const S_PER_H: f64 = 3600.0;
/// Watts per kilowatt (g/kWh).
const W_PER_KW: f64 = 1000.0;

/// Every torque of one engine evaluation, N·m about the crankshaft.
///
/// Identities (exact): `indicated_nm = gross_nm + friction_nm`,
/// `gross_nm = net_nm + fan_nm + accessory_nm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EngineTorque {
    /// Brake torque before fan and accessories; `−friction_nm` when the fuel is cut.
    pub gross_nm: f64,
    /// Internal friction at this speed: covered by the fuel when fuelled, absorbed from the
    /// transmission when motored.
    pub friction_nm: f64,
    /// Constant-power accessory torque.
    pub accessory_nm: f64,
    /// Cooling fan torque.
    pub fan_nm: f64,
    /// Torque delivered to the transmission input (negative when motored).
    pub net_nm: f64,
    /// Indicated torque, the fuelling (≥ 0).
    pub indicated_nm: f64,
    /// True when fuel is being burnt (`indicated_nm > 0`).
    pub fuelled: bool,
}

/// Where one simulation's engine-table lookups fell last (see [`Table1::eval_near`]): each
/// step's arguments are close to the last step's, so they usually fall in the same interval.
#[derive(Debug, Clone, Default)]
pub struct LookupHints {
    /// The full-load table at the engine speed.
    pub full_load: Cell<usize>,
    /// The schedule's speed table at the fuelling throttle.
    pub sched_speed: Cell<usize>,
    /// The schedule's fuelling fraction at the fuelling throttle.
    pub sched_fraction: Cell<usize>,
    /// The full-load table at the scheduled speed.
    pub sched_full_load: Cell<usize>,
}

/// The runtime engine: the spec converted to rad/s and tables, ready for per-step use.
#[derive(Debug, Clone)]
pub struct Engine {
    full_load: Table1,
    sched_speed: Table1,
    sched_fraction: Table1,
    f0_nm: f64,
    f2_nm_per_radps2: f64,
    w_stall: f64,
    w_idle: f64,
    w_idle_droop: f64,
    w_rated: f64,
    w_high_idle: f64,
    w_cut: f64,
    ind_high_idle_nm: f64,
    droop_slope_nm_per_radps: f64,
    eta_peak: f64,
    eta_curv: f64,
    w_best: f64,
    w_width: f64,
    lhv_j_per_kg: f64,
    density_kg_per_l: f64,
    fan_coeff: f64,
    acc_power_w: f64,
    inertia_kgm2: f64,
    trans_inertia_kgm2: f64,
    max_power_w: f64,
}

impl Engine {
    /// Validates `spec` (errors named under `c`, the `[engine]` checker) and builds the engine.
    pub fn from_spec(spec: &EngineSpec, c: &Checker) -> Result<Self, SpecError> {
        spec.validate(c)?;
        let to_w = |v: &Vec<f64>| v.iter().map(|n| n * RADPS_PER_RPM).collect::<Vec<_>>();
        let table_err = |key: &str| c.error(key, "table could not be built (invalid breakpoints)");
        let full_load = Table1::new(
            to_w(&spec.full_load.speed_rpm),
            spec.full_load.torque_nm.clone(),
        )
        .ok_or_else(|| table_err("full_load"))?;
        let sched_speed = Table1::new(
            spec.schedule.throttle.clone(),
            to_w(&spec.schedule.speed_rpm),
        )
        .ok_or_else(|| table_err("schedule.speed_rpm"))?;
        let sched_fraction = Table1::new(
            spec.schedule.throttle.clone(),
            spec.schedule.fuelling_fraction.clone(),
        )
        .ok_or_else(|| table_err("schedule.fuelling_fraction"))?;

        let f2_nm_per_radps2 = spec.friction.f2_nm_per_rpm2 / (RADPS_PER_RPM * RADPS_PER_RPM);
        let n = spec.full_load.speed_rpm.len();
        let ws = full_load.xs();
        let ts = full_load.ys();
        let fric = |w: f64| spec.friction.f0_nm + f2_nm_per_radps2 * w * w;
        let (w_prev, w_high_idle) = (ws[n - 2], ws[n - 1]);
        let ind_prev = ts[n - 2] + fric(w_prev);
        let ind_high_idle_nm = ts[n - 1] + fric(w_high_idle);
        let droop_slope = (ind_high_idle_nm - ind_prev) / (w_high_idle - w_prev);
        let w_cut = w_high_idle + ind_high_idle_nm / (-droop_slope);

        // Maximum of P = T·ω over the piecewise-linear curve: at a breakpoint or at the vertex
        // of a falling segment's parabola.
        let mut max_power_w = 0.0_f64;
        for i in 0..n {
            max_power_w = max_power_w.max(ts[i] * ws[i]);
            if i + 1 < n {
                let k = (ts[i + 1] - ts[i]) / (ws[i + 1] - ws[i]);
                if k < 0.0 {
                    let w_v = -(ts[i] - k * ws[i]) / (2.0 * k);
                    if w_v > ws[i] && w_v < ws[i + 1] {
                        max_power_w = max_power_w.max(full_load.eval(w_v) * w_v);
                    }
                }
            }
        }

        let acc = &spec.accessories;
        let w_fan_ref = acc.fan_reference_rpm * RADPS_PER_RPM;
        Ok(Self {
            full_load,
            sched_speed,
            sched_fraction,
            f0_nm: spec.friction.f0_nm,
            f2_nm_per_radps2,
            w_stall: spec.stall_rpm * RADPS_PER_RPM,
            w_idle: spec.idle_rpm * RADPS_PER_RPM,
            w_idle_droop: spec.idle_droop_rpm * RADPS_PER_RPM,
            w_rated: spec.rated_rpm * RADPS_PER_RPM,
            w_high_idle,
            w_cut,
            ind_high_idle_nm,
            droop_slope_nm_per_radps: droop_slope,
            eta_peak: spec.fuel.eta_peak,
            eta_curv: spec.fuel.curvature,
            w_best: spec.fuel.best_rpm * RADPS_PER_RPM,
            w_width: spec.fuel.width_rpm * RADPS_PER_RPM,
            lhv_j_per_kg: spec.fuel.lhv_j_per_kg,
            density_kg_per_l: spec.fuel.density_kg_per_l,
            // T_fan = P_ref·(ω/ω_ref)³/ω = (P_ref/ω_ref³)·ω²
            fan_coeff: acc.fan_power_w / (w_fan_ref * w_fan_ref * w_fan_ref),
            acc_power_w: acc.constant_power_w,
            inertia_kgm2: spec.inertia_kgm2,
            trans_inertia_kgm2: spec.transmission_input_inertia_kgm2,
            max_power_w,
        })
    }

    /// Low idle speed, rad/s.
    pub fn idle_speed_radps(&self) -> f64 {
        self.w_idle
    }
    /// Rated speed, rad/s.
    pub fn rated_speed_radps(&self) -> f64 {
        self.w_rated
    }
    /// High idle (no-load governed) speed, rad/s: the last full-load breakpoint.
    pub fn high_idle_speed_radps(&self) -> f64 {
        self.w_high_idle
    }
    /// Speed above which no fuel is injected (droop line continued past high idle), rad/s.
    pub fn fuel_cut_speed_radps(&self) -> f64 {
        self.w_cut
    }
    /// Speed below which the engine does not fire (stalled), rad/s.
    pub fn stall_speed_radps(&self) -> f64 {
        self.w_stall
    }
    /// Crankshaft, flywheel and damper inertia, kg·m².
    pub fn inertia_kgm2(&self) -> f64 {
        self.inertia_kgm2
    }
    /// Transmission input inertia reflected to the crankshaft, kg·m².
    pub fn transmission_input_inertia_kgm2(&self) -> f64 {
        self.trans_inertia_kgm2
    }
    /// Engine plus reflected transmission input inertia, kg·m².
    pub fn total_inertia_kgm2(&self) -> f64 {
        self.inertia_kgm2 + self.trans_inertia_kgm2
    }
    /// Maximum gross brake power on the full-load curve, W.
    pub fn max_power_w(&self) -> f64 {
        self.max_power_w
    }
    /// Fuel lower heating value, J/kg.
    pub fn lhv_j_per_kg(&self) -> f64 {
        self.lhv_j_per_kg
    }
    /// Fuel density, kg/L.
    pub fn fuel_density_kg_per_l(&self) -> f64 {
        self.density_kg_per_l
    }

    /// A speed argument made safe: negative or NaN speeds count as standstill.
    #[inline]
    fn clamp_speed(w_radps: f64) -> f64 {
        if w_radps > 0.0 {
            w_radps
        } else {
            0.0
        }
    }

    /// A throttle argument made safe: clamped to [0, 1], NaN counts as closed.
    #[inline]
    fn clamp_throttle(throttle: f64) -> f64 {
        if throttle > 0.0 {
            throttle.min(1.0)
        } else {
            0.0
        }
    }

    /// Scheduled engine speed `n_cmd(θ)` ([@est-command-schedule]), rad/s.
    #[inline(always)] // compiled into the AVX step and the AVX steady solve
    pub fn scheduled_speed_radps(&self, throttle: f64) -> f64 {
        self.sched_speed.eval(Self::clamp_throttle(throttle))
    }

    /// Fuelling on the schedule, `T_ind,sched(θ) = φ(θ)·T_ind,full(n_cmd(θ))`, N·m.
    #[inline]
    pub fn scheduled_indicated_nm(&self, throttle: f64) -> f64 {
        let th = Self::clamp_throttle(throttle);
        self.sched_fraction.eval(th) * self.indicated_full_load_nm(self.sched_speed.eval(th))
    }

    /// [`Engine::scheduled_indicated_nm`] with the scheduled speed
    /// `w_sched = scheduled_speed_radps(throttle)` already known, N·m.
    #[inline]
    pub fn scheduled_indicated_at_nm(&self, throttle: f64, w_sched_radps: f64) -> f64 {
        self.sched_fraction.eval(Self::clamp_throttle(throttle))
            * self.indicated_full_load_nm(w_sched_radps)
    }

    /// Gross brake torque at the schedule point, `T_sched(θ) = T_ind,sched(θ) − T_fric(n_cmd)`,
    /// N·m: what the engine delivers (before fan and accessories) while the transmission
    /// controller holds it at `n_cmd(θ)`.
    #[inline]
    pub fn scheduled_torque_nm(&self, throttle: f64) -> f64 {
        let w = self.scheduled_speed_radps(throttle);
        self.scheduled_indicated_nm(throttle) - self.friction_torque_nm(w)
    }

    /// Motoring (friction) torque `T_fric = f0 + f2·n²`, N·m.
    #[inline]
    pub fn friction_torque_nm(&self, w_radps: f64) -> f64 {
        let w = Self::clamp_speed(w_radps);
        self.f0_nm + self.f2_nm_per_radps2 * w * w
    }

    /// Cooling fan torque `P_fan,ref·(ω/ω_ref)³/ω`, N·m.
    #[inline]
    pub fn fan_torque_nm(&self, w_radps: f64) -> f64 {
        let w = Self::clamp_speed(w_radps);
        self.fan_coeff * w * w
    }

    /// Constant-power accessory torque `P_acc/max(ω, ω_idle)`, N·m.
    #[inline]
    pub fn accessory_torque_nm(&self, w_radps: f64) -> f64 {
        self.acc_power_w / Self::clamp_speed(w_radps).max(self.w_idle)
    }

    /// Full-load fuelling as indicated torque, N·m: `T_full + T_fric` from stall to high idle,
    /// the droop line continued to zero at the fuel-cut speed, zero below stall.
    #[inline]
    pub fn indicated_full_load_nm(&self, w_radps: f64) -> f64 {
        self.indicated_full_load_with(w_radps, None)
    }

    /// [`Engine::indicated_full_load_nm`] with the full-load table read from the interval
    /// `hint` holds when there is one (the same bits). A constant `None` or `Some` at the call
    /// folds the branch away; a closure instead, large as the step is, was called out of line.
    #[inline(always)] // compiled into the AVX step and the AVX steady solve
    fn indicated_full_load_with(&self, w_radps: f64, hint: Option<&std::cell::Cell<usize>>) -> f64 {
        let w = Self::clamp_speed(w_radps);
        if w < self.w_stall {
            0.0
        } else if w <= self.w_high_idle {
            let full = match hint {
                Some(h) => self.full_load.eval_near(w, h),
                None => self.full_load.eval(w),
            };
            full + self.friction_torque_nm(w)
        } else {
            self.droop_indicated_nm(w)
        }
    }

    /// The droop line's indicated torque above high idle, N·m (zero from the fuel-cut speed).
    #[inline(always)]
    fn droop_indicated_nm(&self, w: f64) -> f64 {
        (self.ind_high_idle_nm + self.droop_slope_nm_per_radps * (w - self.w_high_idle)).max(0.0)
    }

    /// Maximum gross brake torque at `w`, N·m: the table from stall to high idle, negative past
    /// high idle (down to `−T_fric` at fuel cut) and `−T_fric` below stall.
    #[inline]
    pub fn full_load_torque_nm(&self, w_radps: f64) -> f64 {
        self.indicated_full_load_nm(w_radps) - self.friction_torque_nm(w_radps)
    }

    /// Indicated efficiency `η_ind(n) = η_peak − c·((n − n_best)/Δn)²`.
    #[inline]
    pub fn indicated_efficiency(&self, w_radps: f64) -> f64 {
        let x = (Self::clamp_speed(w_radps) - self.w_best) / self.w_width;
        self.eta_peak - self.eta_curv * x * x
    }

    /// Every torque at speed `w_radps` and throttle `throttle` (see the module docs).
    #[inline]
    pub fn torque(&self, w_radps: f64, throttle: f64) -> EngineTorque {
        self.torque_at(w_radps, self.scheduled_indicated_nm(throttle))
    }

    /// [`Engine::torque`] with the schedule's fuelling `scheduled_indicated_nm(throttle)` already
    /// known (a caller that sees the same throttle on many steps looks it up once).
    #[inline]
    pub fn torque_at(&self, w_radps: f64, scheduled_indicated_nm: f64) -> EngineTorque {
        self.torque_at_full_load(
            w_radps,
            self.indicated_full_load_nm(w_radps),
            scheduled_indicated_nm,
        )
    }

    /// [`Engine::torque_at`] with the full-load fuelling at `w_radps`,
    /// `indicated_full_load_nm(w_radps)`, already known (a search at one engine speed over
    /// many throttles looks it up once).
    #[inline]
    pub fn torque_at_full_load(
        &self,
        w_radps: f64,
        ind_full: f64,
        scheduled_indicated_nm: f64,
    ) -> EngineTorque {
        let w = Self::clamp_speed(w_radps);
        let idle_share = ((self.w_idle - w) / self.w_idle_droop).clamp(0.0, 1.0);
        let ind_idle = ind_full * idle_share;
        let indicated_nm = ind_full.min(scheduled_indicated_nm.max(ind_idle));
        let friction_nm = self.friction_torque_nm(w);
        let fan_nm = self.fan_torque_nm(w);
        let accessory_nm = self.accessory_torque_nm(w);
        let gross_nm = indicated_nm - friction_nm;
        EngineTorque {
            gross_nm,
            friction_nm,
            accessory_nm,
            fan_nm,
            net_nm: gross_nm - fan_nm - accessory_nm,
            indicated_nm,
            fuelled: indicated_nm > 0.0,
        }
    }

    /// [`Engine::scheduled_indicated_nm`] with the tables read from the intervals `hints` holds
    /// (and left on the ones the arguments fell in): the same bits, without the searches while
    /// the throttle moves little from step to step.
    #[inline(always)] // compiled into the AVX step and the AVX steady solve
    pub fn scheduled_indicated_near(&self, throttle: f64, hints: &LookupHints) -> f64 {
        let w_sched = self.scheduled_speed_near(throttle, hints);
        self.scheduled_indicated_at_near(throttle, w_sched, hints)
    }

    /// [`Engine::scheduled_speed_radps`] with the schedule's speed table read from the interval
    /// `hints` holds (and left on the one the throttle fell in): the same bits.
    #[inline]
    pub fn scheduled_speed_near(&self, throttle: f64, hints: &LookupHints) -> f64 {
        self.sched_speed
            .eval_near(Self::clamp_throttle(throttle), &hints.sched_speed)
    }

    /// [`Engine::scheduled_indicated_at_nm`] with the tables read from the intervals `hints`
    /// holds (and left on the ones the arguments fell in): the same bits.
    #[inline(always)] // compiled into the AVX step and the AVX steady solve
    pub fn scheduled_indicated_at_near(
        &self,
        throttle: f64,
        w_sched_radps: f64,
        hints: &LookupHints,
    ) -> f64 {
        self.sched_fraction
            .eval_near(Self::clamp_throttle(throttle), &hints.sched_fraction)
            * self.indicated_full_load_with(w_sched_radps, Some(&hints.sched_full_load))
    }

    /// [`Engine::torque_at`] with the full-load table read from the interval `hints` holds: the
    /// same bits, without the search while the engine speed stays in one interval.
    #[inline(always)] // compiled into the AVX step and the AVX steady solve
    pub fn torque_near(
        &self,
        w_radps: f64,
        scheduled_indicated_nm: f64,
        hints: &LookupHints,
    ) -> EngineTorque {
        let ind_full = self.indicated_full_load_with(w_radps, Some(&hints.full_load));
        self.torque_at_full_load(w_radps, ind_full, scheduled_indicated_nm)
    }

    /// Fuel mass rate `ṁ = T_ind·ω/(η_ind·LHV)`, kg/s (never negative).
    #[inline]
    pub fn fuel_rate_kgps(&self, w_radps: f64, t: &EngineTorque) -> f64 {
        self.fuel_power_w(w_radps, t) / self.lhv_j_per_kg
    }

    /// Fuel (chemical) power `T_ind·ω/η_ind`, W (never negative).
    #[inline]
    pub fn fuel_power_w(&self, w_radps: f64, t: &EngineTorque) -> f64 {
        let w = Self::clamp_speed(w_radps);
        let p_ind = t.indicated_nm * w;
        if p_ind > 0.0 {
            p_ind / self.indicated_efficiency(w)
        } else {
            0.0
        }
    }

    /// Fuel volume rate, L/h.
    #[inline]
    pub fn fuel_lph(&self, w_radps: f64, t: &EngineTorque) -> f64 {
        self.fuel_rate_kgps(w_radps, t) / self.density_kg_per_l * S_PER_H
    }

    /// Brake-specific fuel consumption at speed `w_radps` and gross brake torque
    /// `gross_nm`, g/kWh: `ṁ/(T_gross·ω)` with `T_ind = T_gross + T_fric`. `None` when the brake
    /// power is not positive or the engine cannot be fuelled at that speed (below stall, past
    /// fuel cut). The full-load limit is not applied: this evaluates the fuel map anywhere.
    pub fn bsfc_g_per_kwh(&self, w_radps: f64, gross_nm: f64) -> Option<f64> {
        let w = Self::clamp_speed(w_radps);
        let p_brake_w = gross_nm * w;
        if p_brake_w.is_nan() || p_brake_w <= 0.0 || w < self.w_stall || w > self.w_cut {
            return None;
        }
        let friction_nm = self.friction_torque_nm(w);
        let t = EngineTorque {
            gross_nm,
            friction_nm,
            accessory_nm: 0.0,
            fan_nm: 0.0,
            net_nm: gross_nm,
            indicated_nm: gross_nm + friction_nm,
            fuelled: true,
        };
        Some(self.fuel_rate_kgps(w, &t) * G_PER_KG * S_PER_H / (p_brake_w / W_PER_KW))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{radps_to_rpm, rpm_to_radps};
    use crate::vehicle::parts_spec::PlantPartsSpec;

    fn spec() -> EngineSpec {
        PlantPartsSpec::embedded_default().unwrap().engine
    }

    fn engine() -> Engine {
        Engine::from_spec(&spec(), &Checker::new("test").sub("engine")).unwrap()
    }

    #[test]
    fn full_load_table_is_interpolated_linearly() {
        let e = engine();
        let s = spec();
        for (&n, &t) in s.full_load.speed_rpm.iter().zip(&s.full_load.torque_nm) {
            if n >= s.stall_rpm {
                assert!(
                    (e.full_load_torque_nm(rpm_to_radps(n)) - t).abs() < 1e-9,
                    "{n}"
                );
            }
        }
        // [@est-full-load-curve]: 1800 → 1880, 2000 → 1890; midpoint 1900 → 1885.
        assert!((e.full_load_torque_nm(rpm_to_radps(1900.0)) - 1885.0).abs() < 1e-9);
        // governor droop: 800 at 2750, 0 at 2850, half-way 400 at 2800.
        assert!((e.full_load_torque_nm(rpm_to_radps(2800.0)) - 400.0).abs() < 1e-9);
        // Rated point: 1642 N·m at 2600 rpm → 447 kW (600 hp), the curve's maximum.
        assert!((e.max_power_w() - 1642.0 * rpm_to_radps(2600.0)).abs() < 1e-6);
        assert!((e.max_power_w() / 1000.0 - 447.1).abs() < 0.1);
    }

    #[test]
    fn schedule_is_monotone_in_speed_and_power() {
        let e = engine();
        assert!((radps_to_rpm(e.scheduled_speed_radps(0.0)) - 750.0).abs() < 1e-9);
        assert!((radps_to_rpm(e.scheduled_speed_radps(0.3)) - 1600.0).abs() < 1e-9);
        assert!((radps_to_rpm(e.scheduled_speed_radps(1.0)) - 2600.0).abs() < 1e-9);
        // Full throttle delivers rated torque at rated speed.
        assert!((e.scheduled_torque_nm(1.0) - 1642.0).abs() < 1e-9);
        // Speed and brake power rise with throttle (the throttle is a power demand). Torque
        // need not: above 70 % the schedule follows the falling full-load curve to rated.
        let (mut w0, mut p0) = (f64::MIN, f64::MIN);
        for i in 0..=1000 {
            let th = i as f64 / 1000.0;
            let w = e.scheduled_speed_radps(th);
            let t = e.scheduled_torque_nm(th);
            let p = t * w;
            assert!(w > w0 && p >= p0, "θ = {th}: {w} {t} {p}");
            (w0, p0) = (w, p);
            // The schedule never asks for more than full load at n_cmd.
            assert!(t <= e.full_load_torque_nm(w) + 1e-9);
        }
        // Out-of-range throttles are clamped, NaN is closed.
        assert_eq!(e.scheduled_speed_radps(2.0), e.scheduled_speed_radps(1.0));
        assert_eq!(e.scheduled_speed_radps(f64::NAN), e.idle_speed_radps());
    }

    #[test]
    fn on_the_schedule_the_engine_delivers_the_scheduled_torque() {
        let e = engine();
        for th in [0.1, 0.3, 0.5, 0.7, 0.85, 1.0] {
            let w = e.scheduled_speed_radps(th);
            let t = e.torque(w, th);
            assert!(
                (t.gross_nm - e.scheduled_torque_nm(th)).abs() < 1e-9,
                "θ = {th}"
            );
            assert!(t.fuelled);
        }
    }

    #[test]
    fn scheduled_brake_fractions_are_the_intended_ones() {
        // The fuelling fractions in the TOML were chosen so the brake torque at n_cmd is
        // 0.50/0.75/0.90/0.97/1.00 of full load at 10/30/50/70/100 % (see the TOML comment).
        let e = engine();
        for (th, frac) in [
            (0.1, 0.50),
            (0.3, 0.75),
            (0.5, 0.90),
            (0.7, 0.97),
            (1.0, 1.0),
        ] {
            let w = e.scheduled_speed_radps(th);
            let got = e.scheduled_torque_nm(th) / e.full_load_torque_nm(w);
            assert!((got - frac).abs() < 0.01, "θ = {th}: {got}");
        }
    }

    #[test]
    fn governors_cut_fuel_above_high_idle_and_give_full_load_below_idle_droop() {
        let e = engine();
        let s = spec();
        // High idle: zero brake torque at full throttle; past the fuel cut no fuel at all.
        let hi = e.torque(e.high_idle_speed_radps(), 1.0);
        assert!(hi.gross_nm.abs() < 1e-9 && hi.fuelled);
        assert!(e.fuel_cut_speed_radps() > e.high_idle_speed_radps());
        let over = e.torque(e.fuel_cut_speed_radps() + 1.0, 1.0);
        assert!(!over.fuelled && over.indicated_nm == 0.0);
        assert_eq!(over.gross_nm, -over.friction_nm);
        // Between high idle and fuel cut the brake torque is negative but fuelling positive.
        let mid = 0.5 * (e.high_idle_speed_radps() + e.fuel_cut_speed_radps());
        let t = e.torque(mid, 1.0);
        assert!(t.gross_nm < 0.0 && t.fuelled);
        // Closed throttle above idle: fuel cut, engine braking with its friction.
        let t = e.torque(rpm_to_radps(1500.0), 0.0);
        assert!(!t.fuelled && t.gross_nm == -t.friction_nm && t.net_nm < t.gross_nm);
        // At or below idle − droop: full load even with the throttle closed.
        let w = rpm_to_radps(s.idle_rpm - s.idle_droop_rpm);
        let t = e.torque(w, 0.0);
        assert!((t.gross_nm - e.full_load_torque_nm(w)).abs() < 1e-9);
        let t = e.torque(rpm_to_radps(s.idle_rpm - s.idle_droop_rpm - 30.0), 0.0);
        assert!(t.fuelled && t.gross_nm > 0.0);
        // Exactly at idle: no fuel from the idle governor.
        assert_eq!(e.torque(e.idle_speed_radps(), 0.0).indicated_nm, 0.0);
        // Below stall: nothing fires.
        assert!(!e.torque(0.9 * e.stall_speed_radps(), 1.0).fuelled);
    }

    #[test]
    fn torque_is_continuous_where_fuelling_reaches_zero() {
        // No step of T_fric at fuel cut: approach each zero-fuelling point from both sides.
        let e = engine();
        let eps = 1e-7;
        let w_idle = e.idle_speed_radps();
        let a = e.torque(w_idle - eps, 0.0).net_nm;
        let b = e.torque(w_idle + eps, 0.0).net_nm;
        assert!((a - b).abs() < 1e-3, "{a} {b}");
        let w_cut = e.fuel_cut_speed_radps();
        let a = e.torque(w_cut - eps, 1.0).net_nm;
        let b = e.torque(w_cut + eps, 1.0).net_nm;
        assert!((a - b).abs() < 1e-3, "{a} {b}");
        let w = rpm_to_radps(1400.0);
        let a = e.torque(w, 0.0).net_nm;
        let b = e.torque(w, 1e-9).net_nm;
        assert!((a - b).abs() < 1e-3, "{a} {b}");
    }

    /// The free engine's closed-throttle equilibrium speed, rad/s: where the net torque crosses
    /// zero between the bottom of the idle droop band and the idle speed (bisection, 100 halvings).
    fn closed_throttle_equilibrium(e: &Engine, s: &EngineSpec) -> f64 {
        let (mut lo, mut hi) = (
            rpm_to_radps(s.idle_rpm - s.idle_droop_rpm),
            e.idle_speed_radps(),
        );
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if e.torque(mid, 0.0).net_nm > 0.0 {
                lo = mid
            } else {
                hi = mid
            }
        }
        lo
    }

    #[test]
    fn idle_governor_holds_idle_against_the_accessory_load() {
        // Free engine at closed throttle: find where net torque is zero (bisection) — it must be
        // inside the idle droop band, and the net torque must restore that speed (stable).
        // The accessory load is the pre-calibration estimate (5 kW, [@est-accessory-load]), the load the
        // idle-fuel band below was estimated with: this tests the engine's friction and fuel
        // calibration, not `tracksim calibrate`'s accessory load (19 kW, fitted to Table 1),
        // which idles at ~7 L/h, above the band; see the next test and the README.
        let mut s = spec();
        s.accessories.constant_power_w = PRE_CALIBRATION_ACCESSORY_W;
        let e = Engine::from_spec(&s, &Checker::new("test").sub("engine")).unwrap();
        // the net torque changes sign across the droop band (so the bisection brackets a root)
        let lo = rpm_to_radps(s.idle_rpm - s.idle_droop_rpm);
        assert!(e.torque(lo, 0.0).net_nm > 0.0);
        assert!(e.torque(e.idle_speed_radps(), 0.0).net_nm < 0.0);
        let w_eq = closed_throttle_equilibrium(&e, &s);
        let n_eq = radps_to_rpm(w_eq);
        assert!(
            n_eq > s.idle_rpm - s.idle_droop_rpm && n_eq < s.idle_rpm,
            "{n_eq}"
        );
        // Out-of-sample check ([@est-bsfc-targets]): idle fuel 4–6 L/h with accessories.
        let lph = e.fuel_lph(w_eq, &e.torque(w_eq, 0.0));
        assert!(
            (4.0..=6.0).contains(&lph),
            "idle fuel {lph} L/h at {n_eq} rpm"
        );
    }

    /// The accessory load estimated before calibration, W ([@est-accessory-load]: alternator and pumps).
    const PRE_CALIBRATION_ACCESSORY_W: f64 = 5000.0;

    #[test]
    fn calibrated_accessory_load_idles_above_the_estimated_band() {
        // With the calibrated accessory load (vehicles/bradley-m2a2.toml) the closed-throttle
        // fuel at idle rises above the [@est-bsfc-targets] band of 4-6 L/h: a tension between the Table 1
        // fit and that estimate, stated here so a recalibration that removes it (or makes it
        // worse) is noticed.
        let s = PlantPartsSpec::from_toml(
            "vehicles/bradley-m2a2.toml",
            include_str!("../../../vehicles/bradley-m2a2.toml"),
        )
        .unwrap()
        .engine;
        let e = Engine::from_spec(&s, &Checker::new("test").sub("engine")).unwrap();
        assert!(
            e.torque(rpm_to_radps(s.idle_rpm - s.idle_droop_rpm), 0.0)
                .net_nm
                > 0.0,
            "the governor still holds idle"
        );
        let w_eq = closed_throttle_equilibrium(&e, &s);
        let lph = e.fuel_lph(w_eq, &e.torque(w_eq, 0.0));
        assert!(lph > 6.0 && lph < 10.0, "idle fuel {lph} L/h");
    }

    fn bsfc_at(e: &Engine, n_rpm: f64, load: f64) -> f64 {
        let w = rpm_to_radps(n_rpm);
        e.bsfc_g_per_kwh(w, load * e.full_load_torque_nm(w))
            .unwrap()
    }

    #[test]
    fn bsfc_matches_the_tve_points_within_5_percent() {
        // [@est-bsfc-targets]. Calibration targets (the parameters were chosen for these, see the TOML):
        // best 210 g/kWh at 1800 rpm / 80 % load, rated 230–235 at 2600 / 100 %.
        let e = engine();
        let within = |got: f64, want: f64| (got / want - 1.0).abs() <= 0.05;
        let best = bsfc_at(&e, 1800.0, 0.8);
        assert!(within(best, 210.0), "{best}");
        let rated = bsfc_at(&e, 2600.0, 1.0);
        assert!((230.0..=235.0).contains(&rated), "{rated}");
        // Out-of-sample checks: the rest of the best band (1600–1900 rpm, 70–90 % load) and the
        // 25 % load band 260–290 g/kWh in the working range of the schedule.
        for n in [1600.0, 1700.0, 1800.0, 1900.0] {
            for load in [0.7, 0.8, 0.9] {
                let b = bsfc_at(&e, n, load);
                assert!(within(b, 210.0), "{n} rpm {load}: {b}");
            }
        }
        for n in [1600.0, 1800.0, 2000.0] {
            let b = bsfc_at(&e, n, 0.25);
            assert!(
                (260.0 * 0.95..=290.0 * 1.05).contains(&b),
                "{n} rpm 25 %: {b}"
            );
        }
        // BSFC rises away from the best island in load and speed.
        assert!(bsfc_at(&e, 1800.0, 0.25) > best && bsfc_at(&e, 2600.0, 0.8) > best);
        assert!(e.bsfc_g_per_kwh(rpm_to_radps(1800.0), 0.0).is_none());
        assert!(e.bsfc_g_per_kwh(rpm_to_radps(1800.0), -10.0).is_none());
    }

    #[test]
    fn fuel_is_never_negative_and_energy_audit_closes() {
        let e = engine();
        for i in 0..=60 {
            let w = rpm_to_radps(50.0 * i as f64);
            for j in 0..=10 {
                let th = j as f64 / 10.0;
                let t = e.torque(w, th);
                let mdot = e.fuel_rate_kgps(w, &t);
                assert!(mdot >= 0.0 && mdot.is_finite(), "{w} {th}");
                assert_eq!(mdot > 0.0, t.fuelled && w > 0.0);
                // indicated = gross + friction; gross = net + fan + accessories
                assert!((t.indicated_nm - (t.gross_nm + t.friction_nm)).abs() < 1e-9);
                assert!((t.gross_nm - (t.net_nm + t.fan_nm + t.accessory_nm)).abs() < 1e-9);
                // fuel energy × indicated efficiency = indicated work (per second)
                let p_ind = t.indicated_nm * w;
                let lhs = mdot * e.lhv_j_per_kg() * e.indicated_efficiency(w);
                assert!(
                    (lhs - p_ind).abs() <= 1e-9 * p_ind.max(1.0),
                    "{lhs} {p_ind}"
                );
                assert!(t.indicated_nm >= 0.0 && t.indicated_nm <= e.indicated_full_load_nm(w));
            }
        }
        let t = e.torque(-5.0, 0.5);
        assert_eq!(e.fuel_rate_kgps(-5.0, &t), 0.0);
        let t = e.torque(f64::NAN, f64::NAN);
        assert!(t.net_nm.is_finite());
    }

    #[test]
    fn fan_and_accessories_take_10_to_15_percent_at_rated() {
        // [@est-accessory-share]: fan and accessories 10–15 % of gross power at rated speed.
        let e = engine();
        let w = e.rated_speed_radps();
        let t = e.torque(w, 1.0);
        let share = (t.fan_nm + t.accessory_nm) / t.gross_nm;
        assert!((0.10..=0.15).contains(&share), "{share}");
        // fan power ∝ n³
        let p = |n: f64| e.fan_torque_nm(rpm_to_radps(n)) * rpm_to_radps(n);
        assert!((p(2600.0) / p(1300.0) - 8.0).abs() < 1e-9);
    }

    #[test]
    fn inertia_is_engine_plus_transmission_input() {
        let e = engine();
        assert!((e.total_inertia_kgm2() - 3.25).abs() < 1e-12);
    }
}
