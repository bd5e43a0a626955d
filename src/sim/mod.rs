//! Simulation: the plant state, the Adams-Bashforth integrator, one plant evaluation, and the
//! runners that drive it with a [`drivers::Driver`].
//!
//! | file | what it holds |
//! |---|---|
//! | `state.rs` | the state vector: engine speed, pose, distance, fuel and the energy integrals |
//! | `integrator.rs` | third-order Adams-Bashforth with a self-starting history |
//! | `plant.rs` | one plant evaluation: controls and ground in, state derivatives and step signals out |
//! | `run.rs` | [`run::Simulation`]: one checked step at a time, the driver's update rate |
//! | `relay.rs` | the relay-feedback run that measures the speed loop's ultimate gain and period |
//! | `maneuver.rs` | the source paper's scripted steering maneuver |
//! | `lap.rs` | dynamic laps: the PID path follower (or any driver) drives a course |
//! | `lap_splits.rs` | per-lap time, fuel, speed and cross-track figures of a multi-lap run |
//! | `replay_lap.rs` | laps driven by a replayed input table (`lap --replay`) |
//! | `audit.rs` | the energy audit every runner reports |
//! | `pace.rs`, `pedals.rs` | wall-clock pacing for live viewing; pedal-crossing counts |
//! | `signals.rs` | the signal list a run records |
//! | `files/` | the driver file: read, and written after `tracksim tune` |
//!
//! Runners depend on the plant and the integrator, never the other way round; analysis tools
//! built on runs (steady points, sweeps, tuning) are in [`crate::analysis`].

pub mod audit;
pub mod files;
pub mod integrator;
pub mod lap;
pub mod lap_splits;
pub mod maneuver;
pub mod pace;
pub mod pedals;
pub mod plant;
pub mod relay;
pub mod replay_lap;
pub mod run;
pub mod signals;
pub mod state;
