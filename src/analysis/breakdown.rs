//! Where a run's fuel went: the energy audit's sinks expressed in litres.
//!
//! The engine turns fuel into indicated work with its indicated efficiency; every joule of
//! indicated work ends in one sink of the audit ([`EnergyAudit`]). Each sink is charged the
//! share of the fuel equal to its share of the indicated work,
//! `fuel_i = fuel * W_i / W_ind`, so the shares add up to the fuel burnt (to the audit's
//! closure error). The steering share is the Merritt moment's work plus the longitudinal drag
//! of the shifted turn centre plus the tracks' slip work: everything a straight run would not
//! pay. "Idle" is different in kind: the fuel burnt while the throttle was closed (the idle
//! governor fuelling), a part of the total counted by time, not a sink.

use serde::Serialize;

use crate::sim::audit::EnergyAudit;

/// Fuel per sink, L.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct FuelBreakdown {
    /// Rolling resistance.
    pub rolling_l: f64,
    /// Grade (net potential energy gained; near zero over a closed loop).
    pub grade_l: f64,
    /// Aerodynamic drag.
    pub aero_l: f64,
    /// Steering: Merritt moment, shifted-centre drag and track slip.
    pub steering_l: f64,
    /// Transmission and final-drive losses.
    pub transmission_l: f64,
    /// Service brakes.
    pub braking_l: f64,
    /// Cooling fan and accessories.
    pub accessories_l: f64,
    /// Engine friction and pumping.
    pub engine_friction_l: f64,
    /// Kinetic energy left in the vehicle at the end (the standing start's acceleration).
    pub kinetic_l: f64,
    /// Fuel burnt with the throttle closed (idle governor), L: part of the total, by time.
    pub idle_l: f64,
}

impl FuelBreakdown {
    /// The breakdown of `fuel_l` litres by `audit`, with `idle_l` burnt at closed throttle.
    pub fn from_audit(audit: &EnergyAudit, fuel_l: f64, idle_l: f64) -> Self {
        let per_j = if audit.indicated_j > 0.0 {
            fuel_l / audit.indicated_j
        } else {
            0.0
        };
        Self {
            rolling_l: audit.rolling_j * per_j,
            grade_l: audit.grade_j * per_j,
            aero_l: audit.aero_j * per_j,
            steering_l: (audit.steering_moment_j + audit.centrifugal_j + audit.track_slip_j)
                * per_j,
            transmission_l: audit.transmission_j * per_j,
            braking_l: audit.brakes_j * per_j,
            accessories_l: audit.fan_accessories_j * per_j,
            engine_friction_l: audit.friction_j * per_j,
            kinetic_l: audit.kinetic_change_j * per_j,
            idle_l,
        }
    }

    /// Sum of the sinks (everything but `idle_l`), L.
    pub fn sinks_l(&self) -> f64 {
        self.rolling_l
            + self.grade_l
            + self.aero_l
            + self.steering_l
            + self.transmission_l
            + self.braking_l
            + self.accessories_l
            + self.engine_friction_l
            + self.kinetic_l
    }
}
