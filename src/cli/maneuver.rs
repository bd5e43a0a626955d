//! `tracksim maneuver`: the source paper's scripted steering maneuver.

use clap::Args;

use super::record_run::{RecordTarget, RunRecorder};
use super::{print_json, VehicleSource};
use crate::sim::maneuver::{run_maneuver, ManeuverError, ManeuverOptions, ManeuverReport};
use crate::vehicle::model::Vehicle;

/// Options of `tracksim maneuver`.
#[derive(Debug, Clone, Args)]
pub struct ManeuverArgs {
    /// Set speed, km/h.
    #[arg(long, default_value_t = 25.0, value_name = "KPH")]
    pub speed_kph: f64,
    /// Set turn radius, m (a left turn).
    #[arg(long, default_value_t = 50.0, value_name = "M")]
    pub radius_m: f64,
    /// Surface (a [surfaces.NAME] table of the vehicle file). Default: the vehicle's default
    /// surface (secondary road for the Bradley, as in the paper's figures 7-8).
    #[arg(long, value_name = "NAME")]
    pub surface: Option<String>,
    /// Integration step, ms.
    #[arg(long, default_value_t = 2.0, value_name = "MS")]
    pub dt_ms: f64,
    /// Write every signal to this Rerun recording (.rrd); open it with the Rerun viewer.
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<std::path::PathBuf>,
    /// Recording rate, Hz (the step rate is 500 Hz at the default 2 ms step).
    #[arg(long, default_value_t = crate::record::DEFAULT_RECORD_RATE_HZ, value_name = "HZ")]
    pub record_hz: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &ManeuverArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    if !(args.dt_ms.is_finite() && args.dt_ms > 0.0 && args.dt_ms <= 20.0) {
        anyhow::bail!("--dt-ms must be in (0, 20] ms, found {}", args.dt_ms);
    }
    if !(args.speed_kph.is_finite() && args.speed_kph > 0.0) {
        anyhow::bail!(
            "--speed-kph must be a positive speed, found {}",
            args.speed_kph
        );
    }
    if !(args.radius_m.is_finite() && args.radius_m > 0.0) {
        anyhow::bail!(
            "--radius-m must be a positive radius, found {}",
            args.radius_m
        );
    }
    let surface = match &args.surface {
        Some(name) => v.surface_named(name)?,
        None => v.default_surface,
    };
    let opts = ManeuverOptions {
        dt_s: args.dt_ms * 1e-3,
        ..ManeuverOptions::default()
    };
    let target = RecordTarget {
        rrd: args.rrd.clone(),
        rate_hz: args.record_hz,
        ..RecordTarget::default()
    };
    let name = format!("maneuver {} km/h {} m", args.speed_kph, args.radius_m);
    let mut rec = RunRecorder::open(&target, &v, &name, &[], false, opts.dt_s)?;
    let result = run_maneuver(
        &v,
        args.speed_kph,
        args.radius_m,
        surface,
        &opts,
        &mut |sim, s, d| rec.step(sim, s, d, 0.0),
    );
    // A failed run still leaves what it recorded (under the partial name).
    let result = result.map_err(|e| match e {
        ManeuverError::RadiusNotReached { .. } => {
            anyhow::anyhow!("{e} (see `tracksim steady --radius-m`)")
        }
        e => e.into(),
    });
    let (rep, written) = rec.finish_run(result)?;
    if args.rrd.is_some() && !args.json {
        println!("recorded: {written}");
    }
    if args.json {
        print_json(&rep)
    } else {
        print_table(&rep);
        Ok(())
    }
}

fn print_table(r: &ManeuverReport) {
    println!(
        "Maneuver: {} km/h, {} m left turn on {}",
        r.speed_kph, r.radius_m, r.surface
    );
    println!(
        "  achieved radius (circle fit, 2nd half of hold): {:.2} m",
        r.achieved_radius_m
    );
    println!(
        "  steady speed in the turn:                      {:.2} km/h",
        r.steady_speed_kph
    );
    println!(
        "  fuel rate straight / in the turn:              {:.1} / {:.1} L/h",
        r.fuel_rate_straight_lph, r.fuel_rate_turn_lph
    );
    println!(
        "  turning-resistance moment:                     {:.1} kN·m",
        r.turn_moment_nm / 1e3
    );
    println!(
        "  speed loop: relay Ku {:.3} /(m/s), Tu {:.3} s -> Kp {:.3} Ki {:.3} Kd {:.3}",
        r.speed_loop.ku, r.speed_loop.tu, r.speed_gains[0], r.speed_gains[1], r.speed_gains[2]
    );
    let a = &r.audit;
    println!("  energy audit over {:.1} s (MJ): fuel {:.2}, indicated {:.2} = friction {:.2} + fan/acc {:.2} + transmission {:.2} + rolling {:.2} + grade {:.2} + aero {:.2} + centrifugal {:.2} + steering {:.2} + slip {:.2} + brakes {:.2} + dKE {:.2}; closure {:.2e}",
        r.sim_time_s, a.fuel_j / 1e6, a.indicated_j / 1e6, a.friction_j / 1e6, a.fan_accessories_j / 1e6, a.transmission_j / 1e6, a.rolling_j / 1e6, a.grade_j / 1e6, a.aero_j / 1e6, a.centrifugal_j / 1e6, a.steering_moment_j / 1e6, a.track_slip_j / 1e6, a.brakes_j / 1e6, a.kinetic_change_j / 1e6, a.closure_error);
}
