//! The plant, one module per link of the power chain, in the order power flows:
//!
//! ```text
//! engine -> transmission -> drivetrain -> hull
//! ```
//!
//! | module | what it holds |
//! |---|---|
//! | [`engine`] | the diesel on its command schedule: torque, friction, fan and accessories, fuel; its `[engine]` spec and checks apart ([`engine::spec`]) |
//! | [`transmission`] | the HMPT500-3: gear network, hydrostatic units, ranges, losses, the ratio controller |
//! | [`drivetrain`] | the nine simultaneous equations joining engine, sprockets and hull accelerations |
//! | [`hull`] | the planar body, its resistances and Merritt steering on the ground under it |
//! | [`model`] | the whole [`model::Vehicle`], built and checked from one vehicle file |
//! | [`parts_spec`] | the engine, steering, resistance and surface tables of a vehicle file read on their own |

pub mod drivetrain;
pub mod engine;
pub mod hull;
pub mod model;
pub mod parts_spec;
pub mod transmission;

use serde::Deserialize;

use crate::validate::{parse_toml, Checker, SpecError};
use transmission::spec::TransmissionSpec;
use transmission::Transmission;

/// The default vehicle file (M2A2 Bradley), embedded so a bare `tracksim` run works anywhere.
pub const BRADLEY_M2A2_TOML: &str = include_str!("../../vehicles/bradley-m2a2.toml");
/// Name used in errors for the embedded default vehicle.
pub const BRADLEY_M2A2_NAME: &str = "<embedded vehicles/bradley-m2a2.toml>";

/// `[running_gear]`: sprocket and track geometry.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunningGearSpec {
    /// Sprocket pitch radius, m.
    pub sprocket_radius_m: f64,
    /// Sprocket, track and road-wheel inertia per side, lumped at the sprocket, kg·m².
    pub sprocket_inertia_kgm2: f64,
}

/// The parts of a vehicle file the transmission needs; other tables are ignored here.
#[derive(Debug, Clone, Deserialize)]
pub struct TransmissionFile {
    /// `[running_gear]`.
    pub running_gear: RunningGearSpec,
    /// `[transmission]`.
    pub transmission: TransmissionSpec,
}

impl TransmissionFile {
    /// Parses and builds the transmission of a vehicle file.
    pub fn load(file: &str, text: &str) -> Result<(Self, Transmission), SpecError> {
        Self::build(file, parse_toml(file, text)?)
    }

    /// Checks the running gear of the already parsed `f` (from `file`) and builds its
    /// transmission: [`TransmissionFile::load`] after the parse.
    pub fn build(file: &str, f: TransmissionFile) -> Result<(Self, Transmission), SpecError> {
        let rc = Checker::new(file).sub("running_gear");
        rc.positive("sprocket_radius_m", f.running_gear.sprocket_radius_m)?;
        rc.non_negative(
            "sprocket_inertia_kgm2",
            f.running_gear.sprocket_inertia_kgm2,
        )?;
        let t = Transmission::from_spec(&f.transmission, file)?;
        Ok((f, t))
    }
}
