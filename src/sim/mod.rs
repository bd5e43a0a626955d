//! Simulation: the plant state, the Adams-Bashforth integrator, one plant evaluation, and the
//! runners that drive it with a [`drivers::Driver`].

pub mod audit;
pub mod breakdown;
pub mod driver_file;
pub mod integrator;
pub mod lap;
pub mod maneuver;
pub mod pace;
pub mod pedals;
pub mod performance;
pub mod plant;
pub mod run;
pub mod signals;
pub mod state;
pub mod steady;
pub mod tune;
pub mod tune_file;
