//! The lossless torque solve: short by one, as the source paper says.
//!
//! Virtual power over the three free coordinates `u = (w_e, w_mL, w_mR)` of the stroke-free
//! network gives three equations. With the two output torques `T_oL`, `T_oR` given (they come from
//! the vehicle model: the HMPT500-3 enforces a speed difference but has no torque bias), the
//! unknowns are the input torque `T_in` and the two HSU reactions `lambda_L`, `lambda_R`
//! (motor torques; pressure `dp = 2 pi lambda / D`):
//!
//! ```text
//! T_in a_in + lambda_L (a_mL - e_L a_pL) + lambda_R (a_mR - e_R a_pR) = T_oL a_oL + T_oR a_oR
//! ```
//!
//! where `a_x` is node `x`'s row of the range's speed map. Dotting with the actual `u` (for which
//! `a_m . u = e a_p . u`) gives `T_in w_e = T_oL w_oL + T_oR w_oR`: power balance holds exactly.

use super::kinematics::RangeKinematics;
use super::range_map::{port, PORTS};

/// The lossless torques of one operating point.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct IdealTorques {
    /// Torque drawn from the input shaft, N·m.
    pub input_nm: f64,
    /// HSU motor torques (left, right), N·m; pump torque is `e` times this.
    pub motor_nm: [f64; 2],
}

/// A 3x3 determinant below this (relative to the matrix scale) means the stroke pair makes the
/// torque equations singular; it cannot happen for pumps geared to the input.
const SINGULAR_DET: f64 = 1e-14;

impl IdealTorques {
    /// Solves the three torque equations of a range at strokes `e` for output torques
    /// `t_out = [T_oL, T_oR]` (torque each output delivers to its final drive, N·m).
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn solve(k: &RangeKinematics, e: [f64; 2], t_out: [f64; 2]) -> Option<Self> {
        let p = &k.pump;
        let o = &k.output;
        // Columns: a_in = (1,0,0); c1 = (0,1,0) - e_L p_L; c2 = (0,0,1) - e_R p_R.
        let c1 = [-e[0] * p[0][0], 1.0 - e[0] * p[0][1], -e[0] * p[0][2]];
        let c2 = [-e[1] * p[1][0], -e[1] * p[1][1], 1.0 - e[1] * p[1][2]];
        let rhs = [
            t_out[0] * o[0][0] + t_out[1] * o[1][0],
            t_out[0] * o[0][1] + t_out[1] * o[1][1],
            t_out[0] * o[0][2] + t_out[1] * o[1][2],
        ];
        // The first column is a unit vector, so the system reduces to the 2x2 in rows 1 and 2.
        let det = c1[1] * c2[2] - c2[1] * c1[2];
        if det.abs() < SINGULAR_DET {
            return None;
        }
        let lam_l = (rhs[1] * c2[2] - c2[1] * rhs[2]) / det;
        let lam_r = (c1[1] * rhs[2] - rhs[1] * c1[2]) / det;
        let input_nm = rhs[0] - lam_l * c1[0] - lam_r * c2[0];
        Some(Self {
            input_nm,
            motor_nm: [lam_l, lam_r],
        })
    }

    /// The torques applied to the gear network at its seven ports (see [`port`]).
    #[inline(always)] // compiled into the AVX step (`Simulation::step`)
    pub fn port_torques(&self, e: [f64; 2], t_out: [f64; 2]) -> [f64; PORTS] {
        let mut t = [0.0; PORTS];
        t[port::INPUT] = self.input_nm;
        t[port::OUT_L] = -t_out[0];
        t[port::OUT_R] = -t_out[1];
        t[port::PUMP_L] = -e[0] * self.motor_nm[0];
        t[port::MOTOR_L] = self.motor_nm[0];
        t[port::PUMP_R] = -e[1] * self.motor_nm[1];
        t[port::MOTOR_R] = self.motor_nm[1];
        t
    }
}

/// `row . t` for a reaction row and a port torque vector.
#[inline]
pub fn reaction(row: &[f64; PORTS], t: &[f64; PORTS]) -> f64 {
    row.iter().zip(t).map(|(a, b)| a * b).sum()
}
