//! `tracksim transmission`: the range table and self-checks.

use clap::Args;
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};

use super::{print_json, VehicleSource};
use crate::vehicle::transmission::report::{report, RangeRow, TransmissionReport};
use crate::vehicle::TransmissionFile;

/// Options of `tracksim transmission`.
#[derive(Debug, Clone, Args)]
pub struct TransmissionArgs {
    /// Engine (input) speed for the table, rpm. Default: 2600, the VTA-903T's rated speed.
    #[arg(long, default_value_t = 2600.0, value_name = "RPM")]
    pub engine_rpm: f64,
    /// Input power at which efficiencies are evaluated, kW (capped by the HSU pressure limit).
    /// Default 390: 600 hp gross less about 13 % fan and accessories.
    #[arg(long, default_value_t = 390.0, value_name = "KW")]
    pub input_power_kw: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

impl Default for TransmissionArgs {
    fn default() -> Self {
        Self {
            engine_rpm: 2600.0,
            input_power_kw: 390.0,
            json: false,
        }
    }
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &TransmissionArgs) -> anyhow::Result<()> {
    if !(args.engine_rpm.is_finite() && args.engine_rpm > 0.0) {
        anyhow::bail!(
            "--engine-rpm must be a positive number of rpm, found {}",
            args.engine_rpm
        );
    }
    if !(args.input_power_kw.is_finite() && args.input_power_kw > 0.0) {
        anyhow::bail!(
            "--input-power-kw must be positive, found {}",
            args.input_power_kw
        );
    }
    let (file, t) = TransmissionFile::load(&vehicle.name, &vehicle.text)?;
    let rep = report(
        &t,
        args.engine_rpm,
        file.running_gear.sprocket_radius_m,
        args.input_power_kw * 1e3,
    );
    if args.json {
        print_json(&rep)
    } else {
        print_table(&rep);
        Ok(())
    }
}

fn print_table(rep: &TransmissionReport) {
    println!("Transmission: {}", rep.source);
    println!(
        "{} unknown member speeds; ranges at {:.0} rpm input\n",
        rep.unknowns, rep.engine_rpm
    );
    let mut table = Table::new();
    table.load_preset(UTF8_FULL_CONDENSED).set_header(vec![
        "range",
        "engaged",
        "stroke sweep",
        "v start km/h",
        "v end km/h",
        "eff. mid",
        "eff. end",
        "steer dV km/h per 0.1",
        "cond.",
    ]);
    let add = |table: &mut Table, r: &RangeRow| {
        table.add_row(vec![
            r.name.clone(),
            r.engaged.join(", "),
            format!("{:+.2} -> {:+.2}", r.stroke_start, r.stroke_end),
            format!("{:.2}", r.v_start_kph),
            format!("{:.2}", r.v_end_kph),
            format!("{:.3}", r.efficiency_mid),
            format!("{:.3}", r.efficiency_end),
            format!("{:.3}", r.steer_dv_kph_per_0_1),
            format!("{:.1}", r.condition_number),
        ]);
    };
    for r in rep.ranges.iter().chain(&rep.reverse) {
        add(&mut table, r);
    }
    println!("{table}");
    println!("{}", rep.load_note);
    println!(
        "shift mismatch (largest relative member-speed jump at a synchronous point): {:.2e}",
        rep.shift_mismatch_max
    );
    println!(
        "lossless power balance, largest relative error over the sweep: {:.2e}; member equilibrium residual: {:.2e}",
        rep.power_balance_max_error, rep.member_equilibrium_max_error
    );
    println!(
        "pivot at full pivot yoke: track speeds {:+.2} / {:+.2} m/s (left/right)",
        rep.pivot_track_speeds_mps[0], rep.pivot_track_speeds_mps[1]
    );
}
