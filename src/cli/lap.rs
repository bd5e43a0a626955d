//! `tracksim lap`: dynamic laps with the PID path follower.

use std::path::PathBuf;

use clap::Args;

use super::course_arg::CourseArgs;
use super::record_run::{course_geometry, RecordTarget, RunRecorder};
use super::{print_json, VehicleSource};
pub use crate::jobs::inputs::load_driver;
use crate::jobs::lap::{lap_options, load_replay, run_name, run_recorded};
use crate::sim::lap::LapReport;
use crate::vehicle::model::Vehicle;

/// Options of `tracksim lap`.
#[derive(Debug, Clone, Args)]
pub struct LapArgs {
    /// The course and the direction round it.
    #[command(flatten)]
    pub course: CourseArgs,
    /// Target speed, km/h.
    #[arg(long, default_value_t = 30.0, value_name = "KPH")]
    pub speed_kph: f64,
    /// Laps to measure (closed courses), after a 300 m run-in.
    #[arg(long, default_value_t = 1, value_name = "N")]
    pub laps: usize,
    /// Write every signal and the course to this Rerun recording (.rrd).
    #[arg(long, value_name = "FILE", conflicts_with = "connect")]
    pub rrd: Option<PathBuf>,
    /// Stream the same signals live to a running Rerun viewer at this gRPC URL (default: the
    /// Rerun default, rerun+http://127.0.0.1:9876/proxy; start a viewer with `rerun`).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = crate::record::DEFAULT_VIEWER_URL)]
    pub connect: Option<String>,
    /// Write every signal as CSV (one row per recorded step, a header naming each signal with its
    /// unit) to this file instead of a Rerun recording.
    #[arg(long, value_name = "FILE", conflicts_with_all = ["rrd", "connect"])]
    pub csv: Option<PathBuf>,
    /// Pace the simulation to the wall clock, so a person can watch the driver work.
    #[arg(long)]
    pub realtime: bool,
    /// Recording rate, Hz.
    #[arg(long, default_value_t = crate::record::DEFAULT_RECORD_RATE_HZ, value_name = "HZ")]
    pub record_hz: f64,
    /// Driver file (TOML): lateral and speed-planning parameters and the speed-loop gain
    /// schedule. Default: the embedded drivers/pid-follower.toml.
    #[arg(long, value_name = "FILE")]
    pub driver: Option<PathBuf>,
    /// Drive with the controls in this CSV (`time_s,throttle,brake,steer`, e.g. a `drive --log`
    /// file; held from row to row) from rest on the start line until its last row, instead of
    /// the PID driver at --speed-kph. See docs/drive.md.
    #[arg(long, value_name = "FILE")]
    pub replay: Option<PathBuf>,
    /// Integration step, ms (three-step Adams-Bashforth). The default is the step the lap
    /// step-size study keeps (docs/performance.md); 2 ms is the step laps took before, the
    /// reference of that study. At most the driver's 10 ms update period.
    #[arg(long, default_value_t = crate::sim::lap::LAP_STEP_S * 1e3, value_name = "MS")]
    pub step_ms: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &LapArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    let course = args.course.load()?;
    let mut opts = lap_options(
        args.laps,
        args.speed_kph,
        load_driver(args.driver.as_deref())?,
        args.realtime,
    )?;
    opts.dt_s = step_s(args.step_ms)?;
    let replay = args.replay.as_deref().map(load_replay).transpose()?;
    let geometry = course_geometry(&course);
    let target = RecordTarget {
        rrd: args.rrd.clone(),
        connect: args.connect.clone(),
        csv: args.csv.clone(),
        rate_hz: args.record_hz,
    };
    let name = run_name(&course, args.speed_kph, args.replay.as_deref());
    let rec = RunRecorder::open(&target, &v, &name, &geometry, course.is_closed(), opts.dt_s)?;
    let (rep, written) = run_recorded(&v, &course, args.speed_kph, replay, &opts, rec)?;
    if args.json {
        return print_json(&rep);
    }
    print_table(&rep);
    if let Some(url) = &args.connect {
        println!("streamed to the viewer at {url}");
    } else if args.rrd.is_some() {
        println!("recorded: {written}");
    }
    Ok(())
}

/// `--step-ms` in seconds, checked: a positive step of at most the driver period.
fn step_s(step_ms: f64) -> anyhow::Result<f64> {
    let max_ms = crate::sim::run::DRIVER_PERIOD_S * 1e3;
    if !(step_ms.is_finite() && step_ms > 0.0 && step_ms <= max_ms) {
        anyhow::bail!(
            "--step-ms must be a positive step of at most {max_ms} ms (the driver's update period), found {step_ms}"
        );
    }
    Ok(step_ms * 1e-3)
}

fn print_table(r: &LapReport) {
    if r.target_kph.is_finite() {
        println!("Lap of {} at {} km/h target", r.course, r.target_kph);
    } else {
        println!("Lap of {} driven by {}", r.course, r.driver);
    }
    println!(
        "  completed: {}  distance {:.0} m  lap time {:.1} s  average {:.2} km/h",
        r.completed, r.distance_m, r.lap_time_s, r.avg_speed_kph
    );
    println!(
        "  fuel {:.3} L = {:.1} L/100 km",
        r.fuel_l, r.fuel_l_per_100km
    );
    println!(
        "  cross-track RMS {:.3} m, max {:.3} m; {} throttle/brake crossings",
        r.cross_track_rms_m, r.cross_track_max_m, r.pedal_crossings
    );
    println!(
        "  simulated {:.1} s in {:.3} s wall ({:.0}x real time); energy audit closure {:.1e}",
        r.sim_time_s,
        r.wall_time_s,
        r.sim_time_s / r.wall_time_s,
        r.audit.closure_error
    );
}
