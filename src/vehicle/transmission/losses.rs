//! Per-component losses, estimated from the lossless power flow (the method of McGough's 2012
//! paper as its abstract describes it [@mcgough-2012]: solve the ideal flow, then charge each component's loss
//! from its own speed and torque). The total is drawn from the input shaft, so
//! `P_in = P_out + P_loss` holds by construction and every term is `>= 0`: losses never create
//! power.
//!
//! | component | loss power |
//! |---|---|
//! | planetary set | `(1 - eta_mesh) |T_s (w_s - w_c)|` (rolling power seen from the carrier; basic-ratio method, e.g. Mueller, *Epicyclic Drive Trains* [@mueller-1982]) |
//! | gear train | `(1 - eta) |T_to w_to|` |
//! | HSU leakage (pump and motor) | `k_leak dp^2`, `k_leak = f_leak Q_rated / dp_rated` (laminar leakage) |
//! | HSU torque loss | `f_T |lambda| (|w_p| + |w_m|)` (friction proportional to pressure, both shafts) |
//! | HSU drag | `T_drag (w_p^2 + w_m^2) / w_rated` (viscous, proportional to speed) |
//! | spin, churning, charge pump | `P_spin (w_e / w_spin)^2` |
//! | final drives | `(1 - eta_fd) |T_o w_o|` each |

use std::f64::consts::PI;

use super::network::GearNetwork;
use super::range_map::{RangeMap, PORTS};
use super::spec::{HsuSpec, LossSpec};
use crate::units::rpm_to_radps;

/// One HSU's constants, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HsuModel {
    /// Motor displacement, m^3/rad.
    pub displacement_m3_per_rad: f64,
    /// Largest stroke magnitude.
    pub max_stroke: f64,
    /// Largest working pressure, Pa.
    pub max_pressure_pa: f64,
    /// Laminar leakage coefficient, m^3/(s·Pa).
    pub leak_m3_per_s_pa: f64,
    /// Pressure-proportional torque loss fraction at each shaft.
    pub torque_loss_fraction: f64,
    /// Viscous drag coefficient at each shaft, N·m per rad/s.
    pub drag_nm_per_radps: f64,
}

impl HsuModel {
    /// Converts the spec's engineering units to SI coefficients.
    pub fn from_spec(h: &HsuSpec) -> Self {
        let d = h.displacement_cc * 1e-6 / (2.0 * PI);
        let w_rated = rpm_to_radps(h.rated_speed_rpm);
        let dp_rated = h.rated_pressure_bar * 1e5;
        let q_rated = d * w_rated;
        Self {
            displacement_m3_per_rad: d,
            max_stroke: h.max_stroke,
            max_pressure_pa: h.max_pressure_bar * 1e5,
            leak_m3_per_s_pa: h.leakage_fraction_at_rated * q_rated / dp_rated,
            torque_loss_fraction: h.torque_loss_fraction,
            drag_nm_per_radps: h.drag_torque_at_rated_nm / w_rated,
        }
    }

    /// Working pressure for motor torque `lambda`, Pa (signed).
    #[inline]
    pub fn pressure_pa(&self, motor_nm: f64) -> f64 {
        motor_nm / self.displacement_m3_per_rad
    }

    /// Loss power of the unit at motor torque `lambda` and shaft speeds, W.
    #[inline]
    pub fn loss_w(&self, motor_nm: f64, w_pump: f64, w_motor: f64) -> f64 {
        let dp = self.pressure_pa(motor_nm);
        self.leak_m3_per_s_pa * dp * dp
            + self.torque_loss_fraction * motor_nm.abs() * (w_pump.abs() + w_motor.abs())
            + self.drag_nm_per_radps * (w_pump * w_pump + w_motor * w_motor)
    }
}

