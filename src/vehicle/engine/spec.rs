//! The `[engine]` table of a vehicle file and its checks: the full-load curve, the command
//! schedule, the friction and efficiency laws, fan and accessories, and the fuelling response
//! (the model they build is in the parent module).

use serde::Deserialize;

use super::fuel_response::FuelResponseSpec;
use crate::validate::{Checker, SpecError};

/// `[engine]`: the engine spec as read from the vehicle file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EngineSpec {
    /// Low idle speed, rpm: the idle governor's set point (zero fuelling there).
    pub idle_rpm: f64,
    /// Idle governor droop, rpm: full fuelling at `idle_rpm − idle_droop_rpm` and below.
    pub idle_droop_rpm: f64,
    /// Rated speed, rpm (the advertised power point; must be a point inside the table).
    pub rated_rpm: f64,
    /// Below this speed the engine does not fire (no fuel): it has stalled.
    pub stall_rpm: f64,
    /// Crankshaft, flywheel and damper inertia, kg·m².
    pub inertia_kgm2: f64,
    /// Transmission input (and HSU rotating groups) reflected to the crankshaft, kg·m².
    pub transmission_input_inertia_kgm2: f64,
    /// `[engine.full_load]`: full-load brake torque vs speed; the last point is high idle.
    pub full_load: FullLoadSpec,
    /// `[engine.schedule]`: the command schedule, throttle → speed and fuelling.
    pub schedule: ScheduleSpec,
    /// `[engine.friction]`: motoring torque law.
    pub friction: FrictionSpec,
    /// `[engine.fuel]`: indicated efficiency law and fuel properties.
    pub fuel: FuelSpec,
    /// `[engine.accessories]`: cooling fan and constant accessory load.
    pub accessories: AccessorySpec,
    /// `[engine.response]`: how fast fuelling follows the throttle.
    pub response: FuelResponseSpec,
}

/// `[engine.full_load]`: full-load (maximum) brake torque at the crankshaft.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FullLoadSpec {
    /// Breakpoint speeds, rpm, strictly increasing; the last is high idle.
    pub speed_rpm: Vec<f64>,
    /// Gross brake torque at each speed, N·m: positive except the last (0 at high idle).
    pub torque_nm: Vec<f64>,
}

/// `[engine.schedule]`: the command schedule ([@est-command-schedule]).
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ScheduleSpec {
    /// Throttle breakpoints in [0, 1], strictly increasing from 0 to 1.
    pub throttle: Vec<f64>,
    /// Scheduled engine speed at each throttle, rpm, strictly increasing.
    pub speed_rpm: Vec<f64>,
    /// Fuelling at each throttle as a fraction of full-load indicated torque at the scheduled
    /// speed, in [0, 1], non-decreasing.
    pub fuelling_fraction: Vec<f64>,
}

/// `[engine.friction]`: `T_fric(n) = f0 + f2·n²`.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrictionSpec {
    /// Constant part, N·m.
    pub f0_nm: f64,
    /// Quadratic coefficient, N·m/rpm².
    pub f2_nm_per_rpm2: f64,
}

/// `[engine.fuel]`: `η_ind(n) = η_peak − c·((n − n_best)/Δn)²`, and the fuel.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelSpec {
    /// Peak indicated efficiency, in (0, 1).
    pub eta_peak: f64,
    /// Speed of peak indicated efficiency, rpm.
    pub best_rpm: f64,
    /// Efficiency drop `c` at one width from the best speed.
    pub curvature: f64,
    /// Width `Δn`, rpm.
    pub width_rpm: f64,
    /// Lower heating value, J/kg.
    pub lhv_j_per_kg: f64,
    /// Fuel density, kg/L.
    pub density_kg_per_l: f64,
}

/// `[engine.accessories]`: fan `P_fan = P_ref·(n/n_ref)³` plus a constant power.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccessorySpec {
    /// Fan power at `fan_reference_rpm`, W.
    pub fan_power_w: f64,
    /// Speed at which the fan draws `fan_power_w`, rpm.
    pub fan_reference_rpm: f64,
    /// Constant accessory power (alternator, pumps), W.
    pub constant_power_w: f64,
}

