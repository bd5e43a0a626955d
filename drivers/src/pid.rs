//! A PID controller with output limits and anti-windup, and the Pessen integral rule.
//!
//! Parallel form `u = Kp e + Ki int(e) + Kd D`, trapezoidal integral, derivative on the
//! measurement (no derivative kick on set-point steps) through the usual first-order filter,
//!
//! ```text
//! Tf dD/dt + D = -dy/dt,   Tf = Td / N,   Td = Kd / Kp,
//! ```
//!
//! discretised by backward Euler (`D_k = (Tf D_{k-1} - (y_k - y_{k-1})) / (Tf + dt)`), which
//! limits the derivative's high-frequency gain to `Kd / Tf = N Kp` (Åström & Hägglund, *PID
//! Controllers: Theory, Design and Tuning*, 2nd ed. 1995, section 3.3, N typically 8-20,
//! [@derivative-filter]). An
//! unfiltered backward difference has gain `Kd / dt` at the controller's Nyquist frequency: with
//! a 100 Hz driver and an instantaneous brake that was `Td / dt` = 38 times Kp on the speed loop at 45 km/h,
//! and the loop chattered between full throttle and brake at 50 Hz on descents. Anti-windup by
//! conditional integration: the integral is frozen while the output is saturated in the
//! direction the error pushes it.

/// The derivative filter's `N = Td / Tf`: the high-frequency gain of the D term is `N Kp`. 10 is
/// the middle of the textbook range 8-20 [@derivative-filter].
pub const DERIVATIVE_FILTER_N: f64 = 10.0;

/// PID gains in parallel form.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PidGains {
    /// Proportional gain.
    pub kp: f64,
    /// Integral gain, 1/s.
    pub ki: f64,
    /// Derivative gain, s.
    pub kd: f64,
}

impl PidGains {
    /// The Pessen integral rule from the ultimate gain `ku` and period `tu` (s):
    /// `Kp = 0.7 Ku`, `Ti = 0.4 Tu`, `Td = 0.15 Tu`, so `Ki = 1.75 Ku / Tu` and
    /// `Kd = 0.105 Ku Tu` (D. W. Pessen 1994, [@pessen-rule]; `Kd = Kp Td`, which two of the
    /// public tabulations get wrong).
    pub fn pessen(ku: f64, tu: f64) -> Self {
        Self {
            kp: 0.7 * ku,
            ki: 1.75 * ku / tu,
            kd: 0.105 * ku * tu,
        }
    }

    /// The "some overshoot" rule, a gentler fallback: `Kp = 0.33 Ku`, `Ti = 0.5 Tu`,
    /// `Td = 0.33 Tu` [@zn-overshoot-rules].
    pub fn some_overshoot(ku: f64, tu: f64) -> Self {
        Self {
            kp: 0.33 * ku,
            ki: 0.66 * ku / tu,
            kd: 0.11 * ku * tu,
        }
    }
}

/// Which Ziegler-Nichols-family rule turns a measured ultimate gain and period into PID gains
/// ([@pessen-rule], [@zn-overshoot-rules]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TuningRule {
    /// Pessen integral rule: `Kp 0.7 Ku`, `Ti 0.4 Tu`, `Td 0.15 Tu` (the source paper's choice,
    /// [@paper-pessen]).
    Pessen,
    /// "Some overshoot": `Kp 0.33 Ku`, `Ti 0.5 Tu`, `Td 0.33 Tu`.
    SomeOvershoot,
    /// "No overshoot": `Kp 0.2 Ku`, `Ti 0.5 Tu`, `Td 0.33 Tu`.
    #[default]
    NoOvershoot,
}

impl TuningRule {
    /// Every rule, in the order of [`TuningRule::name`]s listed in errors and help.
    pub const ALL: [TuningRule; 3] = [
        TuningRule::Pessen,
        TuningRule::SomeOvershoot,
        TuningRule::NoOvershoot,
    ];

