//! The range table and self-checks printed by `tracksim transmission`.

use serde::Serialize;

use super::controller::RangeSchedule;
use super::range_map::PORTS;
use super::{LossMode, Transmission};
use crate::units::{mps_to_kph, rpm_to_radps};

/// One row of the range table.
#[derive(Debug, Clone, Serialize)]
pub struct RangeRow {
    /// Range name.
    pub name: String,
    /// Engaged clutches and brakes.
    pub engaged: Vec<String>,
    /// Mean stroke at the low-speed end.
    pub stroke_start: f64,
    /// Mean stroke at the high-speed end.
    pub stroke_end: f64,
    /// Vehicle speed at the low-speed end at the report's engine speed, km/h.
    pub v_start_kph: f64,
    /// Vehicle speed at the high-speed end, km/h.
    pub v_end_kph: f64,
    /// Overall efficiency at mid-range (see [`TransmissionReport::load_note`]).
    pub efficiency_mid: f64,
    /// Overall efficiency at the high-speed end.
    pub efficiency_end: f64,
    /// Track speed difference per 0.1 of differential stroke, km/h (the same in every range).
    pub steer_dv_kph_per_0_1: f64,
    /// Condition number of the range's stroke-free speed system.
    pub condition_number: f64,
}

/// What `tracksim transmission --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct TransmissionReport {
    /// Where the topology comes from.
    pub source: String,
    /// Number of unknown member speeds (the paper's 22 for the HMPT500-3).
    pub unknowns: usize,
    /// Engine speed the table is evaluated at, rpm.
    pub engine_rpm: f64,
    /// Forward ranges in order.
    pub ranges: Vec<RangeRow>,
    /// Reverse ranges.
    pub reverse: Vec<RangeRow>,
    /// Largest relative member-speed mismatch across every shift point (with and without steer).
    pub shift_mismatch_max: f64,
    /// Largest relative lossless power error over the sweep of strokes, steer and torques.
    pub power_balance_max_error: f64,
    /// Largest node-equilibrium residual of the full member-torque solution, relative to the
    /// largest port torque, over the same sweep.
    pub member_equilibrium_max_error: f64,
    /// Sprocket speeds (left, right) in pivot at full pivot yoke, m/s of track.
    pub pivot_track_speeds_mps: [f64; 2],
    /// The load at which efficiencies are evaluated.
    pub load_note: String,
}

/// Differential strokes swept for the continuity and power checks.
const STEER_SWEEP: [f64; 5] = [-0.25, -0.1, 0.0, 0.1, 0.25];
/// Sprocket torques swept for the power check, N·m (traction, braking and mixed).
const TORQUE_SWEEP: [f64; 5] = [-30e3, -8e3, 1e3, 12e3, 40e3];
/// Strokes per range for the power sweep.
const STROKE_POINTS: usize = 9;
/// Sprocket-torque pairs (left, right) per stroke pair in the power sweep.
const TORQUE_PAIRS: usize = TORQUE_SWEEP.len() * TORQUE_SWEEP.len();

