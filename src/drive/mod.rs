//! `tracksim drive`: a person in the loop. The interactive driver ([`drivers::interactive`])
//! steers the fully dynamic model round a course at real time, from the terminal's keyboard, a
//! gamepad or a script; a heads-up panel shows speed, engine, range, fuel, cross-track error and
//! lap progress; every driver input can be logged in the replay format, so `tracksim lap
//! --replay` re-drives the same run bit for bit.

#[cfg(feature = "gamepad")]
pub mod gamepad;
pub mod hud;
pub mod log;
pub mod pacing;
pub mod recorders;
pub mod session;
pub mod terminal;