    /// The rule's name in driver files and on the command line: `pessen`, `some-overshoot`,
    /// `no-overshoot`.
    pub fn name(self) -> &'static str {
        match self {
            TuningRule::Pessen => "pessen",
            TuningRule::SomeOvershoot => "some-overshoot",
            TuningRule::NoOvershoot => "no-overshoot",
        }
    }

    /// The rule called `name` (see [`TuningRule::name`]), if there is one.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == name)
    }

    /// The gains for ultimate gain `ku` and period `tu` (s).
    pub fn gains(self, ku: f64, tu: f64) -> PidGains {
        self.gains_with_periods(ku, tu, tu)
    }

    /// The gains for ultimate gain `ku` with the integral time taken from period `tu_integral`
    /// and the derivative time from `tu_derivative` (s). When one loop shows several ultimate
    /// periods (relay tests in different regimes), the integral time must respect the slowest
    /// mode and the derivative time the fastest; with one period this is [`TuningRule::gains`].
    pub fn gains_with_periods(self, ku: f64, tu_integral: f64, tu_derivative: f64) -> PidGains {
        // (Kp / Ku, Ki Tu / Ku, Kd / (Ku Tu)) of each rule: Kp, Kp / Ti and Kp Td with Ti and
        // Td the rule's fractions of Tu
        let (p, i, d) = match self {
            TuningRule::Pessen => (0.7, 1.75, 0.105),
            TuningRule::SomeOvershoot => (0.33, 0.66, 0.11),
            TuningRule::NoOvershoot => (0.2, 0.4, 0.066),
        };
        PidGains {
            kp: p * ku,
            ki: i * ku / tu_integral,
            kd: d * ku * tu_derivative,
        }
    }
}

/// A PID controller's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pid {
    /// Gains.
    pub gains: PidGains,
    /// Output limits `(lo, hi)`.
    pub limits: (f64, f64),
    /// Time constant `Tf = Kd / (N Kp)` of the derivative filter, s (0: no filter, for a
    /// controller without a proportional term).
    derivative_filter_s: f64,
    integral: f64,
    derivative: f64,
    last_error: Option<f64>,
    last_measurement: Option<f64>,
}

impl Pid {
    /// A controller with `gains`, output limits `lo <= u <= hi` and the derivative filter
    /// `N =` [`DERIVATIVE_FILTER_N`].
    pub fn new(gains: PidGains, lo: f64, hi: f64) -> Self {
        let derivative_filter_s = if gains.kp > 0.0 && gains.kd > 0.0 {
            gains.kd / (gains.kp * DERIVATIVE_FILTER_N)
        } else {
            0.0
        };
        Self {
            gains,
            limits: (lo, hi),
            derivative_filter_s,
            integral: 0.0,
            derivative: 0.0,
            last_error: None,
            last_measurement: None,
        }
    }

    /// Clears the integral and the derivative memory.
    pub fn reset(&mut self) {
        self.integral = 0.0;
        self.derivative = 0.0;
        self.last_error = None;
        self.last_measurement = None;
    }

    /// The filtered derivative of the measurement, negated (`D` of the module docs).
    pub fn derivative(&self) -> f64 {
        self.derivative
    }

    /// The integral state.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// Presets the integral so the output equals `u` for zero error (bumpless hand-over).
    pub fn preset_output(&mut self, u: f64) {
        if self.gains.ki != 0.0 {
            self.integral = u / self.gains.ki;
        }
    }

