//! The HMPT500-3 (or any steering transmission of its kind) as a linear gear network.
//!
//! A network of planetary sets, fixed gear trains, shafts, clutches, brakes and two hydrostatic
//! units (HSUs) is read from data ([`spec`]), turned into linear speed equations ([`network`]),
//! and solved once per range into constant maps ([`range_map`]). Each simulation step then costs a
//! 2x2 solve for the motor speeds ([`kinematics`]), a 2x2 solve for the torques ([`torque`]) and a
//! few dot products for the losses ([`losses`]). The controller pieces (range selection at the
//! synchronous points, stroke limits with steering authority) are in [`controller`]; the
//! range table and self-checks that `tracksim transmission` prints are in [`report`]. The
//! HMPT500-3 reconstruction itself is documented in [`hmpt500`].

pub mod controller;
pub mod hmpt500;
pub mod kinematics;
pub mod losses;
pub mod network;
pub mod range_map;
pub mod ratio_control;
pub mod report;
pub mod spec;
pub mod torque;

use kinematics::{RangeKinematics, Ratios};
use losses::{FixedLosses, HsuModel, LossBreakdown, RangeLosses};
use network::{GearNetwork, INPUT};
use range_map::{RangeMap, PORTS};
use spec::{ControlSpec, TransmissionSpec};
use torque::IdealTorques;

use crate::validate::{Checker, SpecError};

/// Whether component losses are charged (normal) or switched off (for lossless checks).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LossMode {
    /// Every component's loss is charged to the input.
    #[default]
    Enabled,
    /// Ideal, lossless transmission.
    Lossless,
}

/// One evaluated operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OperatingPoint {
    /// Speed ratios at the output members (before the final drive) and their stroke derivatives.
    pub ratios: Ratios,
    /// Sprocket speed per input speed, left and right (`G_L`, `G_R` of the paper's eq. 4-5).
    pub sprocket_ratio: [f64; 2],
    /// `d G_i / d e_j`.
    pub dsprocket_de: [[f64; 2]; 2],
    /// The lossless torques.
    pub ideal: IdealTorques,
    /// HSU working pressures, Pa (signed: positive when the motor drives its output forward).
    pub pressure_pa: [f64; 2],
    /// Loss breakdown (all zero when lossless).
    pub losses: LossBreakdown,
    /// Torque drawn from the engine: ideal input torque plus the losses at this input speed.
    pub input_torque_nm: f64,
}

impl OperatingPoint {
    /// Overall efficiency `P_out / (P_out + P_loss)` for an output power `p_out_w > 0`; 1 when
    /// the outputs absorb no net power.
    pub fn efficiency(&self, p_out_w: f64) -> f64 {
        let loss = self.losses.total_w();
        if p_out_w > 0.0 {
            p_out_w / (p_out_w + loss)
        } else {
            1.0
        }
    }
}

/// A built transmission: network, per-range maps, HSU and loss constants, control limits.
#[derive(Debug, Clone)]
pub struct Transmission {
    /// Where the topology comes from (the spec's `source`).
    pub source: String,
    /// The network.
    pub network: GearNetwork,
    /// Solved maps, one per range in spec order.
    pub maps: Vec<RangeMap>,
    kinematics: Vec<RangeKinematics>,
    range_losses: Vec<RangeLosses>,
    /// Left and right HSU constants.
    pub hsu: [HsuModel; 2],
    /// Spin and final-drive constants.
    pub fixed: FixedLosses,
    /// Final drive ratio.
    pub final_drive_ratio: f64,
    /// Control limits.
    pub control: ControlSpec,
    /// Indices of the forward ranges in order of speed.
    pub forward: Vec<usize>,
    /// Indices of the reverse ranges.
    pub reverse: Vec<usize>,
    /// Loss mode.
    pub loss_mode: LossMode,
}