/// Volumetric, mechanical and overall efficiency of one HSU (pump and motor together) at an
/// operating point, relative to the hydraulic power `dp * Q` it transmits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HsuEfficiency {
    /// `1 - leakage power / hydraulic power`.
    pub volumetric: f64,
    /// `1 - (pressure friction + drag) / hydraulic power`.
    pub mechanical: f64,
    /// `1 - all losses / hydraulic power` (equals `1 - loss_w / (dp Q)`).
    pub overall: f64,
}

impl HsuModel {
    /// Efficiencies at pressure `dp_pa`, pump speed `w_pump` and stroke `e` (motor speed
    /// `e * w_pump`); `None` when the unit transmits no hydraulic power.
    pub fn efficiency(&self, dp_pa: f64, w_pump: f64, e: f64) -> Option<HsuEfficiency> {
        let q = self.displacement_m3_per_rad * (e * w_pump).abs();
        let p_h = dp_pa.abs() * q;
        if p_h <= 0.0 {
            return None;
        }
        let lambda = dp_pa * self.displacement_m3_per_rad;
        let w_m = e * w_pump;
        let leak = self.leak_m3_per_s_pa * dp_pa * dp_pa;
        let mech = self.torque_loss_fraction * lambda.abs() * (w_pump.abs() + w_m.abs())
            + self.drag_nm_per_radps * (w_pump * w_pump + w_m * w_m);
        Some(HsuEfficiency {
            volumetric: 1.0 - leak / p_h,
            mechanical: 1.0 - mech / p_h,
            overall: 1.0 - (leak + mech) / p_h,
        })
    }
}

/// Where the transmission's loss went, W.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LossBreakdown {
    /// Planetary mesh losses.
    pub planetary_w: f64,
    /// Fixed gear train losses.
    pub gears_w: f64,
    /// HSU losses, left and right.
    pub hsu_w: [f64; 2],
    /// Spin, churning and charge-pump loss.
    pub spin_w: f64,
    /// Final drive losses, left and right.
    pub final_drive_w: [f64; 2],
}

impl LossBreakdown {
    /// Total loss power, W.
    #[inline]
    pub fn total_w(&self) -> f64 {
        self.planetary_w
            + self.gears_w
            + self.hsu_w[0]
            + self.hsu_w[1]
            + self.spin_w
            + self.final_drive_w[0]
            + self.final_drive_w[1]
    }
}

/// One loss-carrying element of a range: its reaction row, the speed row of the relative speed it
/// meshes at (sun minus carrier for a planetary, the driven member for a gear train), and
/// `1 - eta`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct MeshRow {
    reaction: [f64; PORTS],
    relative_speed: [f64; 3],
    loss_fraction: f64,
}

/// Rows handled together: the same coefficient of every row side by side, so the step loop's
/// dot products run across rows in vector registers. Four rather than eight: the compiler takes
/// a block in 128-bit pairs either way, and with eight rows it ran out of registers and spilled
/// the partial sums to the stack.
const LANES: usize = 4;

/// Up to [`LANES`] mesh rows stored coefficient by coefficient (rows past the last are zero and
/// add nothing).
#[derive(Debug, Clone, Copy, PartialEq)]
struct MeshBlock {
    reaction: [[f64; LANES]; PORTS],
    relative_speed: [[f64; LANES]; 3],
    loss_fraction: [f64; LANES],
}

impl MeshBlock {
    fn blocks(rows: &[MeshRow]) -> Vec<Self> {
        rows.chunks(LANES)
            .map(|chunk| {
                let mut b = Self {
                    reaction: [[0.0; LANES]; PORTS],
                    relative_speed: [[0.0; LANES]; 3],
                    loss_fraction: [0.0; LANES],
                };
                for (l, r) in chunk.iter().enumerate() {
                    for p in 0..PORTS {
                        b.reaction[p][l] = r.reaction[p];
                    }
                    for c in 0..3 {
                        b.relative_speed[c][l] = r.relative_speed[c];
                    }
                    b.loss_fraction[l] = r.loss_fraction;
                }
                b
            })
            .collect()
    }

