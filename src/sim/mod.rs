//! Simulation: the plant state, the Adams-Bashforth integrator, one plant evaluation, and the
//! runners that drive it with a [`drivers::Driver`].

pub mod integrator;
pub mod plant;
pub mod run;
pub mod state;