impl Transmission {
    /// Builds and checks the transmission described by `spec` (from `file`, table
    /// `[transmission]`). Every range must give a square, nonsingular speed system.
    pub fn from_spec(spec: &TransmissionSpec, file: &str) -> Result<Self, SpecError> {
        let c = Checker::new(file).sub("transmission");
        let network = GearNetwork::build(spec, &c)?;
        let mut maps = Vec::new();
        for r in 0..network.ranges.len() {
            maps.push(RangeMap::solve(&network, r, &c)?);
        }
        let pumps = [network.hsu[0].pump, network.hsu[1].pump];
        let kinematics = maps
            .iter()
            .map(|m| RangeKinematics::new(m, pumps, network.outputs))
            .collect();
        let range_losses = maps.iter().map(|m| RangeLosses::new(&network, m)).collect();
        let hsu_spec = |name: &str| spec.hsu.iter().find(|h| h.name == name);
        let (Some(hl), Some(hr)) = (hsu_spec(&spec.hsus.left), hsu_spec(&spec.hsus.right)) else {
            return Err(c.error(
                "hsus",
                "left and right must name [[transmission.hsu]] entries",
            ));
        };
        let forward: Vec<usize> = (0..network.ranges.len())
            .filter(|&r| network.ranges[r].forward)
            .collect();
        let reverse = (0..network.ranges.len())
            .filter(|&r| !network.ranges[r].forward)
            .collect();
        if forward.is_empty() {
            return Err(c.error("range", "needs at least one forward range"));
        }
        Ok(Self {
            source: spec.source.clone(),
            network,
            maps,
            kinematics,
            range_losses,
            hsu: [HsuModel::from_spec(hl), HsuModel::from_spec(hr)],
            fixed: FixedLosses::from_spec(&spec.losses),
            final_drive_ratio: spec.final_drive_ratio,
            control: spec.control.clone(),
            forward,
            reverse,
            loss_mode: LossMode::Enabled,
        })
    }

    /// The same transmission with losses switched on or off.
    pub fn with_loss_mode(mut self, mode: LossMode) -> Self {
        self.loss_mode = mode;
        self
    }

    /// Number of ranges.
    pub fn range_count(&self) -> usize {
        self.maps.len()
    }

    /// Speed ratios of range `r` at strokes `e`.
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn ratios(&self, r: usize, e: [f64; 2]) -> Option<Ratios> {
        self.kinematics[r].ratios(e)
    }

    /// Sprocket speed per input speed, left and right, in range `r` at strokes `e`.
    #[inline]
    pub fn sprocket_ratio(&self, r: usize, e: [f64; 2]) -> Option<[f64; 2]> {
        let q = self.ratios(r, e)?;
        let fd = self.final_drive_ratio;
        Some([q.output[0] / fd, q.output[1] / fd])
    }

    /// Evaluates range `r` at input speed `w_e` (rad/s), strokes `e` and sprocket torques
    /// `t_sprocket` (torque each final drive delivers to its sprocket, N·m): ratios, lossless
    /// torques, pressures, losses and the torque drawn from the engine. Allocation-free.
    #[inline(always)] // compiled into the AVX steady solve (`analysis::steady`)
    pub fn evaluate(
        &self,
        r: usize,
        w_e: f64,
        e: [f64; 2],
        t_sprocket: [f64; 2],
    ) -> Option<OperatingPoint> {
        let ratios = self.kinematics[r].ratios(e)?;
        self.evaluate_with(r, w_e, e, &ratios, t_sprocket)
    }

    /// [`Transmission::evaluate`] with the ratios at `e` already known (`ratios` must be
    /// `self.ratios(r, e)`): the step loop needs them before the torques, so they are not solved
    /// twice. Allocation-free.
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn evaluate_with(
        &self,
        r: usize,
        w_e: f64,
        e: [f64; 2],
        ratios: &Ratios,
        t_sprocket: [f64; 2],
    ) -> Option<OperatingPoint> {
        let ratios = *ratios;
        let k = &self.kinematics[r];
        let fd = self.final_drive_ratio;
        let t_out = [t_sprocket[0] / fd, t_sprocket[1] / fd];
        let ideal = IdealTorques::solve(k, e, t_out)?;
        let pressure_pa = [
            self.hsu[0].pressure_pa(ideal.motor_nm[0]),
            self.hsu[1].pressure_pa(ideal.motor_nm[1]),
        ];
        let losses = match self.loss_mode {
            LossMode::Lossless => LossBreakdown::default(),
            LossMode::Enabled => {
                let u = [w_e, ratios.motor[0] * w_e, ratios.motor[1] * w_e];
                let ports = ideal.port_torques(e, t_out);
                let (planetary_w, gears_w) = self.range_losses[r].mesh_losses_w(&ports, u);
                // Written out per side: `[0, 1].map(..)` stayed an out-of-line call in the step.
                let hsu_loss = |s: usize| {
                    self.hsu[s].loss_w(
                        ideal.motor_nm[s],
                        ratios.pump[s] * w_e,
                        ratios.motor[s] * w_e,
                    )
                };
                let hsu_w = [hsu_loss(0), hsu_loss(1)];
                let fd_loss = 1.0 - self.fixed.final_drive_efficiency;
                let final_drive_loss =
                    |s: usize| fd_loss * (t_out[s] * ratios.output[s] * w_e).abs();
                let final_drive_w = [final_drive_loss(0), final_drive_loss(1)];
                LossBreakdown {
                    planetary_w,
                    gears_w,
                    hsu_w,
                    spin_w: self.fixed.spin_loss_w(w_e),
                    final_drive_w,
                }
            }
        };
        let loss_torque = if w_e.abs() > MIN_INPUT_SPEED_RADPS {
            losses.total_w() / w_e
        } else {
            0.0
        };
        Some(OperatingPoint {
            ratios,
            sprocket_ratio: [ratios.output[0] / fd, ratios.output[1] / fd],
            dsprocket_de: [
                [ratios.doutput_de[0][0] / fd, ratios.doutput_de[0][1] / fd],
                [ratios.doutput_de[1][0] / fd, ratios.doutput_de[1][1] / fd],
            ],
            ideal,
            pressure_pa,
            losses,
            input_torque_nm: ideal.input_nm + loss_torque,
        })
    }

