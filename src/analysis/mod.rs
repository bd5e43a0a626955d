//! Analysis tools built on the vehicle model and the runners: what an engineer asks of the model
//! besides a lap.
//!
//! | file | what it holds |
//! |---|---|
//! | `steady.rs` | one steady operating point (all accelerations zero) at a speed, grade and radius |
//! | `performance.rs` | the validation sweeps: top speed, speed on grade, 0-48 km/h, radius sweep |
//! | `tune.rs` | the speed loop's gain schedule over target speeds (`tracksim tune`) |
//! | `breakdown.rs` | a lap's fuel split by where the energy went |
//!
//! These read the model and the runners of [`crate::sim`]; nothing in `sim` reads them.

pub mod breakdown;
pub mod performance;
pub mod steady;
pub mod tune;
