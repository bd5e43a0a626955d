//! The whole vehicle: every subsystem built from one vehicle file and checked on load.

use std::collections::BTreeMap;

use serde::Deserialize;

use super::drivetrain::DrivetrainParams;
use super::engine::fuel_response::FuelResponseSpec;
use super::engine::Engine;
use super::hull::resistance::Resistance;
use super::hull::steering::Steering;
use super::hull::surface::{Surface, SurfaceKind};
use super::hull::HullSpec;
use super::parts_spec::PlantPartsSpec;
use super::transmission::controller::RangeSchedule;
use super::transmission::Transmission;
use super::{TransmissionFile, BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML};
use crate::bands::syntax::deserialize_three_without_bands;
use crate::validate::{parse_toml, Checker, SpecError};

#[derive(Debug, Clone, Deserialize)]
struct CoreSpec {
    name: String,
    hull: HullSpec,
}

/// A built vehicle, ready to simulate.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Display name.
    pub name: String,
    /// The file it came from (for errors and reports).
    pub file: String,
    /// Engine.
    pub engine: Engine,
    /// How fast the engine's fuelling follows the throttle.
    pub engine_response: FuelResponseSpec,
    /// Transmission.
    pub transmission: Transmission,
    /// Ratio coordinate, range selection and stroke allocation.
    pub schedule: RangeSchedule,
    /// Merritt steering.
    pub steering: Steering,
    /// Rolling, grade and aerodynamic resistance.
    pub resistance: Resistance,
    /// Surfaces by kind.
    pub surfaces: BTreeMap<SurfaceKind, Surface>,
    /// The default surface (`resistance.surface`; the file is checked to have it).
    pub default_surface: SurfaceKind,
    /// Hull constants.
    pub hull: HullSpec,
    /// Drivetrain inertias and geometry.
    pub drivetrain: DrivetrainParams,
}

impl Vehicle {
    /// Parses, checks and builds every subsystem of vehicle file `file` with contents `text`.
    pub fn load(file: &str, text: &str) -> Result<Self, SpecError> {
        // One parse of the file for its three readers (name and hull, transmission and running
        // gear, the plant parts). Where that one parse cannot stand for three (an error, a band
        // stripping does not simply delete), each is parsed on its own as before, so every
        // error is the one it was.
        let (core, tf, parts) =
            match deserialize_three_without_bands::<CoreSpec, TransmissionFile, PlantPartsSpec>(
                file, text,
            )? {
                Some((core, tf, parts)) => (core, Some(tf), Some(parts)),
                None => (parse_toml(file, text)?, None, None),
            };
        let c = Checker::new(file);
        let hc = c.sub("hull");
        hc.positive("mass_kg", core.hull.mass_kg)?;
        hc.positive("yaw_inertia_kgm2", core.hull.yaw_inertia_kgm2)?;
        hc.non_negative("brake_torque_max_nm", core.hull.brake_torque_max_nm)?;
        hc.positive("length_m", core.hull.length_m)?;
        hc.positive("width_m", core.hull.width_m)?;
        hc.positive("height_m", core.hull.height_m)?;
        let (tf, transmission) = match tf {
            Some(tf) => TransmissionFile::build(file, tf)?,
            None => TransmissionFile::load(file, text)?,
        };
        let parts = match parts {
            Some(parts) => PlantPartsSpec::checked(file, parts)?,
            None => PlantPartsSpec::from_toml(file, text)?,
        };
        let engine = Engine::from_spec(&parts.engine, &c.sub("engine"))?;
        let steering = Steering::from_spec(&parts.steering, &c.sub("steering"))?;
        let resistance = Resistance::from_spec(&parts.resistance, &c.sub("resistance"))?;
        let schedule = RangeSchedule::new(&transmission);
        let drivetrain = DrivetrainParams {
            engine_inertia_kgm2: engine.total_inertia_kgm2(),
            sprocket_inertia_kgm2: tf.running_gear.sprocket_inertia_kgm2,
            mass_kg: core.hull.mass_kg,
            yaw_inertia_kgm2: core.hull.yaw_inertia_kgm2,
            sprocket_radius_m: tf.running_gear.sprocket_radius_m,
            tread_m: steering.tread_m(),
            effective_tread_m: steering.effective_tread_m(),
        };
        Ok(Self {
            name: core.name,
            file: file.to_string(),
            engine,
            engine_response: parts.engine.response,
            transmission,
            schedule,
            steering,
            resistance,
            default_surface: parts.resistance.surface,
            surfaces: parts.surfaces,
            hull: core.hull,
            drivetrain,
        })
    }

