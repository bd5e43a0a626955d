//! `tracksim quasi`: the source paper's quasi-dynamic method in Table 1's layout.

use clap::{Args, ValueEnum};
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};

use super::course_arg::{parse_speeds, CourseArgs, Speeds, TABLE1_SPEEDS};
use super::{print_json, VehicleSource};
use crate::quasi::{QuasiTable, Start};
use crate::vehicle::model::Vehicle;

/// How the quasi lap starts.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum StartChoice {
    /// From rest on the start line (default; what Table 1's average speeds imply).
    Standing,
    /// At the speed the lap ends with.
    Flying,
}

impl From<StartChoice> for Start {
    fn from(s: StartChoice) -> Self {
        match s {
            StartChoice::Standing => Start::Standing,
            StartChoice::Flying => Start::Flying,
        }
    }
}

/// Options of `tracksim quasi`.
#[derive(Debug, Clone, Args)]
pub struct QuasiArgs {
    /// The course.
    #[command(flatten)]
    pub course: CourseArgs,
    /// Target speeds, km/h, comma-separated.
    #[arg(long, default_value = TABLE1_SPEEDS, value_parser = parse_speeds, value_name = "KPH,...")]
    pub speeds: Speeds,
    /// How each lap starts.
    #[arg(long, value_enum, default_value_t = StartChoice::Standing)]
    pub start: StartChoice,
    /// Cap the lateral acceleration in turns at this many g (default: none, the paper's method:
    /// a turn is limited only by what the steady solver finds feasible). Use the driver file's
    /// `lateral_accel_max_g` (0.45) to compare with the dynamic laps on equal turn speeds.
    #[arg(long, value_name = "G", value_parser = parse_turn_limit)]
    pub turn_limit_g: Option<f64>,
    /// Worker threads, at least 1 (default: the TRACKSIM_THREADS environment variable, else
    /// all cores). Results do not depend on it.
    #[arg(long, value_name = "N", env = crate::parallel::THREADS_ENV, value_parser = crate::parallel::parse_threads)]
    pub threads: Option<usize>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

fn parse_turn_limit(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(g) if g > 0.0 && g.is_finite() => Ok(g),
        _ => Err(format!("`{s}` is not a positive lateral acceleration in g")),
    }
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &QuasiArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    let course = args.course.load()?;
    let threads = crate::parallel::threads_or_default(args.threads);
    let rep = crate::jobs::quasi::run(
        &v,
        &course,
        &args.speeds.0,
        args.start.into(),
        args.turn_limit_g,
        threads,
    )?;
    if args.json {
        return print_json(&rep);
    }
    print_table(&rep.table, args.turn_limit_g);
    println!(
        "{} of {} steady points solved ({} infeasible), speed limits in {:.2} s; whole run {:.2} s",
        rep.tables.computed,
        rep.tables.entries,
        rep.tables.infeasible,
        rep.tables.build_s,
        rep.wall_time_s
    );
    Ok(())
}

fn print_table(t: &QuasiTable, turn_limit_g: Option<f64>) {
    let cap = turn_limit_g.map_or(String::new(), |g| format!(", turns capped at {g} g"));
    println!(
        "Quasi-dynamic {} ({:?} start{cap}); paper = source paper Table 1",
        t.course, t.start
    );
    let mut table = Table::new();
    table.load_preset(UTF8_FULL_CONDENSED);
    table.set_header(vec![
        "Vtarget\nkm/h",
        "W/O steer\nVavg km/h",
        "W/O steer\nL/100 km",
        "With steer\nVavg km/h",
        "With steer\nL/100 km",
        "Steer Δ\n%",
        "paper W/O\nVavg | L/100 km",
        "paper with\nVavg | L/100 km",
        "paper Δ\n%",
    ]);
    for r in &t.rows {
        let (pn, ps, pd) = match &r.paper {
            Some(p) => (
                format!(
                    "{:.1} | {:.1}",
                    p.no_steer.avg_speed_kph, p.no_steer.fuel_l_per_100km
                ),
                format!(
                    "{:.1} | {:.1}",
                    p.steer.avg_speed_kph, p.steer.fuel_l_per_100km
                ),
                format!("{:.1}", p.steer_delta_pct),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        table.add_row(vec![
            format!("{:.0}", r.target_kph),
            format!("{:.1}", r.no_steer.avg_speed_kph),
            format!("{:.1}", r.no_steer.fuel_l_per_100km),
            format!("{:.1}", r.steer.avg_speed_kph),
            format!("{:.1}", r.steer.fuel_l_per_100km),
            format!("{:.1}", r.steer_delta_pct),
            pn,
            ps,
            pd,
        ]);
    }
    println!("{table}");
}