impl EngineSpec {
    /// Checks every value; `c` is the checker of the `[engine]` table (e.g.
    /// `Checker::new(file).sub("engine")`), so errors name `engine.full_load.torque_nm` and so on.
    /// The tables are checked in the order they depend on each other: the full-load curve sets
    /// high idle, which bounds the governor speeds and the schedule; the friction law sets the
    /// droop line's fuel-cut speed, which bounds the efficiency parabola.
    pub fn validate(&self, c: &Checker) -> Result<(), SpecError> {
        self.response.validate(&c.sub("response"))?;
        c.positive("inertia_kgm2", self.inertia_kgm2)?;
        c.non_negative(
            "transmission_input_inertia_kgm2",
            self.transmission_input_inertia_kgm2,
        )?;
        let fl = c.sub("full_load");
        self.full_load.validate(&fl)?;
        self.validate_governor_speeds(c)?;
        let droop = self.validate_friction(c, &fl)?;
        self.schedule.validate(
            &c.sub("schedule"),
            self.idle_rpm,
            self.full_load.high_idle_rpm(),
        )?;
        self.fuel
            .validate(&c.sub("fuel"), self.stall_rpm, droop.fuel_cut_rpm())?;
        self.accessories.validate(&c.sub("accessories"))
    }

    /// Stall, idle and rated speeds against each other and the full-load table.
    fn validate_governor_speeds(&self, c: &Checker) -> Result<(), SpecError> {
        let speeds = &self.full_load.speed_rpm;
        let (n_first, n_high_idle) = (speeds[0], self.full_load.high_idle_rpm());
        c.positive("stall_rpm", self.stall_rpm)?;
        c.positive("idle_droop_rpm", self.idle_droop_rpm)?;
        c.in_range("idle_rpm", self.idle_rpm, self.stall_rpm, n_high_idle)?;
        if self.idle_rpm - self.idle_droop_rpm < self.stall_rpm {
            return Err(c.error(
                "idle_droop_rpm",
                format!(
                    "idle_rpm − idle_droop_rpm = {} must not be below stall_rpm = {}",
                    self.idle_rpm - self.idle_droop_rpm,
                    self.stall_rpm
                ),
            ));
        }
        if !(self.rated_rpm > self.idle_rpm && self.rated_rpm < n_high_idle)
            || self.rated_rpm < n_first
        {
            return Err(c.error(
                "rated_rpm",
                format!(
                    "must lie above idle_rpm ({}) and inside the full-load table below high idle \
                     ({n_first}..{n_high_idle}), found {}",
                    self.idle_rpm, self.rated_rpm
                ),
            ));
        }
        Ok(())
    }

    /// The friction law, and that the governor droop (the full-load table's last segment,
    /// `fl`) cuts fuelling: indicated torque falls over it.
    fn validate_friction(&self, c: &Checker, fl: &Checker) -> Result<DroopLine, SpecError> {
        let f = c.sub("friction");
        f.non_negative("f0_nm", self.friction.f0_nm)?;
        f.non_negative("f2_nm_per_rpm2", self.friction.f2_nm_per_rpm2)?;
        let speeds = &self.full_load.speed_rpm;
        let torques = &self.full_load.torque_nm;
        let last = torques.len() - 1;
        let n_high_idle = speeds[last];
        let fric = |n: f64| self.friction.f0_nm + self.friction.f2_nm_per_rpm2 * n * n;
        let ind_prev = torques[last - 1] + fric(speeds[last - 1]);
        let ind_last = fric(n_high_idle);
        if ind_last >= ind_prev {
            return Err(fl.error(
                "torque_nm",
                format!(
                    "the last segment (the governor droop to high idle) must reduce fuelling; \
                     indicated torque goes from {ind_prev} to {ind_last} N·m"
                ),
            ));
        }
        Ok(DroopLine {
            n_high_idle,
            n_prev: speeds[last - 1],
            ind_prev,
            ind_last,
        })
    }
}

