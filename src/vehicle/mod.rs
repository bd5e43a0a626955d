//! The plant, one file per subsystem.

pub mod transmission;