/// Builds the report at engine speed `engine_rpm` with sprocket radius `sprocket_radius_m`;
/// efficiencies are evaluated at input power `input_power_w` shared equally by the tracks, or at
/// the HSU pressure limit if that is reached first.
pub fn report(
    t: &Transmission,
    engine_rpm: f64,
    sprocket_radius_m: f64,
    input_power_w: f64,
) -> TransmissionReport {
    let w_e = rpm_to_radps(engine_rpm);
    let sched = RangeSchedule::new(t);
    let v_kph = |r: usize, e: f64| {
        t.sprocket_ratio(r, [e, e])
            .map(|g| mps_to_kph(0.5 * (g[0] + g[1]) * w_e * sprocket_radius_m))
            .unwrap_or(f64::NAN)
    };
    let row = |r: usize| {
        let def = &t.network.ranges[r];
        let mid = 0.5 * (def.stroke_start + def.stroke_end);
        let dv = t
            .sprocket_ratio(r, [mid - 0.1, mid + 0.1])
            .map(|g| mps_to_kph((g[1] - g[0]) * w_e * sprocket_radius_m))
            .unwrap_or(f64::NAN);
        RangeRow {
            name: def.name.clone(),
            engaged: def
                .engaged
                .iter()
                .map(|&s| t.network.switchable[s].name.clone())
                .collect(),
            stroke_start: def.stroke_start,
            stroke_end: def.stroke_end,
            v_start_kph: v_kph(r, def.stroke_start),
            v_end_kph: v_kph(r, def.stroke_end),
            efficiency_mid: efficiency_at(t, r, mid, w_e, input_power_w),
            efficiency_end: efficiency_at(t, r, def.stroke_end, w_e, input_power_w),
            steer_dv_kph_per_0_1: dv,
            condition_number: t.maps[r].condition_number,
        }
    };
    let ranges = t.forward.iter().map(|&r| row(r)).collect();
    let reverse = t.reverse.iter().map(|&r| row(r)).collect();

    let shift_mismatch_max = shift_mismatch(t, w_e);
    let (power_balance_max_error, member_equilibrium_max_error) = power_checks(t, w_e);
    let r1 = t.forward[0];
    let piv = sched.pivot_full_stroke;
    let pivot_track_speeds_mps = t
        .sprocket_ratio(r1, [-piv, piv])
        .map(|g| {
            [
                g[0] * w_e * sprocket_radius_m,
                g[1] * w_e * sprocket_radius_m,
            ]
        })
        .unwrap_or([f64::NAN; 2]);
    TransmissionReport {
        source: t.source.clone(),
        unknowns: t.network.unknowns(),
        engine_rpm,
        ranges,
        reverse,
        shift_mismatch_max,
        power_balance_max_error,
        member_equilibrium_max_error,
        pivot_track_speeds_mps,
        load_note: format!(
            "efficiency at {engine_rpm:.0} rpm input with {:.0} kW input power split equally \
             between the tracks, or less where the HSU pressure limit is reached first",
            input_power_w / 1e3
        ),
    }
}

/// Efficiency in range `r` at mean stroke `e`, with equal sprocket torques scaled to the target
/// input power or the HSU pressure limit.
fn efficiency_at(t: &Transmission, r: usize, e: f64, w_e: f64, p_in: f64) -> f64 {
    let Some(unit) = t.evaluate(r, w_e, [e, e], [1.0, 1.0]) else {
        return f64::NAN;
    };
    let p_unit = unit.ideal.input_nm * w_e;
    if p_unit.abs() < f64::EPSILON {
        return f64::NAN;
    }
    let mut scale = p_in / p_unit;
    let p_max = t.hsu[0].max_pressure_pa.min(t.hsu[1].max_pressure_pa);
    let p_unit_pressure = unit.pressure_pa[0].abs().max(unit.pressure_pa[1].abs());
    if p_unit_pressure * scale.abs() > p_max {
        scale = scale.signum() * p_max / p_unit_pressure;
    }
    let Some(op) = t.evaluate(r, w_e, [e, e], [scale, scale]) else {
        return f64::NAN;
    };
    let p_out = scale * (op.sprocket_ratio[0] + op.sprocket_ratio[1]) * w_e;
    op.efficiency(p_out)
}

/// Largest relative member-speed mismatch at every synchronous point (consecutive forward
/// ranges at the shared stroke, and range 1 with reverse at zero stroke), with steering.
pub fn shift_mismatch(t: &Transmission, w_e: f64) -> f64 {
    let mut pairs: Vec<(usize, usize, f64)> = t
        .forward
        .windows(2)
        .map(|w| (w[0], w[1], t.network.ranges[w[0]].stroke_end))
        .collect();
    for &rv in &t.reverse {
        pairs.push((t.forward[0], rv, t.network.ranges[rv].stroke_start));
    }
    let mut worst: f64 = 0.0;
    for (a, b, e) in pairs {
        for d in STEER_SWEEP {
            let (Some(sa), Some(sb)) = (
                t.member_speeds(a, w_e, [e - d, e + d]),
                t.member_speeds(b, w_e, [e - d, e + d]),
            ) else {
                return f64::INFINITY;
            };
            let scale = sa.iter().chain(&sb).fold(0.0_f64, |m, v| m.max(v.abs()));
            for (x, y) in sa.iter().zip(&sb) {
                worst = worst.max((x - y).abs() / scale);
            }
        }
    }
    worst
}

crate::cpu::avx_dispatch! {
    /// Largest relative lossless power error and node-equilibrium residual over a sweep of
    /// ranges, strokes, steer and sprocket torques. Where the CPU has AVX the sweep runs
    /// compiled for it (four values per instruction in the member-torque and residual loops,
    /// the same bits: see [`crate::cpu`]).
    pub fn power_checks / power_checks_avx => power_sweep(t: &Transmission, w_e: f64) -> (f64, f64);
}

