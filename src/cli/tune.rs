//! `tracksim tune`: relay tests of the speed loop at several target speeds, written to a driver
//! file as its gain schedule.

use std::path::PathBuf;

use clap::Args;
use drivers::TuningRule;
use serde::Serialize;

use super::lap::load_driver;
use super::{print_json, VehicleSource};
use crate::analysis::tune::tune_schedule;
use crate::sim::files::driver_file::{DriverFile, SchedulePoint, PID_FOLLOWER_TOML};
use crate::sim::files::tune_file::write_driver_file;
use crate::sim::relay::RELAY_STEP_S;
use crate::vehicle::model::Vehicle;

/// Options of `tracksim tune`.
#[derive(Debug, Clone, Args)]
pub struct TuneArgs {
    /// Target speeds of the relay tests, km/h, increasing.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "15,20,25,30,35,40,45,50",
        value_name = "KPH,..."
    )]
    pub speeds: Vec<f64>,
    /// Rule turning Ku, Tu into PID gains: pessen, some-overshoot or no-overshoot.
    #[arg(long, default_value = "no-overshoot", value_parser = parse_rule)]
    pub rule: TuningRule,
    /// Input driver file whose other parameters are copied. Default: the embedded one.
    #[arg(long, value_name = "FILE")]
    pub driver: Option<PathBuf>,
    /// Write the driver file here (default: print it on stdout).
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Worker threads, at least 1 (default: the TRACKSIM_THREADS environment variable, else
    /// all cores). Results do not depend on it.
    #[arg(long, value_name = "N", env = crate::parallel::THREADS_ENV, value_parser = crate::parallel::parse_threads)]
    pub threads: Option<usize>,
    /// Print one JSON object (the schedule and the gains) instead of the table.
    #[arg(long)]
    pub json: bool,
}

fn parse_rule(s: &str) -> Result<TuningRule, String> {
    TuningRule::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = TuningRule::ALL.iter().map(|r| r.name()).collect();
        format!("unknown rule `{s}`; expected one of {}", names.join(", "))
    })
}

#[derive(Serialize)]
struct Row {
    speed_kph: f64,
    ku: f64,
    tu_s: f64,
    tu_slowest_s: f64,
    bias_throttle: f64,
    kp: f64,
    ki: f64,
    kd: f64,
}

#[derive(Serialize)]
struct Report<'a> {
    rule: &'a str,
    out: Option<String>,
    schedule: Vec<Row>,
}

/// The command line that reproduces this run, for the file header (no dates, no paths of
/// temporary files beyond what the user typed).
fn command_line(args: &TuneArgs) -> String {
    let speeds: Vec<String> = args.speeds.iter().map(|s| format!("{s}")).collect();
    let mut c = format!(
        "tracksim tune --speeds {} --rule {}",
        speeds.join(","),
        args.rule.name()
    );
    if let Some(d) = &args.driver {
        c.push_str(&format!(" --driver {}", d.display()));
    }
    c
}

/// Relay-tests the speed loop of `v` at `speeds` (km/h) and writes the driver file: `input`'s
/// other tables, the measured schedule, `rule`, and `command` in the header. The text is parsed
/// back (as `name`) before it is returned: what we write must read back, or a lap would refuse
/// it. The relay tests run on `threads` workers. Returns the schedule, the text and the parsed
/// file.
pub(crate) fn tuned_driver(
    v: &Vehicle,
    input: &str,
    speeds: &[f64],
    rule: TuningRule,
    command: &str,
    name: &str,
    threads: usize,
) -> anyhow::Result<(Vec<SchedulePoint>, String, DriverFile)> {
    let schedule = tune_schedule(v, speeds, RELAY_STEP_S, threads)?;
    let text = write_driver_file(input, &schedule, rule, command);
    let parsed = DriverFile::parse(name, &text)?;
    Ok((schedule, text, parsed))
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &TuneArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    // Validate the input first: a bad driver file should not cost a minute of relay tests.
    load_driver(args.driver.as_deref())?;
    let input = match &args.driver {
        None => PID_FOLLOWER_TOML.to_string(),
        Some(p) => std::fs::read_to_string(p)?,
    };
    if args.speeds.is_empty() {
        anyhow::bail!("--speeds needs at least one speed");
    }
    if args
        .speeds
        .windows(2)
        .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        anyhow::bail!(
            "--speeds must be strictly increasing, found {:?}",
            args.speeds
        );
    }
    let name = args
        .out
        .as_ref()
        .map_or("<tune output>".to_string(), |p| p.display().to_string());
    let (schedule, text, written) = tuned_driver(
        &v,
        &input,
        &args.speeds,
        args.rule,
        &command_line(args),
        &name,
        crate::parallel::threads_or_default(args.threads),
    )?;
    match &args.out {
        Some(p) => crate::files::write_replacing(p, text.as_bytes())
            .map_err(|e| anyhow::anyhow!("{}: cannot write driver file: {e}", p.display()))?,
        None if !args.json => print!("{text}"),
        None => {}
    }
    if args.json {
        let rows = schedule.iter().map(|p| row(&written, p)).collect();
        return print_json(&Report {
            rule: args.rule.name(),
            out: args.out.as_ref().map(|p| p.display().to_string()),
            schedule: rows,
        });
    }
    if let Some(p) = &args.out {
        println!(
            "Relay tests, rule {}, written to {}",
            args.rule.name(),
            p.display()
        );
        println!("  km/h      Ku     Tu s  Tu slowest s   bias      Kp      Ki      Kd");
        for p in &schedule {
            let r = row(&written, p);
            println!(
                "  {:4.0} {:7.4} {:8.3} {:13.3} {:6.3} {:7.4} {:7.4} {:7.4}",
                r.speed_kph, r.ku, r.tu_s, r.tu_slowest_s, r.bias_throttle, r.kp, r.ki, r.kd
            );
        }
    }
    Ok(())
}

fn row(d: &DriverFile, p: &SchedulePoint) -> Row {
    let g = d.speed_gains(crate::sim::relay::UltimateGain {
        ku: p.ku,
        tu: p.tu,
        tu_slowest: p.tu_integral(),
        bias_throttle: p.bias_throttle,
    });
    Row {
        speed_kph: p.speed_kph,
        ku: p.ku,
        tu_s: p.tu,
        tu_slowest_s: p.tu_integral(),
        bias_throttle: p.bias_throttle,
        kp: g.kp,
        ki: g.ki,
        kd: g.kd,
    }
}
