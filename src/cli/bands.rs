//! `tracksim bands`: every parameter band of the vehicle, course and driver files, as a table
//! or `--json` (the listing is `jobs::bands`).

use std::path::PathBuf;

use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};

use super::course_arg::CourseArgs;
use super::{print_json, VehicleSource};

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

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &BandsArgs) -> anyhow::Result<()> {
    let rep = crate::jobs::bands::run(vehicle, &args.course.course, args.driver.as_deref())?;
    if args.json {
        return print_json(&rep);
    }
    let parameters = rep.parameters;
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