/// The sweep itself, inlined into both [`power_checks`] variants.
#[inline(always)]
fn power_sweep(t: &Transmission, w_e: f64) -> (f64, f64) {
    let lossless = t.clone().with_loss_mode(LossMode::Lossless);
    let port_nodes = t.network.port_nodes();
    let nodes = t.network.nodes.len();
    // Buffers reused over the sweep, one column per torque pair of a stroke pair: port torques,
    // element torques per node and external torques per node.
    let mut ports = [[0.0; TORQUE_PAIRS]; PORTS];
    let mut node_t = vec![[0.0; TORQUE_PAIRS]; nodes];
    let mut ext = vec![[0.0; TORQUE_PAIRS]; nodes];
    let mut p_err: f64 = 0.0;
    let mut eq_err: f64 = 0.0;
    for r in 0..t.range_count() {
        let def = &t.network.ranges[r];
        for i in 0..STROKE_POINTS {
            let f = i as f64 / (STROKE_POINTS - 1) as f64;
            let e_avg = def.stroke_start + f * (def.stroke_end - def.stroke_start);
            for d in STEER_SWEEP {
                let e = [e_avg - d, e_avg + d];
                // The speed ratios depend on the strokes only: solved once for every torque pair
                // (what `evaluate` would do for each).
                let Some(ratios) = lossless.ratios(r, e) else {
                    return (f64::INFINITY, f64::INFINITY);
                };
                let pairs = TORQUE_SWEEP
                    .iter()
                    .flat_map(|&tl| TORQUE_SWEEP.iter().map(move |&tr| [tl, tr]));
                for (j, [tl, tr]) in pairs.enumerate() {
                    let Some(op) = lossless.evaluate_with(r, w_e, e, &ratios, [tl, tr]) else {
                        return (f64::INFINITY, f64::INFINITY);
                    };
                    let p_in = op.input_torque_nm * w_e;
                    let p_l = tl * op.sprocket_ratio[0] * w_e;
                    let p_r = tr * op.sprocket_ratio[1] * w_e;
                    let scale = (p_l.abs() + p_r.abs()).max(p_in.abs());
                    if scale > 0.0 {
                        p_err = p_err.max((p_in - p_l - p_r).abs() / scale);
                    }
                    let fd = t.final_drive_ratio;
                    let t_out = [tl / fd, tr / fd];
                    for (column, torque) in ports.iter_mut().zip(op.ideal.port_torques(e, t_out)) {
                        column[j] = torque;
                    }
                }
                // The member torques of all the stroke pair's torque pairs in one pass.
                t.member_torques_sets_into(r, &ports, &mut node_t);
                for residual in equilibrium_residuals(&port_nodes, &node_t, &ports, &mut ext) {
                    eq_err = eq_err.max(residual);
                }
            }
        }
    }
    (p_err, eq_err)
}

/// For each of `N` sets of port torques, `max_i |element torques on node i + external torque on
/// node i|` relative to the set's largest port torque: zero when every member is in
/// equilibrium. `port_nodes` are the network's port nodes (`GearNetwork::port_nodes`);
/// `node_t[i][j]` and `ports[k][j]` are node `i`'s element torques and port `k`'s torque in set
/// `j` ([`Transmission::member_torques_sets_into`]); `ext` is scratch space, one entry per node,
/// zero on entry and left zero (only the port nodes' entries are written, and they are cleared
/// again: clearing every node's entry each call was a sixth of the start-up's instructions).
#[inline(always)] // compiled into the AVX sweep
fn equilibrium_residuals<const N: usize>(
    port_nodes: &[usize; PORTS],
    node_t: &[[f64; N]],
    ports: &[[f64; N]; PORTS],
    ext: &mut [[f64; N]],
) -> [f64; N] {
    for (port, &n) in ports.iter().zip(port_nodes) {
        for (x, p) in ext[n].iter_mut().zip(port) {
            *x += p;
        }
    }
    let mut worst = [0.0_f64; N];
    for (a, b) in node_t.iter().zip(ext.iter()) {
        for ((w, a), b) in worst.iter_mut().zip(a).zip(b) {
            *w = w.max((a + b).abs());
        }
    }
    for (j, w) in worst.iter_mut().enumerate() {
        let scale = ports
            .iter()
            .fold(0.0_f64, |m, p| m.max(p[j].abs()))
            .max(1.0);
        *w /= scale;
    }
    for &n in port_nodes {
        ext[n] = [0.0; N];
    }
    worst
}