    /// Every node's speed (rad/s) in range `r` at input speed `w_e` and strokes `e`, in
    /// [`GearNetwork::nodes`] order. Allocates; for reports and checks, not the step loop.
    pub fn member_speeds(&self, r: usize, w_e: f64, e: [f64; 2]) -> Option<Vec<f64>> {
        let q = self.ratios(r, e)?;
        let u = [w_e, q.motor[0] * w_e, q.motor[1] * w_e];
        Some(
            self.maps[r]
                .speed
                .iter()
                .map(|a| a[0] * u[0] + a[1] * u[1] + a[2] * u[2])
                .collect(),
        )
    }

    /// The torque every element applies to every node (N·m), summed per node, in range `r` for
    /// lossless torques `ideal` at strokes `e` and output torques `t_out`. At equilibrium each
    /// entry equals minus the external torque on that node. Allocates; for reports and checks.
    pub fn member_torques(
        &self,
        r: usize,
        e: [f64; 2],
        t_out: [f64; 2],
        ideal: &IdealTorques,
    ) -> Vec<f64> {
        let mut node_t = vec![0.0; self.network.nodes.len()];
        self.member_torques_into(r, &ideal.port_torques(e, t_out), &mut node_t);
        node_t
    }

    /// [`Transmission::member_torques`] for the port torques `ports` (`IdealTorques::port_torques`)
    /// into `node_t`, one entry per node (overwritten). Allocation-free, for sweeps.
    pub fn member_torques_into(&self, r: usize, ports: &[f64; 7], node_t: &mut [f64]) {
        node_t.fill(0.0);
        for (eq, row) in self.network.range_equations(r).zip(&self.maps[r].reaction) {
            let lam = torque::reaction(row, ports);
            for &(node, coef) in &eq.terms {
                node_t[node] += coef * lam;
            }
        }
    }

    /// [`Transmission::member_torques_into`] for `N` sets of port torques at once:
    /// `ports[k][j]` is the torque at port `k` of set `j`, and `node_t[i][j]` (one entry per node,
    /// overwritten) receives node `i`'s sum for set `j`. Each sum takes the same products in the
    /// same order as the one-set form, so the results are bit-identical to it; the equations are
    /// walked once for all sets. Allocation-free, for sweeps.
    #[inline(always)] // compiled into the AVX sweep of `report::power_checks`
    pub fn member_torques_sets_into<const N: usize>(
        &self,
        r: usize,
        ports: &[[f64; N]; PORTS],
        node_t: &mut [[f64; N]],
    ) {
        node_t.fill([0.0; N]);
        for (eq, row) in self.network.range_equations(r).zip(&self.maps[r].reaction) {
            // `torque::reaction` per set: row . ports, summed in port order.
            let mut lam = ports[0].map(|p| row[0] * p);
            for (a, port) in row.iter().zip(ports).skip(1) {
                for (l, p) in lam.iter_mut().zip(port) {
                    *l += a * p;
                }
            }
            for &(node, coef) in &eq.terms {
                for (t, l) in node_t[node].iter_mut().zip(&lam) {
                    *t += coef * l;
                }
            }
        }
    }

    /// Name of node `i`.
    pub fn node_name(&self, i: usize) -> &str {
        &self.network.nodes[i]
    }

    /// Index of the input node.
    pub fn input_node(&self) -> usize {
        INPUT
    }
}

/// Below this input speed (rad/s, about 1 rpm) the loss torque is not divided by speed: the
/// engine is stalled and the run ends with a diagnosis anyway.
pub const MIN_INPUT_SPEED_RADPS: f64 = 0.1;