/// The governor's droop line in indicated torque: from `ind_prev` N·m at `n_prev` rpm to
/// `ind_last` at high idle.
struct DroopLine {
    n_high_idle: f64,
    n_prev: f64,
    ind_prev: f64,
    ind_last: f64,
}

impl DroopLine {
    /// Where the line, continued past high idle, reaches zero fuelling, rpm.
    fn fuel_cut_rpm(&self) -> f64 {
        fuel_cut_rpm(self.n_high_idle, self.n_prev, self.ind_prev, self.ind_last)
    }
}

impl FullLoadSpec {
    /// High idle, rpm: the last breakpoint (call after [`FullLoadSpec::validate`]).
    pub fn high_idle_rpm(&self) -> f64 {
        self.speed_rpm[self.speed_rpm.len() - 1]
    }

    /// Strictly increasing speeds, one torque per speed, every torque > 0 but the last (0).
    fn validate(&self, fl: &Checker) -> Result<(), SpecError> {
        fl.increasing("speed_rpm", &self.speed_rpm, 2)?;
        let speeds = &self.speed_rpm;
        let torques = &self.torque_nm;
        if torques.len() != speeds.len() {
            return Err(fl.error(
                "torque_nm",
                format!(
                    "needs one entry per speed_rpm entry ({}), found {}",
                    speeds.len(),
                    torques.len()
                ),
            ));
        }
        let last = torques.len() - 1;
        for (i, &t) in torques.iter().enumerate() {
            let ok = t.is_finite() && if i == last { t == 0.0 } else { t > 0.0 };
            if !ok {
                return Err(fl.error(
                    "torque_nm",
                    format!(
                        "entry {i} is {t}: every entry must be > 0 except the last, which must be \
                         0 (high idle, where the governor droop ends)"
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl ScheduleSpec {
    /// Throttle 0 to 1, one speed and fuelling per throttle, speeds within idle .. high idle,
    /// fuelling fractions in [0, 1] and non-decreasing.
    fn validate(&self, s: &Checker, idle_rpm: f64, n_high_idle: f64) -> Result<(), SpecError> {
        let sch = self;
        s.increasing("throttle", &sch.throttle, 2)?;
        if sch.throttle[0] != 0.0 || sch.throttle[sch.throttle.len() - 1] != 1.0 {
            return Err(s.error(
                "throttle",
                format!(
                    "must run from 0 to 1, found {} .. {}",
                    sch.throttle[0],
                    sch.throttle[sch.throttle.len() - 1]
                ),
            ));
        }
        for (key, len) in [
            ("speed_rpm", sch.speed_rpm.len()),
            ("fuelling_fraction", sch.fuelling_fraction.len()),
        ] {
            if len != sch.throttle.len() {
                return Err(s.error(
                    key,
                    format!(
                        "needs one entry per throttle entry ({}), found {len}",
                        sch.throttle.len()
                    ),
                ));
            }
        }
        s.increasing("speed_rpm", &sch.speed_rpm, 2)?;
        for (i, &n) in sch.speed_rpm.iter().enumerate() {
            if !(idle_rpm..=n_high_idle).contains(&n) {
                return Err(s.error(
                    "speed_rpm",
                    format!(
                        "entry {i} is {n}: scheduled speeds must lie within idle_rpm .. high \
                         idle ({idle_rpm} .. {n_high_idle})"
                    ),
                ));
            }
        }
        for (i, &p) in sch.fuelling_fraction.iter().enumerate() {
            let prev = if i == 0 {
                0.0
            } else {
                sch.fuelling_fraction[i - 1]
            };
            if !(p.is_finite() && (0.0..=1.0).contains(&p) && p >= prev) {
                return Err(s.error(
                    "fuelling_fraction",
                    format!("entry {i} is {p}: entries must be in [0, 1] and non-decreasing"),
                ));
            }
        }
        Ok(())
    }
}

impl FuelSpec {
    /// Each value in range, and the efficiency parabola positive wherever the engine can be
    /// fuelled (`stall_rpm` .. `fuel_cut_rpm`; its minimum over an interval is at one of the
    /// ends).
    fn validate(&self, u: &Checker, stall_rpm: f64, fuel_cut_rpm: f64) -> Result<(), SpecError> {
        let fu = self;
        if !(fu.eta_peak.is_finite() && fu.eta_peak > 0.0 && fu.eta_peak < 1.0) {
            return Err(u.error(
                "eta_peak",
                format!("must be in (0, 1), found {}", fu.eta_peak),
            ));
        }
        u.positive("best_rpm", fu.best_rpm)?;
        u.non_negative("curvature", fu.curvature)?;
        u.positive("width_rpm", fu.width_rpm)?;
        u.positive("lhv_j_per_kg", fu.lhv_j_per_kg)?;
        u.positive("density_kg_per_l", fu.density_kg_per_l)?;
        for n in [stall_rpm, fuel_cut_rpm] {
            let eta = eta_ind_rpm(fu, n);
            if eta.is_nan() || eta <= 0.0 {
                return Err(u.error(
                    "curvature",
                    format!(
                        "indicated efficiency must stay > 0 from stall to fuel cut; it is {eta} \
                         at {n:.0} rpm"
                    ),
                ));
            }
        }
        Ok(())
    }
}

impl AccessorySpec {
    /// Fan power and constant power ≥ 0, reference speed > 0.
    fn validate(&self, a: &Checker) -> Result<(), SpecError> {
        a.non_negative("fan_power_w", self.fan_power_w)?;
        a.positive("fan_reference_rpm", self.fan_reference_rpm)?;
        a.non_negative("constant_power_w", self.constant_power_w)
    }
}

/// Indicated efficiency at `n` rpm (the spec's parabola).
fn eta_ind_rpm(f: &FuelSpec, n_rpm: f64) -> f64 {
    let x = (n_rpm - f.best_rpm) / f.width_rpm;
    f.eta_peak - f.curvature * x * x
}

/// The speed where the governor's droop line, continued in indicated torque past high idle,
/// reaches zero fuelling. `ind_prev` is the indicated torque at `n_prev`, `ind_last` at high idle.
fn fuel_cut_rpm(n_high_idle: f64, n_prev: f64, ind_prev: f64, ind_last: f64) -> f64 {
    let slope = (ind_last - ind_prev) / (n_high_idle - n_prev); // < 0, checked by validate
    n_high_idle + ind_last / (-slope)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vehicle::parts_spec::PlantPartsSpec;

    fn spec() -> EngineSpec {
        PlantPartsSpec::embedded_default().unwrap().engine
    }

    fn err_text(s: &EngineSpec) -> String {
        s.validate(&Checker::new("v.toml").sub("engine"))
            .unwrap_err()
            .to_string()
    }

    #[test]
    fn invalid_specs_name_the_key() {
        let mut s = spec();
        s.inertia_kgm2 = -1.0;
        assert!(err_text(&s).contains("engine.inertia_kgm2"));

        let mut s = spec();
        s.full_load.speed_rpm[3] = s.full_load.speed_rpm[2];
        assert!(err_text(&s).contains("engine.full_load.speed_rpm"));

        let mut s = spec();
        s.full_load.torque_nm.pop();
        assert!(err_text(&s).contains("engine.full_load.torque_nm"));

        let mut s = spec();
        *s.full_load.torque_nm.last_mut().unwrap() = 5.0;
        assert!(err_text(&s).contains("engine.full_load.torque_nm"));

        let mut s = spec();
        s.schedule.fuelling_fraction[2] = 1.2;
        assert!(err_text(&s).contains("engine.schedule.fuelling_fraction"));

        let mut s = spec();
        s.schedule.speed_rpm.swap(1, 2);
        assert!(err_text(&s).contains("engine.schedule.speed_rpm"));

        let mut s = spec();
        s.rated_rpm = 3000.0;
        assert!(err_text(&s).contains("engine.rated_rpm"));

        let mut s = spec();
        s.fuel.curvature = 1.0;
        assert!(err_text(&s).contains("engine.fuel.curvature"));

        let mut s = spec();
        s.fuel.eta_peak = 1.0;
        assert!(err_text(&s).contains("engine.fuel.eta_peak"));
    }
}