    /// Each row's loss `(1 - eta) |lambda v|`, with `lambda = reaction . t` and
    /// `v = relative_speed . u` summed port by port in the order of a row-wise dot product
    /// ([`super::torque::reaction`]), so every row gives the same bits as it would alone.
    #[inline(always)] // so it is compiled for the caller's target features (the AVX step)
    #[allow(clippy::needless_range_loop)] // lane-indexed loops over fixed arrays: they vectorize
    fn losses_w(&self, t: &[f64; PORTS], u: [f64; 3]) -> [f64; LANES] {
        let mut lam = [0.0; LANES];
        for l in 0..LANES {
            lam[l] = self.reaction[0][l] * t[0];
        }
        for p in 1..PORTS {
            for l in 0..LANES {
                lam[l] += self.reaction[p][l] * t[p];
            }
        }
        let mut out = [0.0; LANES];
        for l in 0..LANES {
            let v = self.relative_speed[0][l] * u[0]
                + self.relative_speed[1][l] * u[1]
                + self.relative_speed[2][l] * u[2];
            out[l] = self.loss_fraction[l] * (lam[l] * v).abs();
        }
        out
    }
}

/// The precomputed loss rows of one range.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeLosses {
    planetary: Vec<MeshBlock>,
    gears: Vec<MeshBlock>,
}

impl RangeLosses {
    /// Extracts the rows of planetary sets and gear trains of a solved range. The network's
    /// permanent equations list the planetaries first, then the gear trains.
    pub fn new(net: &GearNetwork, map: &RangeMap) -> Self {
        let np = net.planetaries.len();
        let planetary: Vec<MeshRow> = net
            .planetaries
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let (a, b) = (map.speed[p.sun], map.speed[p.carrier]);
                MeshRow {
                    reaction: map.reaction[i],
                    relative_speed: [a[0] - b[0], a[1] - b[1], a[2] - b[2]],
                    loss_fraction: 1.0 - p.mesh_efficiency,
                }
            })
            .collect();
        let gears: Vec<MeshRow> = net
            .gears
            .iter()
            .enumerate()
            .map(|(j, g)| MeshRow {
                reaction: map.reaction[np + j],
                relative_speed: map.speed[g.to],
                loss_fraction: 1.0 - g.efficiency,
            })
            .collect();
        Self {
            planetary: MeshBlock::blocks(&planetary),
            gears: MeshBlock::blocks(&gears),
        }
    }

    /// Planetary and gear-train loss power for port torques `t` and coordinates `u`: the sum of
    /// the rows' losses in row order.
    #[inline(always)] // so it is compiled for the caller's target features (the AVX step)
    pub fn mesh_losses_w(&self, t: &[f64; PORTS], u: [f64; 3]) -> (f64, f64) {
        (
            sum_losses(&self.planetary, t, u),
            sum_losses(&self.gears, t, u),
        )
    }
}

/// The sum of the rows' losses of `blocks` in row order.
#[inline(always)]
fn sum_losses(blocks: &[MeshBlock], t: &[f64; PORTS], u: [f64; 3]) -> f64 {
    let mut total = -0.0;
    for b in blocks {
        for w in b.losses_w(t, u) {
            total += w;
        }
    }
    total
}

/// Spin loss and final-drive constants, in SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedLosses {
    /// Spin loss at the rated speed, W.
    pub spin_w: f64,
    /// Rated speed for the spin loss, rad/s.
    pub spin_speed_radps: f64,
    /// Final drive efficiency.
    pub final_drive_efficiency: f64,
}

impl FixedLosses {
    /// From the spec.
    pub fn from_spec(l: &LossSpec) -> Self {
        Self {
            spin_w: l.spin_loss_at_rated_kw * 1e3,
            spin_speed_radps: rpm_to_radps(l.spin_rated_speed_rpm),
            final_drive_efficiency: l.final_drive_efficiency,
        }
    }

