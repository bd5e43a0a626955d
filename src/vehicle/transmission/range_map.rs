//! Per-range linear maps, solved once when the transmission is built.
//!
//! **Speeds.** In one range the constant rows plus the engaged clutch or brake form `M x + B u = 0`,
//! where `x` are the member speeds other than the input and the two HSU motors and
//! `u = (w_e, w_mL, w_mR)`. Leaving the HSU stroke rows out makes the system independent of stroke,
//! so `x = -M^-1 B u` is one constant `n x 3` map per range; the strokes enter afterwards through
//! the two HSU rows `w_m = e w_p` (a 2x2 solve, see [`super::kinematics`]).
//!
//! **Reactions.** The same rows `C` (over all nodes) give every element's reaction torque from the
//! torques applied at the seven ports (input, two outputs, two pumps, two motors): member
//! equilibrium is `C^T lambda + tau = 0`; `C` has full row rank, so `lambda = -(C C^T)^-1 C tau`,
//! again one constant matrix per range.

use nalgebra::{DMatrix, DVector, SymmetricEigen};

use super::network::{GearNetwork, INPUT};
use crate::validate::{Checker, SpecError};

/// Number of torque ports: input, left output, right output, left pump, left motor, right pump,
/// right motor.
pub const PORTS: usize = 7;

/// Port indices into a `[f64; PORTS]` torque vector.
pub mod port {
    /// Input shaft.
    pub const INPUT: usize = 0;
    /// Left output.
    pub const OUT_L: usize = 1;
    /// Right output.
    pub const OUT_R: usize = 2;
    /// Left pump.
    pub const PUMP_L: usize = 3;
    /// Left motor.
    pub const MOTOR_L: usize = 4;
    /// Right pump.
    pub const PUMP_R: usize = 5;
    /// Right motor.
    pub const MOTOR_R: usize = 6;
}

/// A relative singular value below this marks a singular range system. The HMPT500-3 systems have
/// condition numbers of tens, so anything near this is a modelling error, not round-off.
pub const SINGULAR_TOLERANCE: f64 = 1e-10;

/// A null-space component above this (of a unit null vector) marks a member as undetermined.
const FREE_MEMBER_THRESHOLD: f64 = 1e-6;

/// The solved linear maps of one range.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeMap {
    /// Range name.
    pub name: String,
    /// For every node, its speed as coefficients on `(w_e, w_mL, w_mR)`.
    pub speed: Vec<[f64; 3]>,
    /// For every equation of the range (permanent rows first, then engaged elements), its
    /// reaction torque per unit torque at each port.
    pub reaction: Vec<[f64; PORTS]>,
    /// 2-norm condition number of the stroke-free system `M`.
    pub condition_number: f64,
}