    /// One update with set-point `target` and `measurement` over `dt` seconds.
    #[inline] // two per driver update, a few dozen instructions each
    pub fn update(&mut self, target: f64, measurement: f64, dt: f64) -> f64 {
        let e = target - measurement;
        if let Some(m) = self.last_measurement {
            if dt > 0.0 {
                let tf = self.derivative_filter_s;
                self.derivative = (tf * self.derivative - (measurement - m)) / (tf + dt);
            }
        }
        let deriv = self.derivative;
        let trial_integral = self.integral + 0.5 * (e + self.last_error.unwrap_or(e)) * dt;
        let g = self.gains;
        let unclamped = g.kp * e + g.ki * trial_integral + g.kd * deriv;
        let (lo, hi) = self.limits;
        let u = unclamped.clamp(lo, hi);
        let saturated_same_way = (unclamped > hi && e > 0.0) || (unclamped < lo && e < 0.0);
        if !saturated_same_way {
            self.integral = trial_integral;
        }
        self.last_error = Some(e);
        self.last_measurement = Some(measurement);
        u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pessen_constants() {
        let g = PidGains::pessen(2.0, 4.0);
        assert!((g.kp - 1.4).abs() < 1e-12);
        assert!((g.ki - 0.875).abs() < 1e-12);
        assert!((g.kd - 0.84).abs() < 1e-12);
        // Ti = Kp/Ki = 0.4 Tu, Td = Kd/Kp = 0.15 Tu
        assert!((g.kp / g.ki - 1.6).abs() < 1e-12);
        assert!((g.kd / g.kp - 0.6).abs() < 1e-12);
    }

    #[test]
    fn two_periods_split_the_integral_and_derivative_times() {
        for r in TuningRule::ALL {
            let (ku, tu) = (2.0, 1.5);
            assert_eq!(r.gains(ku, tu), r.gains_with_periods(ku, tu, tu));
            let slow = r.gains_with_periods(ku, 2.0 * tu, tu);
            let one = r.gains(ku, tu);
            assert_eq!(slow.kp, one.kp);
            assert_eq!(slow.kd, one.kd);
            assert!((slow.ki - 0.5 * one.ki).abs() < 1e-12, "{r:?}");
            let fast_d = r.gains_with_periods(ku, tu, 0.5 * tu);
            assert!((fast_d.kd - 0.5 * one.kd).abs() < 1e-12, "{r:?}");
        }
        // the no-overshoot rule: Kp 0.2 Ku, Ti 0.5 Tu, Td 0.33 Tu
        let g = TuningRule::NoOvershoot.gains_with_periods(1.0, 2.0, 1.0);
        assert!(
            (g.kp - 0.2).abs() < 1e-12
                && (g.ki - 0.2).abs() < 1e-12
                && (g.kd - 0.066).abs() < 1e-12
        );
    }

    /// Gains with `Td = 0.4 s`, so `Tf = Td / N = 0.04 s`.
    const D_GAINS: PidGains = PidGains {
        kp: 2.0,
        ki: 0.0,
        kd: 0.8,
    };

    #[test]
    fn filtered_derivative_follows_a_ramp_exactly() {
        // y = r t: backward Euler's fixed point of `Tf D' + D = -r` is D = -r, reached with the
        // filter's pole (Tf / (Tf + dt))^k.
        let (r, dt) = (3.0, 0.01);
        let mut pid = Pid::new(D_GAINS, -1e9, 1e9);
        let tf = D_GAINS.kd / (D_GAINS.kp * DERIVATIVE_FILTER_N);
        for k in 0..200 {
            pid.update(0.0, r * k as f64 * dt, dt);
        }
        assert!((pid.derivative() + r).abs() < 1e-9, "{}", pid.derivative());
        // after the first difference the filter has reached dt / (Tf + dt) of the slope
        let mut first = Pid::new(D_GAINS, -1e9, 1e9);
        first.update(0.0, 0.0, dt);
        first.update(0.0, r * dt, dt);
        assert!((first.derivative() + r * dt / (tf + dt)).abs() < 1e-12);
    }

    #[test]
    fn derivative_gain_at_the_nyquist_frequency_is_bounded_by_the_filter() {
        // y alternating +a, -a: the unfiltered difference gives |D| = 2a/dt; the filter's
        // alternating fixed point is |D| = 2a / (2 Tf + dt).
        let (a, dt) = (0.01, 0.01);
        let tf = D_GAINS.kd / (D_GAINS.kp * DERIVATIVE_FILTER_N);
        let mut pid = Pid::new(D_GAINS, -1e9, 1e9);
        let mut last = 0.0;
        for k in 0..400 {
            let y = if k % 2 == 0 { a } else { -a };
            pid.update(0.0, y, dt);
            last = pid.derivative();
        }
        let expected = 2.0 * a / (2.0 * tf + dt);
        assert!(
            (last.abs() - expected).abs() < 1e-12,
            "{last} vs {expected}"
        );
        assert!(
            last.abs() < 0.2 * 2.0 * a / dt,
            "the filter removes most of the chatter gain"
        );
    }

    #[test]
    fn no_proportional_gain_means_an_unfiltered_derivative() {
        let g = PidGains {
            kp: 0.0,
            ki: 0.0,
            kd: 1.0,
        };
        let mut pid = Pid::new(g, -1e9, 1e9);
        pid.update(0.0, 0.0, 0.01);
        pid.update(0.0, 0.02, 0.01);
        assert!((pid.derivative() + 2.0).abs() < 1e-12);
    }

    #[test]
    fn rule_names_round_trip() {
        for r in TuningRule::ALL {
            assert_eq!(TuningRule::from_name(r.name()), Some(r));
        }
        assert_eq!(TuningRule::from_name("ziegler"), None);
    }

    #[test]
    fn drives_a_first_order_plant_to_the_set_point_without_windup() {
        // x' = (u - x)/tau, u in [0, 1], target 0.5 after a long saturated start
        let mut pid = Pid::new(
            PidGains {
                kp: 2.0,
                ki: 1.0,
                kd: 0.0,
            },
            0.0,
            1.0,
        );
        let (tau, dt) = (1.0, 0.01);
        let mut x = 0.0;
        let mut peak: f64 = 0.0;
        for k in 0..3000 {
            let target = if k < 500 { 5.0 } else { 0.5 }; // unreachable first: saturation
            let u = pid.update(target, x, dt);
            x += dt * (u - x) / tau;
            if k > 500 {
                peak = peak.max(x);
            }
        }
        assert!((x - 0.5).abs() < 1e-3, "settles: {x}");
        assert!(
            peak < 1.0 + 1e-9,
            "no windup overshoot beyond saturation: {peak}"
        );
    }
}
