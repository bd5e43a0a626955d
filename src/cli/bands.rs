//! `tracksim bands`: every parameter band of the vehicle, course and driver files.

use std::path::PathBuf;

use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use serde::Serialize;

use super::course_arg::CourseArgs;
use super::{print_json, VehicleSource};
use crate::bands::list::{list, FileText, Group, Listed};
use crate::sim::files::driver_file::{PID_FOLLOWER_NAME, PID_FOLLOWER_TOML};

/// Options of `tracksim bands`.
#[derive(Debug, Clone, Args)]
pub struct BandsArgs {
    /// The course whose bands are listed (segment TOML; a CSV or GPX track has none).
    #[command(flatten)]
    pub course: CourseArgs,
    /// Driver file (TOML). Default: the embedded drivers/pid-follower.toml.
    #[arg(long, value_name = "FILE")]
    pub driver: Option<PathBuf>,
    /// Print one JSON object (`parameters`) instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// What `tracksim bands --json` prints.
#[derive(Debug, Serialize)]
pub struct BandsReport {
    /// Every band, vehicle file first, then course, then driver.
    pub parameters: Vec<Listed>,
}

/// The vehicle, course and driver files of a run, as text.
pub fn input_files(
    vehicle: &VehicleSource,
    course: &CourseArgs,
    driver: Option<&std::path::Path>,
) -> anyhow::Result<Vec<FileText>> {
    let mut files = vec![FileText {
        group: Group::Vehicle,
        name: vehicle.name.clone(),
        text: vehicle.text.clone(),
    }];
    if let Some((name, text)) = course.toml_text()? {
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

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &BandsArgs) -> anyhow::Result<()> {
    let files = input_files(vehicle, &args.course, args.driver.as_deref())?;
    let parameters = list(&files)?;
    if args.json {
        return print_json(&BandsReport { parameters });
    }
    let mut table = Table::new();
    table.load_preset(UTF8_FULL_CONDENSED);
    table.set_header(vec![
        "name", "file", "key", "nominal", "low", "high", "shape", "source",
    ]);
    for l in &parameters {
        let p = &l.parameter;
        table.add_row(vec![
            p.name.clone(),
            p.file.clone(),
            p.key.clone(),
            format!("{}", p.nominal),
            format!("{}", p.low),
            format!("{}", p.high),
            format!(
                "{}{}",
                serde_json::to_value(p.distribution)?.as_str().unwrap_or(""),
                match p.applies {
                    crate::bands::Applies::Value => "",
                    crate::bands::Applies::Scale => " (scale)",
                    crate::bands::Applies::Shift => " (shift)",
                }
            ),
            p.source.clone(),
        ]);
    }
    println!("{} bands", parameters.len());
    println!("{table}");
    Ok(())
}
