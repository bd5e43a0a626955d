//! Why a fit stops where it does: the shape of the fuel columns, read as marginal fuel cost.
//!
//! On a course driven at a steady average speed `V` (km/h) the fuel rate `F` (L/h) rises with
//! `V`; its slope `dF/dV` (L/h per km/h, i.e. L/km) is the marginal fuel cost of speed. Where
//! it stays constant, `F = a + b·V` and the fuel economy
//! `f = 100·F/V` (L/100 km) falls like `a/V` towards `b`. Where it rises, something grows faster
//! than speed: aerodynamic drag (V²), a speed-dependent rolling resistance, or engine speed
//! rising with power (friction ∝ n², fan ∝ n³). The fuel-block parameters shape `a` (the
//! accessory load) and `b` (c_rr0, slope) but not the engine's friction and fan, so if the
//! model's marginal cost rises between the low and the high end while the paper's does not, no
//! value of them matches the whole W/O-steer column.
//!
//! The same rows give the steering fuel per 100 km where turns do not slow the vehicle: to first
//! order it is eq. 8's moment times the heading change per lap, independent of speed, so its
//! ratio to the paper's says how much more turning moment or turning the paper's course and
//! model had.

use serde::Serialize;

use crate::quasi::paper::{PaperRow, Side};
use crate::quasi::QuasiRow;

/// Rows whose with-steer average speed is within this fraction of the W/O-steer one are taken
/// as not slowed by turns (Table 1: 15-35 km/h differ by at most 0.1 km/h, 0.3 %).
pub const NOT_TURN_LIMITED_FRACTION: f64 = 0.005;

/// Rows up to this target speed (km/h) enter the marginal costs: above it Table 1's W/O-steer
/// speeds fall below the target on grades (41.4 of 45), and full-throttle climbing bends the
/// curve.
pub const MARGINAL_MAX_TARGET_KPH: f64 = 35.0;

/// Marginal fuel cost `ΔF/ΔV` between two rows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Marginal {
    /// Lower average speed, km/h.
    pub from_kph: f64,
    /// Upper average speed, km/h.
    pub to_kph: f64,
    /// `(F(to) − F(from)) / (to − from)`, L/h per km/h = L/km.
    pub l_per_km: f64,
}

impl Marginal {
    /// Between two `(average speed km/h, fuel L/100 km)` points; `None` at equal speeds.
    pub fn between(a: (f64, f64), b: (f64, f64)) -> Option<Self> {
        // fuel rate L/h = L/100 km × km/h / 100
        let rate = |p: (f64, f64)| p.1 * p.0 / 100.0;
        (b.0 != a.0).then(|| Self {
            from_kph: a.0,
            to_kph: b.0,
            l_per_km: (rate(b) - rate(a)) / (b.0 - a.0),
        })
    }
}

/// The diagnosis of one column pair (model or paper).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Shape {
    /// W/O-steer marginal cost between the two lowest targets.
    pub marginal_low: Option<Marginal>,
    /// W/O-steer marginal cost between the two highest targets up to
    /// [`MARGINAL_MAX_TARGET_KPH`].
    pub marginal_high: Option<Marginal>,
    /// Mean steering fuel (with minus W/O steer), L/100 km, over the rows not slowed by turns.
    pub steering_l_per_100km: Option<f64>,
}

/// Model and paper side by side.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Diagnosis {
    /// The model's rows.
    pub model: Shape,
    /// Table 1.
    pub paper: Shape,
}

fn shape(rows: impl Iterator<Item = (f64, [(f64, f64); 2])> + Clone) -> Shape {
    let line: Vec<(f64, f64)> = rows
        .clone()
        .filter(|(t, _)| *t <= MARGINAL_MAX_TARGET_KPH)
        .map(|(_, [no, _])| no)
        .collect();
    let steer: Vec<f64> = rows
        .filter(|(_, [no, st])| (st.0 - no.0).abs() <= NOT_TURN_LIMITED_FRACTION * no.0)
        .map(|(_, [no, st])| st.1 - no.1)
        .collect();
    Shape {
        marginal_low: (line.len() >= 2)
            .then(|| Marginal::between(line[0], line[1]))
            .flatten(),
        marginal_high: (line.len() >= 2)
            .then(|| Marginal::between(line[line.len() - 2], line[line.len() - 1]))
            .flatten(),
        steering_l_per_100km: (!steer.is_empty())
            .then(|| steer.iter().sum::<f64>() / steer.len() as f64),
    }
}

/// The diagnosis of `rows` against `paper` (each on its own rows).
pub fn diagnose(rows: &[QuasiRow], paper: &[PaperRow]) -> Diagnosis {
    let side = |s: &Side| (s.avg_speed_kph, s.fuel_l_per_100km);
    Diagnosis {
        model: shape(
            rows.iter()
                .map(|r| (r.target_kph, [side(&r.no_steer), side(&r.steer)])),
        ),
        paper: shape(
            paper
                .iter()
                .map(|p| (p.target_kph, [side(&p.no_steer), side(&p.steer)])),
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_straight_fuel_rate_line_has_the_same_marginal_cost_everywhere() {
        // F = 2.5 L/h + 1.6 L/km · V
        let f = |v: f64| (v, 100.0 * (2.5 / v + 1.6));
        let lo = Marginal::between(f(15.0), f(20.0)).unwrap();
        let hi = Marginal::between(f(30.0), f(35.0)).unwrap();
        assert!((lo.l_per_km - 1.6).abs() < 1e-12, "{lo:?}");
        assert!((hi.l_per_km - 1.6).abs() < 1e-12, "{hi:?}");
        assert!(Marginal::between(f(20.0), f(20.0)).is_none());
    }

    #[test]
    fn table1s_marginal_cost_is_flat_and_its_steering_fuel_about_16_l_per_100_km() {
        // The paper's own column (no model involved), the figures the fit report states.
        let p = crate::quasi::paper::table1();
        let d = diagnose(&[], &p);
        let (lo, hi) = (
            d.paper.marginal_low.unwrap(),
            d.paper.marginal_high.unwrap(),
        );
        assert!((lo.from_kph, hi.to_kph) == (14.9, 33.3), "{lo:?} {hi:?}");
        assert!((lo.l_per_km - hi.l_per_km).abs() < 0.15, "{lo:?} {hi:?}");
        let s = d.paper.steering_l_per_100km.unwrap();
        assert!((14.0..19.0).contains(&s), "{s}");
    }
}
