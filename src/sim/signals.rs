//! The plant's signal list for recordings, and how one step fills a row.
//!
//! Engine speeds are recorded in rpm, speeds in km/h, pressures in bar, forces in kN, torques in
//! kN·m, powers in kW and fuel rates in L/h: the units an engineer reads plots in. Everything
//! else is SI.

use drivers::DriverTelemetry;

use super::plant::StepSignals;
use super::state::{idx, PlantState};
use crate::record::{Signal, SignalSet};
use crate::units::{mps_to_kph, radps_to_rpm};

/// Every recorded signal, grouped by subsystem. Signals drawn together are put in a plot named
/// by what it holds (`tracks/torque`, `transmission/state`); the others have a plot of their
/// own, named by their path.
pub const PLANT_SIGNALS: &[Signal] = &[
    Signal::new("driver/throttle", "throttle pedal", "1").in_plot("driver/controls"),
    Signal::new("driver/brake", "brake pedal", "1").in_plot("driver/controls"),
    Signal::new("driver/steer", "steering yoke", "1").in_plot("driver/controls"),
    Signal::new("driver/target_speed", "target speed", "km/h"),
    Signal::new("driver/cross_track", "cross-track error", "m"),
    Signal::new("driver/heading_error", "heading error", "rad"),
    Signal::new("driver/lookahead_x", "look-ahead east", "m").in_plot("driver/lookahead"),
    Signal::new("driver/lookahead_y", "look-ahead north", "m").in_plot("driver/lookahead"),
    Signal::new("engine/speed", "engine speed", "rpm").in_plot("engine/speeds"),
    Signal::new("engine/command", "scheduled engine speed", "rpm").in_plot("engine/speeds"),
    Signal::new("engine/fuel_throttle", "fuelling throttle (after lag)", "1"),
    Signal::new("engine/torque_gross", "gross torque", "N·m").in_plot("engine/torque"),
    Signal::new("engine/torque_net", "net torque to transmission", "N·m").in_plot("engine/torque"),
    Signal::new("engine/torque_friction", "friction torque", "N·m").in_plot("engine/torque"),
    Signal::new("engine/torque_aux", "fan + accessory torque", "N·m").in_plot("engine/torque"),
    Signal::new("fuel/rate", "fuel rate", "L/h"),
    Signal::new("fuel/cumulative", "fuel used", "L"),
    Signal::new("transmission/range", "range index", "1").in_plot("transmission/state"),
    Signal::new("transmission/stroke_left", "HSU stroke left", "1").in_plot("transmission/state"),
    Signal::new("transmission/stroke_right", "HSU stroke right", "1").in_plot("transmission/state"),
    Signal::new("transmission/pressure_left", "HSU pressure left", "bar")
        .in_plot("transmission/pressure"),
    Signal::new("transmission/pressure_right", "HSU pressure right", "bar")
        .in_plot("transmission/pressure"),
    Signal::new("transmission/ratio_left", "sprocket/engine ratio left", "1")
        .in_plot("transmission/state"),
    Signal::new(
        "transmission/ratio_right",
        "sprocket/engine ratio right",
        "1",
    )
    .in_plot("transmission/state"),
    Signal::new("transmission/loss", "transmission loss", "kW"),
    Signal::new(
        "transmission/stroke_limit",
        "stroke allocation limit (1 speed, 2 steer)",
        "1",
    )
    .in_plot("transmission/state"),
    Signal::new("tracks/left/speed", "left sprocket speed", "rad/s").in_plot("tracks/speed"),
    Signal::new("tracks/right/speed", "right sprocket speed", "rad/s").in_plot("tracks/speed"),
    Signal::new("tracks/left/torque", "left sprocket torque", "kN·m").in_plot("tracks/torque"),
    Signal::new("tracks/right/torque", "right sprocket torque", "kN·m").in_plot("tracks/torque"),
    Signal::new("tracks/left/force", "left tractive force", "kN").in_plot("tracks/force"),
    Signal::new("tracks/right/force", "right tractive force", "kN").in_plot("tracks/force"),
    Signal::new("tracks/left/brake", "left brake torque", "kN·m").in_plot("tracks/torque"),
    Signal::new("tracks/right/brake", "right brake torque", "kN·m").in_plot("tracks/torque"),
    Signal::new("tracks/slip_power", "track slip power", "kW"),
    Signal::new("resistance/rolling", "rolling resistance", "kN").in_plot("resistance/forces"),
    Signal::new("resistance/grade", "grade resistance", "kN").in_plot("resistance/forces"),
    Signal::new("resistance/aero", "aerodynamic drag", "kN").in_plot("resistance/forces"),
    Signal::new("resistance/centrifugal", "shifted-centre drag", "kN").in_plot("resistance/forces"),
    Signal::new("steering/moment", "Merritt turning moment", "kN·m"),
    Signal::new("steering/dy", "centre-of-rotation shift dY", "m")
        .in_plot("steering/turn_geometry"),
    Signal::new("steering/radius", "turn radius", "m").in_plot("steering/turn_geometry"),
    Signal::new("steering/lateral_accel", "lateral acceleration", "m/s²"),
    Signal::new("steering/power", "steering power", "kW"),
    Signal::new("vehicle/speed", "speed", "km/h"),
    Signal::new("vehicle/yaw_rate", "yaw rate", "rad/s"),
    Signal::new("vehicle/accel", "longitudinal acceleration", "m/s²"),
    Signal::new("vehicle/yaw_accel", "yaw acceleration", "rad/s²").in_plot("vehicle/angular_accel"),
    Signal::new("vehicle/engine_accel", "engine acceleration", "rad/s²")
        .in_plot("vehicle/angular_accel"),
    Signal::new("vehicle/x", "east", "m").in_plot("vehicle/position"),
    Signal::new("vehicle/y", "north", "m").in_plot("vehicle/position"),
    Signal::new("vehicle/heading", "heading", "rad"),
];

