//! The file formats the runners read and `tracksim tune` writes: the PID path follower's driver
//! file.
//!
//! | file | what it holds |
//! |---|---|
//! | `driver_file.rs` | reading and checking a driver file (`drivers/pid-follower.toml`) |
//! | `tune_file.rs` | writing one after `tracksim tune`, with the measured gain schedule |

pub mod driver_file;
pub mod tune_file;