impl RangeMap {
    /// Solves range `r` of `net`; a singular or non-square system is an error naming the range
    /// and the members it leaves free.
    pub fn solve(net: &GearNetwork, r: usize, c: &Checker) -> Result<Self, SpecError> {
        let range = &net.ranges[r];
        let rows: Vec<_> = net.range_equations(r).collect();
        let motors = [net.hsu[0].motor, net.hsu[1].motor];
        let inputs = [INPUT, motors[0], motors[1]];
        let unknown_nodes: Vec<usize> = (0..net.nodes.len())
            .filter(|n| !inputs.contains(n))
            .collect();
        let col_of = |node: usize| unknown_nodes.iter().position(|&n| n == node);
        let mut m = DMatrix::<f64>::zeros(rows.len(), unknown_nodes.len());
        let mut b = DMatrix::<f64>::zeros(rows.len(), 3);
        for (i, eq) in rows.iter().enumerate() {
            for &(node, coef) in &eq.terms {
                if let Some(j) = col_of(node) {
                    m[(i, j)] += coef;
                } else {
                    let j = inputs.iter().position(|&n| n == node).unwrap_or(0);
                    b[(i, j)] += coef;
                }
            }
        }
        let rc = c.sub(&format!("range[{r}]"));
        let name_list = |free: &[usize]| {
            free.iter()
                .map(|&j| net.nodes[unknown_nodes[j]].as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        if rows.len() != unknown_nodes.len() {
            let free = free_columns(&m);
            return Err(rc.error(
                "engaged",
                format!(
                    "range `{}` has {} speed equations for {} unknown member speeds (HSU motor \
                     speeds given); {}",
                    range.name,
                    rows.len(),
                    unknown_nodes.len(),
                    if free.is_empty() {
                        "the system is over-determined".to_string()
                    } else {
                        format!("members left free: {}", name_list(&free))
                    }
                ),
            ));
        }
        let svd = m.clone().svd(false, false);
        let smax = svd.singular_values.max();
        let smin = svd.singular_values.min();
        if smax.is_nan() || smax <= 0.0 || smin / smax < SINGULAR_TOLERANCE {
            let free = free_columns(&m);
            return Err(rc.error(
                "engaged",
                format!(
                    "range `{}` gives a singular speed system; members left free: {}",
                    range.name,
                    name_list(&free)
                ),
            ));
        }
        let lu = m.lu();
        let x = lu.solve(&(-&b)).ok_or_else(|| {
            rc.error(
                "engaged",
                format!("range `{}`: speed system could not be solved", range.name),
            )
        })?;
        let mut speed = vec![[0.0; 3]; net.nodes.len()];
        for (k, &node) in inputs.iter().enumerate() {
            speed[node][k] = 1.0;
        }
        for (j, &node) in unknown_nodes.iter().enumerate() {
            speed[node] = [x[(j, 0)], x[(j, 1)], x[(j, 2)]];
        }

        // Reactions: lambda = -(C C^T)^-1 C tau.
        let mut cfull = DMatrix::<f64>::zeros(rows.len(), net.nodes.len());
        for (i, eq) in rows.iter().enumerate() {
            for &(node, coef) in &eq.terms {
                cfull[(i, node)] += coef;
            }
        }
        let cct = &cfull * cfull.transpose();
        let pinv = cct.lu().solve(&cfull).ok_or_else(|| {
            rc.error(
                "engaged",
                format!("range `{}`: reaction system is singular", range.name),
            )
        })?;
        let port_nodes = net.port_nodes();
        let reaction = (0..rows.len())
            .map(|i| {
                let mut r = [0.0; PORTS];
                for (p, &node) in port_nodes.iter().enumerate() {
                    r[p] = -pinv[(i, node)];
                }
                r
            })
            .collect();
        Ok(Self {
            name: range.name.clone(),
            speed,
            reaction,
            condition_number: smax / smin,
        })
    }
}

/// Columns of `m` that carry weight in its null space (the members the equations leave free).
fn free_columns(m: &DMatrix<f64>) -> Vec<usize> {
    let n = m.ncols();
    let mtm = m.transpose() * m;
    let eig = SymmetricEigen::new(mtm);
    let lmax = eig
        .eigenvalues
        .iter()
        .fold(0.0_f64, |a, &b| a.max(b.abs()))
        .max(1.0);
    let mut free = vec![false; n];
    for (k, &l) in eig.eigenvalues.iter().enumerate() {
        if l.abs() <= SINGULAR_TOLERANCE * lmax {
            for (j, f) in free.iter_mut().enumerate() {
                if eig.eigenvectors[(j, k)].abs() > FREE_MEMBER_THRESHOLD {
                    *f = true;
                }
            }
        }
    }
    (0..n).filter(|&j| free[j]).collect()
}

/// The paper's full square speed system of range `r` at strokes `e = [e_L, e_R]`: every node but
/// the input is unknown (22 for the HMPT500-3) and the two HSU rows `w_m - e w_p = 0` are included.
/// Returns `(A, b)` with `A x = b` for unit input speed; used to check rank and the fast maps.
pub fn full_speed_system(net: &GearNetwork, r: usize, e: [f64; 2]) -> (DMatrix<f64>, DVector<f64>) {
    let rows: Vec<_> = net.range_equations(r).collect();
    let n = net.unknowns();
    let mut a = DMatrix::<f64>::zeros(rows.len() + 2, n);
    let mut b = DVector::<f64>::zeros(rows.len() + 2);
    for (i, eq) in rows.iter().enumerate() {
        for &(node, coef) in &eq.terms {
            if node == INPUT {
                b[i] -= coef;
            } else {
                a[(i, node - 1)] += coef;
            }
        }
    }
    for (s, h) in net.hsu.iter().enumerate() {
        let i = rows.len() + s;
        a[(i, h.motor - 1)] += 1.0;
        a[(i, h.pump - 1)] -= e[s];
    }
    (a, b)
}