    /// Spin loss at input speed `w_e`, W.
    #[inline]
    pub fn spin_loss_w(&self, w_e: f64) -> f64 {
        let r = w_e / self.spin_speed_radps;
        self.spin_w * r * r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocked_mesh_losses_are_the_bits_of_the_row_by_row_sums() {
        use super::super::torque::reaction;
        let v = crate::vehicle::model::Vehicle::bradley().unwrap();
        let t = &v.transmission;
        let net = &t.network;
        let np = net.planetaries.len();
        for (r, map) in t.maps.iter().enumerate() {
            let mut planetary = Vec::new();
            for (i, p) in net.planetaries.iter().enumerate() {
                let (a, b) = (map.speed[p.sun], map.speed[p.carrier]);
                let rel = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
                planetary.push((map.reaction[i], rel, 1.0 - p.mesh_efficiency));
            }
            let gears: Vec<_> = net
                .gears
                .iter()
                .enumerate()
                .map(|(j, g)| (map.reaction[np + j], map.speed[g.to], 1.0 - g.efficiency))
                .collect();
            let row_sum =
                |rows: &[([f64; PORTS], [f64; 3], f64)], p: &[f64; PORTS], u: [f64; 3]| {
                    rows.iter()
                        .map(|(re, sp, lf)| {
                            let lam = reaction(re, p);
                            lf * (lam * (sp[0] * u[0] + sp[1] * u[1] + sp[2] * u[2])).abs()
                        })
                        .sum::<f64>()
                };
            for k in 0..50 {
                let x = k as f64;
                let ports: [f64; PORTS] =
                    std::array::from_fn(|i| 300.0 * (0.7 * x + 1.3 * i as f64).sin());
                let u = [200.0 + x, 37.0 * (x * 0.3).cos(), -51.0 * (x * 0.17).sin()];
                let (pl, ge) = t.range_losses[r].mesh_losses_w(&ports, u);
                assert_eq!(
                    pl.to_bits(),
                    row_sum(&planetary, &ports, u).to_bits(),
                    "range {r}"
                );
                assert_eq!(
                    ge.to_bits(),
                    row_sum(&gears, &ports, u).to_bits(),
                    "range {r}"
                );
            }
        }
    }

    fn hsu() -> HsuModel {
        HsuModel::from_spec(&HsuSpec {
            name: "H".into(),
            displacement_cc: 220.0,
            max_stroke: 1.25,
            max_pressure_bar: 415.0,
            rated_pressure_bar: 400.0,
            rated_speed_rpm: 2600.0,
            leakage_fraction_at_rated: 0.06,
            torque_loss_fraction: 0.04,
            drag_torque_at_rated_nm: 15.0,
        })
    }

    #[test]
    fn hsu_efficiency_falls_at_low_pressure_and_speed_and_matches_the_loss() {
        let h = hsu();
        let w = rpm_to_radps(2600.0);
        let rated = h.efficiency(400e5, w, 1.0).unwrap();
        // [@est-hsu-losses]: 0.80-0.85 near design pressure and speed
        assert!((0.80..=0.88).contains(&rated.overall), "{rated:?}");
        assert!(rated.volumetric > 0.9 && rated.mechanical > 0.85);
        // falls to 0.6-0.7 at low pressure or low speed
        let low_p = h.efficiency(50e5, w, 1.0).unwrap();
        let low_w = h.efficiency(400e5, rpm_to_radps(900.0), 0.3).unwrap();
        assert!(
            low_p.overall < rated.overall && low_p.overall > 0.5,
            "{low_p:?}"
        );
        assert!(low_w.overall < rated.overall, "{low_w:?}");
        // the efficiency and the loss power describe the same thing
        let (dp, e) = (250e5, 0.7);
        let eff = h.efficiency(dp, w, e).unwrap();
        let lambda = dp * h.displacement_m3_per_rad;
        let p_h = dp * h.displacement_m3_per_rad * e * w;
        let loss = h.loss_w(lambda, w, e * w);
        assert!(((1.0 - eff.overall) * p_h - loss).abs() < 1e-6 * loss);
        assert!(h.efficiency(0.0, w, 1.0).is_none());
    }
}