    /// The embedded M2A2 Bradley.
    pub fn bradley() -> Result<Self, SpecError> {
        Self::load(BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML)
    }

    /// The surfaces the vehicle file has, by name, comma-separated.
    fn surface_names(&self) -> String {
        let names: Vec<&str> = self.surfaces.keys().map(|k| k.name()).collect();
        names.join(", ")
    }

    /// The coefficients of surface `kind`, or an error listing the file's surfaces.
    pub fn surface(&self, kind: SurfaceKind) -> Result<Surface, SpecError> {
        self.surfaces.get(&kind).copied().ok_or_else(|| {
            Checker::new(&self.file).error(
                "surfaces",
                format!(
                    "has no [surfaces.{kind}] table; known surfaces: {}",
                    self.surface_names()
                ),
            )
        })
    }

    /// The surface called `name` (a command-line or report name), or an error listing the file's
    /// surfaces.
    pub fn surface_named(&self, name: &str) -> Result<SurfaceKind, SpecError> {
        SurfaceKind::from_name(name)
            .filter(|k| self.surfaces.contains_key(k))
            .ok_or_else(|| {
                Checker::new(&self.file).error(
                    "surfaces",
                    format!(
                        "unknown surface `{name}`; known surfaces: {}",
                        self.surface_names()
                    ),
                )
            })
    }

    /// Sprocket pitch radius, m.
    pub fn sprocket_radius_m(&self) -> f64 {
        self.drivetrain.sprocket_radius_m
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_parse_gives_the_three_parts_of_separate_parses() {
        let (file, text) = (BRADLEY_M2A2_NAME, BRADLEY_M2A2_TOML);
        let (core, tf, parts) =
            deserialize_three_without_bands::<CoreSpec, TransmissionFile, PlantPartsSpec>(
                file, text,
            )
            .unwrap()
            .expect("the embedded vehicle is read from one parse");
        let core_alone: CoreSpec = parse_toml(file, text).unwrap();
        let tf_alone: TransmissionFile = parse_toml(file, text).unwrap();
        let parts_alone: PlantPartsSpec = parse_toml(file, text).unwrap();
        assert_eq!(format!("{core:?}"), format!("{core_alone:?}"));
        assert_eq!(format!("{tf:?}"), format!("{tf_alone:?}"));
        assert_eq!(parts, parts_alone);
    }

    #[test]
    fn the_embedded_bradley_builds() {
        let v = Vehicle::bradley().unwrap();
        assert_eq!(v.hull.mass_kg, 30100.0);
        assert!(v.surfaces.contains_key(&v.default_surface));
        assert!(v
            .surface_named("no-such")
            .unwrap_err()
            .to_string()
            .contains("secondary_road"));
        assert_eq!(v.surface_named("grass").unwrap(), SurfaceKind::Grass);
    }

    #[test]
    fn a_bad_hull_value_names_its_key() {
        let text = BRADLEY_M2A2_TOML.replacen("mass_kg = 30100.0", "mass_kg = -1.0", 1);
        let e = Vehicle::load("v.toml", &text).unwrap_err().to_string();
        assert!(e.contains("v.toml") && e.contains("hull.mass_kg"), "{e}");
    }
}
