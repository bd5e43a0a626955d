//! `tracksim bands`: every parameter band of the vehicle, course and driver files.

use std::path::Path;

use serde::Serialize;

use crate::bands::list::{list, FileText, Group, Listed};
use crate::cli::VehicleSource;
use crate::sim::files::driver_file::{PID_FOLLOWER_NAME, PID_FOLLOWER_TOML};

/// What `tracksim bands --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct BandsReport {
    /// Every band, vehicle file first, then course, then driver, then the curvature group's
    /// GPS-receiver noise (no file: `tracksim ensemble --vary curvature` draws it).
    pub parameters: Vec<Listed>,
}

/// A course's segment-TOML name and text (a built-in name or a `.toml` file), `None` for a CSV
/// or GPX track (which carries no bands).
pub fn course_toml_text(name_or_path: &str) -> anyhow::Result<Option<(String, String)>> {
    if let Some((_, file, text)) = crate::course::builtin::BUILTIN
        .iter()
        .find(|b| b.0 == name_or_path)
    {
        return Ok(Some((format!("<embedded {file}>"), text.to_string())));
    }
    let path = Path::new(name_or_path);
    let is_toml = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("toml"));
    if !is_toml {
        return Ok(None);
    }
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("{}: cannot read course file: {e}", path.display()))?;
    Ok(Some((path.display().to_string(), text)))
}

/// The vehicle, course (when it is segment TOML) and driver files of a run, as text. `course`
/// is a built-in name or a file path; `driver` `None` is the embedded path follower.
pub fn input_files(
    vehicle: &VehicleSource,
    course: &str,
    driver: Option<&Path>,
) -> anyhow::Result<Vec<FileText>> {
    let mut files = vec![FileText {
        group: Group::Vehicle,
        name: vehicle.name.clone(),
        text: vehicle.text.clone(),
    }];
    if let Some((name, text)) = course_toml_text(course)? {
        files.push(FileText {
            group: Group::Course,
            name,
            text,
        });
    }
    let (name, text) = match driver {
        None => (PID_FOLLOWER_NAME.to_string(), PID_FOLLOWER_TOML.to_string()),
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p)
                .map_err(|e| anyhow::anyhow!("{}: cannot read driver file: {e}", p.display()))?,
        ),
    };
    files.push(FileText {
        group: Group::Driver,
        name,
        text,
    });
    Ok(files)
}

/// Lists the bands of `vehicle`, `course` (a built-in name or a file path) and `driver` (`None`:
/// the embedded path follower), and the curvature group's band.
pub fn run(
    vehicle: &VehicleSource,
    course: &str,
    driver: Option<&Path>,
) -> anyhow::Result<BandsReport> {
    let files = input_files(vehicle, course, driver)?;
    let mut parameters = list(&files)?;
    parameters.push(crate::ensemble::curvature::band());
    Ok(BandsReport { parameters })
}
