//! The engine, steering, resistance and surface tables of a vehicle file, read on their own.
//!
//! [`PlantPartsSpec`] deserialises only `[engine]`, `[steering]`, `[resistance]` and
//! `[surfaces.*]`; it does not deny unknown top-level tables, so the other tables of a vehicle
//! file (transmission, hull, …) pass through untouched and can be read by their own specs from
//! the same text. Inside each of these tables unknown keys are errors (`deny_unknown_fields`).

use std::collections::BTreeMap;

use serde::Deserialize;

use super::engine::EngineSpec;
use super::hull::resistance::ResistanceSpec;
use super::hull::steering::SteeringSpec;
use super::hull::surface::{Surface, SurfaceKind};
use crate::validate::{parse_toml, Checker, SpecError};

/// The default vehicle file, embedded so a bare run works from any folder.
pub const DEFAULT_VEHICLE_TOML: &str = super::BRADLEY_M2A2_TOML;
/// The name errors in [`DEFAULT_VEHICLE_TOML`] carry.
pub const DEFAULT_VEHICLE_FILE: &str = super::BRADLEY_M2A2_NAME;

/// `[engine]`, `[steering]`, `[resistance]` and `[surfaces.*]` of a vehicle file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
pub struct PlantPartsSpec {
    /// `[engine]`.
    pub engine: EngineSpec,
    /// `[steering]`.
    pub steering: SteeringSpec,
    /// `[resistance]`.
    pub resistance: ResistanceSpec,
    /// `[surfaces.<name>]`, by name (sorted, so iteration is deterministic).
    pub surfaces: BTreeMap<SurfaceKind, Surface>,
}

impl PlantPartsSpec {
    /// Parses and validates `text` (the contents of vehicle file `file`).
    pub fn from_toml(file: &str, text: &str) -> Result<Self, SpecError> {
        Self::checked(file, parse_toml(file, text)?)
    }

    /// The already parsed `spec` (from `file`), validated: [`PlantPartsSpec::from_toml`] after
    /// the parse.
    pub fn checked(file: &str, spec: Self) -> Result<Self, SpecError> {
        spec.validate(&Checker::new(file))?;
        Ok(spec)
    }

    /// The embedded default vehicle (M2A2 Bradley), parsed and validated.
    pub fn embedded_default() -> Result<Self, SpecError> {
        Self::from_toml(DEFAULT_VEHICLE_FILE, DEFAULT_VEHICLE_TOML)
    }

    /// Checks every table and that `resistance.surface` names one of the surfaces.
    pub fn validate(&self, c: &Checker) -> Result<(), SpecError> {
        self.engine.validate(&c.sub("engine"))?;
        self.steering.validate(&c.sub("steering"))?;
        self.resistance.validate(&c.sub("resistance"))?;
        if self.surfaces.is_empty() {
            return Err(c.error("surfaces", "needs at least one [surfaces.<name>] table"));
        }
        let sc = c.sub("surfaces");
        for (kind, s) in &self.surfaces {
            s.validate(&sc.sub(kind.name()))?;
        }
        if !self.surfaces.contains_key(&self.resistance.surface) {
            let names: Vec<&str> = self.surfaces.keys().map(|k| k.name()).collect();
            return Err(c.sub("resistance").error(
                "surface",
                format!(
                    "names `{}`, which is not a [surfaces.<name>] table; the file has: {}",
                    self.resistance.surface,
                    names.join(", ")
                ),
            ));
        }
        Ok(())
    }

    /// The surface `resistance.surface` names.
    pub fn default_surface(&self) -> Option<Surface> {
        self.surfaces.get(&self.resistance.surface).copied()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn embedded_default_parses_and_validates() {
        let p = PlantPartsSpec::embedded_default().unwrap();
        assert_eq!(p.resistance.surface, SurfaceKind::SecondaryRoad);
        let s = p.default_surface().unwrap();
        assert_eq!(s.mu_lateral, 0.6); // [@est-surface-coefficients] default μ
        for name in ["dry_paved", "secondary_road", "hard_dirt", "grass"] {
            let kind = SurfaceKind::from_name(name).unwrap();
            assert!(p.surfaces.contains_key(&kind), "{name}");
        }
    }

    #[test]
    fn other_top_level_tables_are_ignored() {
        let text = format!(
            "{DEFAULT_VEHICLE_TOML}\n[some_future_table]\nfoo = 1\n[hull_extra]\nmass_kg = 1.0\n"
        );
        assert!(PlantPartsSpec::from_toml("v.toml", &text).is_ok());
    }

    #[test]
    fn unknown_keys_inside_a_table_are_errors() {
        let text = DEFAULT_VEHICLE_TOML.replace("[steering]\n", "[steering]\nbogus = 1\n");
        assert_ne!(text, DEFAULT_VEHICLE_TOML);
        let e = PlantPartsSpec::from_toml("v.toml", &text)
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("v.toml") && e.contains("bogus"), "{e}");
    }

    #[test]
    fn a_missing_surface_is_named() {
        let mut p = PlantPartsSpec::embedded_default().unwrap();
        p.resistance.surface = SurfaceKind::Grass;
        p.surfaces.remove(&SurfaceKind::Grass);
        let e = p.validate(&Checker::new("v.toml")).unwrap_err().to_string();
        assert!(
            e.contains("resistance.surface") && e.contains("grass"),
            "{e}"
        );
        // a surface the model does not know is refused where the file names it
        let text =
            DEFAULT_VEHICLE_TOML.replace("surface = \"secondary_road\"", "surface = \"ice\"");
        assert_ne!(text, DEFAULT_VEHICLE_TOML);
        let e = PlantPartsSpec::from_toml("v.toml", &text)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("v.toml") && e.contains("surface") && e.contains("ice"),
            "{e}"
        );
        let mut p = PlantPartsSpec::embedded_default().unwrap();
        p.surfaces.get_mut(&SurfaceKind::Grass).unwrap().mu_lateral = 2.0;
        let e = p.validate(&Checker::new("v.toml")).unwrap_err().to_string();
        assert!(e.contains("surfaces.grass.mu_lateral"), "{e}");
    }
}
