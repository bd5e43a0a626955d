//! Speeds at given strokes: the hot-path kinematics of one range.
//!
//! With `u = (w_e, w_mL, w_mR)` and the per-range rows `p_i` (pump `i`) and `o_i` (output `i`),
//! the HSU rows `w_mi = e_i (p_i . u)` give the 2x2 system
//!
//! ```text
//! (I - E P_m) h = E p_0,      h = (w_mL, w_mR) / w_e,  E = diag(e_L, e_R)
//! ```
//!
//! where `p_0` are the pump coefficients on `w_e` and `P_m` those on the motors. The output speed
//! ratios are then `G_i = o_i0 + o_i1 h_L + o_i2 h_R` (output member speed per input speed, before
//! the final drive), and their stroke derivatives follow from differentiating the 2x2 system:
//! `dh/de_j = (I - E P_m)^-1 (unit_j * pump_ratio_j)`. Everything here is a handful of
//! multiply-adds, no allocation.

use super::range_map::RangeMap;

/// The rows of one range the hot path needs, copied out of [`RangeMap`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeKinematics {
    /// Pump speed rows (left, right) on `(w_e, w_mL, w_mR)`.
    pub pump: [[f64; 3]; 2],
    /// Output speed rows (left, right).
    pub output: [[f64; 3]; 2],
}

/// Speed ratios at one stroke pair, all per unit input speed.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ratios {
    /// Motor speed / input speed, left and right.
    pub motor: [f64; 2],
    /// Pump speed / input speed.
    pub pump: [f64; 2],
    /// Output member speed / input speed (before the final drive).
    pub output: [f64; 2],
    /// `d output[i] / d e[j]`.
    pub doutput_de: [[f64; 2]; 2],
}

/// A stroke pair for which `I - E P_m` is this close to singular has no finite motor speed.
const SINGULAR_PIVOT: f64 = 1e-12;

impl RangeKinematics {
    /// Extracts the hot-path rows of a solved range.
    pub fn new(map: &RangeMap, pump_nodes: [usize; 2], output_nodes: [usize; 2]) -> Self {
        Self {
            pump: [map.speed[pump_nodes[0]], map.speed[pump_nodes[1]]],
            output: [map.speed[output_nodes[0]], map.speed[output_nodes[1]]],
        }
    }

    /// Speed ratios and their stroke derivatives at strokes `e = [e_L, e_R]`.
    /// Returns `None` only if the HSU rows make the motor speeds indeterminate (impossible for a
    /// network whose pumps are geared to the input, like the HMPT500-3).
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn ratios(&self, e: [f64; 2]) -> Option<Ratios> {
        let p = &self.pump;
        let s00 = 1.0 - e[0] * p[0][1];
        let s01 = -e[0] * p[0][2];
        let s10 = -e[1] * p[1][1];
        let s11 = 1.0 - e[1] * p[1][2];
        let det = s00 * s11 - s01 * s10;
        if det.abs() < SINGULAR_PIVOT {
            return None;
        }
        let inv = 1.0 / det;
        let r0 = e[0] * p[0][0];
        let r1 = e[1] * p[1][0];
        let h0 = (s11 * r0 - s01 * r1) * inv;
        let h1 = (s00 * r1 - s10 * r0) * inv;
        let pump = [
            p[0][0] + p[0][1] * h0 + p[0][2] * h1,
            p[1][0] + p[1][1] * h0 + p[1][2] * h1,
        ];
        // dh/de_j = S^-1 * (unit_j * pump_j)
        let dh0 = [s11 * pump[0] * inv, -s10 * pump[0] * inv];
        let dh1 = [-s01 * pump[1] * inv, s00 * pump[1] * inv];
        let o = &self.output;
        let output = [
            o[0][0] + o[0][1] * h0 + o[0][2] * h1,
            o[1][0] + o[1][1] * h0 + o[1][2] * h1,
        ];
        let doutput_de = [
            [
                o[0][1] * dh0[0] + o[0][2] * dh0[1],
                o[0][1] * dh1[0] + o[0][2] * dh1[1],
            ],
            [
                o[1][1] * dh0[0] + o[1][2] * dh0[1],
                o[1][1] * dh1[0] + o[1][2] * dh1[1],
            ],
        ];
        Some(Ratios {
            motor: [h0, h1],
            pump,
            output,
            doutput_de,
        })
    }
}
