//! `tracksim performance` and `tracksim steady`: validation sweeps and single operating points.

use std::path::PathBuf;

use clap::Args;

use super::{print_json, VehicleSource};
use crate::analysis::performance::{performance, PerformanceReport, DEFAULT_SWEEP_SPEED_KPH};
use crate::analysis::steady::steady_point;
use crate::plot::{plot_dir, write_performance_plots};
use crate::units::kph_to_mps;
use crate::vehicle::model::Vehicle;

/// Options of `tracksim performance`.
#[derive(Debug, Clone, Args)]
pub struct PerformanceArgs {
    /// Surface for every sweep. Default: dry paved, as for published top speed and gradeability.
    #[arg(long, default_value = "dry_paved", value_name = "NAME")]
    pub surface: String,
    /// Speed of the constant-speed radius sweep (the paper's figure 5), km/h. Default: see
    /// `DEFAULT_SWEEP_SPEED_KPH` in the library (the lowest speed whose minimum radius is set by
    /// lateral adhesion, where the model's min-radius fuel rate is about twice straight ahead).
    #[arg(long, default_value_t = DEFAULT_SWEEP_SPEED_KPH, value_name = "KPH")]
    pub sweep_speed_kph: f64,
    /// Write PNG plots (speed on grade, fuel rate versus radius, acceleration) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Options of `tracksim steady`.
#[derive(Debug, Clone, Args)]
pub struct SteadyArgs {
    /// Speed, km/h.
    #[arg(long, value_name = "KPH")]
    pub speed_kph: f64,
    /// Grade, percent (positive uphill).
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "PCT",
        allow_negative_numbers = true
    )]
    pub grade_pct: f64,
    /// Turn radius, m (omit for straight running).
    #[arg(long, value_name = "M")]
    pub radius_m: Option<f64>,
    /// Surface. Default: the vehicle's default surface.
    #[arg(long, value_name = "NAME")]
    pub surface: Option<String>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Grades of the speed-on-grade sweep, percent (the published 60 % is the last).
const GRADES_PCT: [f64; 7] = [0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0];

/// Runs `tracksim performance`.
pub fn run_performance(vehicle: &VehicleSource, args: &PerformanceArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    // a bad plot folder fails before the sweeps run
    let plot_dir = args.plots.as_deref().map(plot_dir).transpose()?;
    let surface = v.surface_named(&args.surface)?;
    let rep = performance(&v, surface, args.sweep_speed_kph, &GRADES_PCT, 1e-3)?;
    let plots = match plot_dir {
        Some(dir) => write_performance_plots(&dir, &rep)?,
        None => Vec::new(),
    };
    if args.json {
        return print_json(&rep);
    }
    print_performance(&rep);
    for p in plots {
        println!("  plot: {}", p.display());
    }
    Ok(())
}

fn print_performance(r: &PerformanceReport) {
    println!("Performance on {}", r.surface);
    println!("  level top speed:        {:.1} km/h", r.top_speed_kph);
    println!("  0-48 km/h full throttle: {:.1} s", r.accel_0_48_s);
    println!("  speed on grade:");
    for g in &r.speed_on_grade {
        println!("    {:5.1} %  {:6.1} km/h", g.grade_pct, g.speed_kph);
    }
    println!(
        "  radius sweep at {:.0} km/h (minimum radius {:.1} m, fuel there {:.2}x straight):",
        r.radius_sweep_speed_kph, r.min_radius_m, r.min_radius_fuel_ratio
    );
    for p in &r.radius_sweep {
        println!(
            "    R {:8.1} m  fuel {:6.1} L/h",
            p.radius_m, p.fuel_rate_lph
        );
    }
}

/// Runs `tracksim steady`.
pub fn run_steady(vehicle: &VehicleSource, args: &SteadyArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    let name = match &args.surface {
        Some(n) => v.surface_named(n)?,
        None => v.default_surface,
    };
    let surface = v.surface(name)?;
    let r = args.radius_m.unwrap_or(f64::INFINITY);
    let p = steady_point(
        &v,
        kph_to_mps(args.speed_kph),
        args.grade_pct / 100.0,
        r,
        &surface,
    );
    if args.json {
        return print_json(&p);
    }
    if p.feasible {
        println!(
            "{:.1} km/h, {:.1} % grade, R {} m on {}: feasible; throttle {:.3}, engine {:.0} rpm, range {}, strokes {:+.3} / {:+.3}, pressures {:.0} / {:.0} bar, fuel {:.1} L/h, track forces {:.1} / {:.1} kN, turning moment {:.1} kN·m, transmission loss {:.1} kW",
            p.speed_kph, p.grade_pct, p.radius_m, name, p.throttle, p.engine_rpm, p.range, p.stroke[0], p.stroke[1], p.pressure_bar[0], p.pressure_bar[1], p.fuel_rate_lph, p.track_force_kn[0], p.track_force_kn[1], p.turn_moment_knm, p.transmission_loss_kw
        );
    } else {
        println!(
            "{:.1} km/h, {:.1} % grade, R {} m on {}: not feasible: {}",
            p.speed_kph,
            p.grade_pct,
            p.radius_m,
            name,
            p.reason.unwrap_or_default()
        );
    }
    Ok(())
}