/// The signal set of [`PLANT_SIGNALS`].
pub fn plant_signal_set() -> SignalSet {
    SignalSet::new(PLANT_SIGNALS)
}

/// Number of plant signals.
pub const N_SIGNALS: usize = 52;

const _: () = assert!(PLANT_SIGNALS.len() == N_SIGNALS);

/// Fills `out` (one value per signal, in [`PLANT_SIGNALS`] order) from one step.
pub fn fill_row(
    s: &StepSignals,
    x: &PlantState,
    d: &DriverTelemetry,
    fuel_density_kg_per_l: f64,
    out: &mut [f64; N_SIGNALS],
) {
    let k = 1e-3;
    *out = [
        s.controls.throttle,
        s.controls.brake,
        s.controls.steer,
        mps_to_kph(d.target_speed_mps),
        d.cross_track_m,
        d.heading_error_rad,
        d.lookahead_x_m,
        d.lookahead_y_m,
        radps_to_rpm(s.engine_radps),
        radps_to_rpm(s.engine_cmd_radps),
        s.fuel_throttle,
        s.engine_gross_nm,
        s.engine_net_nm,
        s.engine_friction_nm,
        s.engine_aux_nm,
        s.fuel_kgps * 3600.0 / fuel_density_kg_per_l,
        x.y[idx::FUEL] / fuel_density_kg_per_l,
        s.range as f64,
        s.stroke[0],
        s.stroke[1],
        s.op.pressure_pa[0] * 1e-5,
        s.op.pressure_pa[1] * 1e-5,
        s.op.sprocket_ratio[0],
        s.op.sprocket_ratio[1],
        s.op.losses.total_w() * k,
        f64::from(s.stroke_limit.code()),
        s.sprocket_radps[0],
        s.sprocket_radps[1],
        s.sprocket_nm[0] * k,
        s.sprocket_nm[1] * k,
        s.track_force_n[0] * k,
        s.track_force_n[1] * k,
        s.brake_nm[0] * k,
        s.brake_nm[1] * k,
        s.slip_w * k,
        s.rolling_n * k,
        s.grade_n * k,
        s.aero_n * k,
        s.centrifugal_n * k,
        s.turn.yaw_moment_nm * k,
        s.turn.dy_m,
        if s.turn.radius_m.is_finite() {
            s.turn.radius_m
        } else {
            f64::NAN
        },
        s.turn.lateral_accel_mps2,
        s.turn.steer_power_w * k,
        mps_to_kph(s.speed_mps),
        s.yaw_rate_radps,
        s.solution.accel_mps2,
        s.solution.yaw_accel_radps2,
        s.solution.engine_accel_radps2,
        x.y[idx::X],
        x.y[idx::Y],
        x.y[idx::HEADING],
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_plant_signal_set_is_valid() {
        plant_signal_set().validate().unwrap();
    }
}
