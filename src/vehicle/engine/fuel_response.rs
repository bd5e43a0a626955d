//! How fast the engine's fuelling follows the throttle: a dead time (PT-pump governor and
//! injection delay) followed by a first-order lag (turbocharger boost build-up), the two
//! dominant lags of a turbocharged diesel's torque response.
//!
//! `T(t) = T_cmd` filtered as `tau dTh/dt = Th_cmd(t - t_d) - Th`, applied to the throttle that sets
//! the fuelling; the transmission controller reads the pedal directly. The discrete lag uses the
//! exact zero-order-hold coefficient `1 - exp(-dt / tau)`; the dead time is a ring buffer sized once.

use serde::Deserialize;

use crate::validate::{Checker, SpecError};

/// `[engine.response]`.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FuelResponseSpec {
    /// Dead time between pedal and fuelling, s.
    pub fuel_delay_s: f64,
    /// Time constant of the boost build-up, s.
    pub boost_time_constant_s: f64,
}

impl FuelResponseSpec {
    /// Checks both values.
    pub fn validate(&self, c: &Checker) -> Result<(), SpecError> {
        c.in_range("fuel_delay_s", self.fuel_delay_s, 0.0, 2.0)?;
        c.in_range(
            "boost_time_constant_s",
            self.boost_time_constant_s,
            0.0,
            5.0,
        )
    }
}

/// The running filter.
#[derive(Debug, Clone, PartialEq)]
pub struct FuelResponse {
    buffer: Vec<f64>,
    head: usize,
    alpha: f64,
    state: f64,
}

impl FuelResponse {
    /// A filter for step `dt_s`, at rest with zero throttle.
    pub fn new(spec: &FuelResponseSpec, dt_s: f64) -> Self {
        let n = (spec.fuel_delay_s / dt_s).round() as usize;
        let alpha = if spec.boost_time_constant_s > 0.0 {
            1.0 - (-dt_s / spec.boost_time_constant_s).exp()
        } else {
            1.0
        };
        Self {
            buffer: vec![0.0; n.max(1)],
            head: 0,
            alpha,
            state: 0.0,
        }
    }

    /// Pushes the pedal position of this step and returns the effective fuelling throttle.
    #[inline]
    pub fn update(&mut self, throttle: f64) -> f64 {
        let delayed = if self.buffer.len() > 1 {
            let out = self.buffer[self.head];
            self.buffer[self.head] = throttle;
            // wrap without an integer division (this runs every step)
            self.head += 1;
            if self.head == self.buffer.len() {
                self.head = 0;
            }
            out
        } else {
            throttle
        };
        self.state += self.alpha * (delayed - self.state);
        self.state
    }

    /// The current effective throttle.
    pub fn value(&self) -> f64 {
        self.state
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_is_delayed_then_first_order() {
        let spec = FuelResponseSpec {
            fuel_delay_s: 0.05,
            boost_time_constant_s: 0.3,
        };
        let dt = 1e-3;
        let mut f = FuelResponse::new(&spec, dt);
        let mut out = Vec::new();
        for _ in 0..1000 {
            out.push(f.update(1.0));
        }
        assert_eq!(out[48], 0.0, "nothing before the dead time");
        // one time constant after the delay: 1 - 1/e
        let at_tau = out[50 + 300 - 1];
        assert!((at_tau - (1.0 - (-1.0f64).exp())).abs() < 5e-3, "{at_tau}");
        assert!(out.iter().all(|v| (0.0..=1.0).contains(v)));
    }
}
