//! The plant, one file per subsystem.

pub mod engine;
pub mod parts_spec;
pub mod resistance;
pub mod steering;
pub mod surface;
pub mod table;
pub mod transmission;
