//! The `--course` and `--direction` options shared by the commands that drive a course.

use clap::{Args, ValueEnum};

use crate::course::{Course, Direction};

/// Driving direction round a loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DirectionChoice {
    /// Clockwise seen from above.
    Cw,
    /// Counter-clockwise.
    Ccw,
}

/// Which course, which way round.
#[derive(Debug, Clone, Args)]
pub struct CourseArgs {
    /// Course: a built-in name (munson, straight-2km, circle-50m, figure-eight, grade-ramp,
    /// double-lane-change) or a CSV / GPX / segment-TOML file.
    #[arg(long, default_value = "munson", value_name = "NAME|PATH")]
    pub course: String,
    /// Direction round a loop (default: the course file's own direction; Munson: clockwise, as
    /// the paper's Table 1).
    #[arg(long, value_enum)]
    pub direction: Option<DirectionChoice>,
}

impl CourseArgs {
    /// Loads the course and turns it the asked way round.
    pub fn load(&self) -> anyhow::Result<Course> {
        let direction = self.direction.map(|d| match d {
            DirectionChoice::Cw => Direction::Cw,
            DirectionChoice::Ccw => Direction::Ccw,
        });
        crate::jobs::inputs::load_course(&self.course, direction)
    }
}

/// A list of target speeds, km/h.
#[derive(Debug, Clone, PartialEq)]
pub struct Speeds(pub Vec<f64>);

/// Parses a comma-separated list of target speeds, km/h (each positive and finite).
pub fn parse_speeds(s: &str) -> Result<Speeds, String> {
    let v: Result<Vec<f64>, String> = s
        .split(',')
        .map(|x| {
            let t = x.trim();
            t.parse::<f64>()
                .map_err(|_| format!("`{t}` is not a positive speed in km/h"))
        })
        .collect();
    let v = v?;
    crate::jobs::inputs::check_speeds(&v)?;
    Ok(Speeds(v))
}

/// The paper's Table 1 targets, km/h.
pub const TABLE1_SPEEDS: &str = "15,20,25,30,35,40,45,50";
