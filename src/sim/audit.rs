//! The energy audit of a run: fuel energy x engine efficiency (the indicated work) must equal the
//! losses plus the work against each resistance plus the change of kinetic energy.
//!
//! ```text
//! W_ind = W_friction + W_fan+acc + W_transmission + W_rolling + W_grade + W_aero
//!       + W_centrifugal + W_steer + W_slip + W_brake + dKE
//! ```
//!
//! Every term is integrated with the same Adams-Bashforth steps as the motion, but the kinetic
//! energy is evaluated from the states at the two ends, so the closure tests the integration and
//! the consistency of the nine simultaneous equations, not just bookkeeping.

use serde::Serialize;

use super::state::idx;

/// Work terms between two instants, J (and the closure error).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EnergyAudit {
    /// Fuel energy (mass x lower heating value), J.
    pub fuel_j: f64,
    /// Indicated work (fuel energy x indicated efficiency), J.
    pub indicated_j: f64,
    /// Engine friction, J.
    pub friction_j: f64,
    /// Cooling fan and accessories, J.
    pub fan_accessories_j: f64,
    /// Transmission and final-drive losses, J.
    pub transmission_j: f64,
    /// Rolling resistance, J.
    pub rolling_j: f64,
    /// Grade (potential energy gained), J.
    pub grade_j: f64,
    /// Aerodynamic drag, J.
    pub aero_j: f64,
    /// Longitudinal drag of the shifted turn centre, J.
    pub centrifugal_j: f64,
    /// Merritt turning moment, J.
    pub steering_moment_j: f64,
    /// Track slip of the effective tread, J.
    pub track_slip_j: f64,
    /// Service brakes, J.
    pub brakes_j: f64,
    /// Change of kinetic energy (engine, sprockets and tracks, hull translation and yaw), J.
    pub kinetic_change_j: f64,
    /// `(indicated - sum of the rest) / indicated`.
    pub closure_error: f64,
}

impl EnergyAudit {
    /// The audit between ledger snapshots `a` and `b` (state vectors) with kinetic energies
    /// `ke_a`, `ke_b`.
    pub fn between(a: &[f64], b: &[f64], ke_a: f64, ke_b: f64) -> Self {
        let d = |i: usize| b[i] - a[i];
        let mut audit = Self {
            fuel_j: d(idx::E_FUEL),
            indicated_j: d(idx::E_INDICATED),
            friction_j: d(idx::E_FRICTION),
            fan_accessories_j: d(idx::E_AUX),
            transmission_j: d(idx::E_TRANSMISSION),
            rolling_j: d(idx::E_ROLLING),
            grade_j: d(idx::E_GRADE),
            aero_j: d(idx::E_AERO),
            centrifugal_j: d(idx::E_CENTRIFUGAL),
            steering_moment_j: d(idx::E_STEER),
            track_slip_j: d(idx::E_SLIP),
            brakes_j: d(idx::E_BRAKE),
            kinetic_change_j: ke_b - ke_a,
            closure_error: 0.0,
        };
        audit.closure_error = (audit.indicated_j - audit.sinks_j()) / audit.indicated_j;
        audit
    }

    /// Sum of every sink and the kinetic energy change, J.
    pub fn sinks_j(&self) -> f64 {
        self.friction_j
            + self.fan_accessories_j
            + self.transmission_j
            + self.rolling_j
            + self.grade_j
            + self.aero_j
            + self.centrifugal_j
            + self.steering_moment_j
            + self.track_slip_j
            + self.brakes_j
            + self.kinetic_change_j
    }
}
