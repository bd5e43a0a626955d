//! The fit's 95 % intervals: how far each calibrated value could lie from the fitted one given
//! the scatter of the residuals it was fitted to.
//!
//! Each block of the fit ([`super::fit`]) has its own residuals `r` (relative errors of one
//! Table 1 column, `n` targets) and parameters (`p` of them). At the optimum the residuals are
//! linearised, `r(x + dx) ≈ r(x) + J dx`, with the Jacobian `J` (n × p) taken by central
//! differences. The least-squares covariance is `C = s² (JᵀJ)⁻¹` with `s² = Σr² / (n − p)`, and
//! the 95 % interval of parameter `i` is `x_i ± t_{0.975, n−p} √C_ii` (Student's t with `n − p`
//! degrees of freedom; Seber and Wild, *Nonlinear Regression*, 1989, ch. 5; Bates and Watts,
//! *Nonlinear Regression Analysis and Its Applications*, 1988, ch. 2).
//!
//! An interval is degenerate, and none is given, when the parameter sits at a bound of the
//! search (the least-squares optimum is then not a stationary point in that direction and the
//! linearised interval does not hold), when `JᵀJ` is singular (the residuals do not depend on the
//! parameter: unidentifiable), or when no degrees of freedom are left. The parameter is then held
//! at its value and the interval of the others computed without it.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

use super::fit::{column_errors, Column, FitError, Model};
use super::params::{Param, FUEL_BLOCK, N_PARAMS, PARAMS};

/// Central-difference step as a fraction of a parameter's search range.
pub const FD_STEP_OF_RANGE: f64 = 0.01;
/// Two-sided coverage of the interval.
pub const COVERAGE: f64 = 0.95;
/// A parameter within this fraction of its search range from a bound counts as at the bound.
pub const AT_BOUND_OF_RANGE: f64 = 1e-6;
/// Reciprocal condition number of `JᵀJ` below which it counts as singular.
pub const SINGULAR_RCOND: f64 = 1e-12;

/// One parameter's interval from the fit.
#[derive(Debug, Clone, Serialize)]
pub struct Interval {
    /// The parameter's name (as in the fit report).
    pub parameter: String,
    /// The fitted value.
    pub fitted: f64,
    /// The Table 1 column its block is fitted to.
    pub column: Column,
    /// Targets in the block's residuals.
    pub residuals: usize,
    /// Degrees of freedom `n − p` of the block.
    pub dof: usize,
    /// Residual standard deviation `s` of the block (relative error).
    pub residual_sd: f64,
    /// Standard error `√C_ii` (`null` when degenerate).
    pub std_error: Option<f64>,
    /// Lower end of the 95 % interval (`null` when degenerate).
    pub low: Option<f64>,
    /// Upper end of the 95 % interval (`null` when degenerate).
    pub high: Option<f64>,
    /// Why there is no interval, else `null`.
    pub degenerate: Option<String>,
}

/// The blocks of the fit: parameter indices and the column each is fitted to.
fn blocks() -> [(Vec<usize>, Column); 3] {
    [
        (vec![0], Column::NoSteerSpeed),
        (vec![1], Column::SteerSpeed),
        ((FUEL_BLOCK..N_PARAMS).collect(), Column::NoSteerFuel),
    ]
}

fn residuals(
    model: &mut Model<'_>,
    x: &[f64; N_PARAMS],
    col: Column,
) -> Result<Vec<f64>, FitError> {
    let paper = model.paper();
    let e = model.evaluate(x)?;
    Ok(column_errors(&e.rows, paper, col))
}

fn at_bound(p: &Param, x: f64) -> bool {
    let tol = AT_BOUND_OF_RANGE * (p.bounds[1] - p.bounds[0]);
    x <= p.bounds[0] + tol || x >= p.bounds[1] - tol
}

/// The student-t quantile for two-sided [`COVERAGE`] with `dof` degrees of freedom.
pub fn t_quantile(dof: usize) -> f64 {
    let p = 0.5 + 0.5 * COVERAGE;
    StudentsT::new(0.0, 1.0, dof as f64)
        .map(|t| t.inverse_cdf(p))
        .unwrap_or(f64::NAN)
}

/// The intervals of `jac` (n × p, columns the free parameters) with residuals `r`: standard
/// errors, or `None` for a singular `JᵀJ`.
pub fn std_errors(jac: &nalgebra::DMatrix<f64>, r: &[f64]) -> Option<(Vec<f64>, f64)> {
    let (n, p) = jac.shape();
    if n <= p {
        return None;
    }
    let s2 = r.iter().map(|x| x * x).sum::<f64>() / (n - p) as f64;
    let jtj = jac.transpose() * jac;
    let sv = jtj.clone().svd(false, false).singular_values;
    let (max, min) = (sv.max(), sv.min());
    if max.is_nan() || max <= 0.0 || min / max < SINGULAR_RCOND {
        return None;
    }
    let inv = jtj.try_inverse()?;
    Some((
        (0..p).map(|i| (s2 * inv[(i, i)]).sqrt()).collect(),
        s2.sqrt(),
    ))
}

/// The 95 % interval of every calibrated parameter at the fitted values `x` (in [`PARAMS`]
/// order). Runs `1 + 2p` model evaluations per block.
pub fn intervals(model: &mut Model<'_>, x: &[f64; N_PARAMS]) -> Result<Vec<Interval>, FitError> {
    let mut out: Vec<Option<Interval>> = vec![None; N_PARAMS];
    for (idx, col) in blocks() {
        let r0 = residuals(model, x, col)?;
        let n = r0.len();
        let (held, free): (Vec<usize>, Vec<usize>) =
            idx.iter().partition(|&&i| at_bound(&PARAMS[i], x[i]));
        let mut jac = nalgebra::DMatrix::zeros(n, free.len());
        for (k, &i) in free.iter().enumerate() {
            let p = &PARAMS[i];
            let h = FD_STEP_OF_RANGE * (p.bounds[1] - p.bounds[0]);
            let (mut up, mut down) = (*x, *x);
            up[i] = (x[i] + h).min(p.bounds[1]);
            down[i] = (x[i] - h).max(p.bounds[0]);
            let ru = residuals(model, &up, col)?;
            let rd = residuals(model, &down, col)?;
            for row in 0..n {
                jac[(row, k)] = (ru[row] - rd[row]) / (up[i] - down[i]);
            }
        }
        let dof = n.saturating_sub(free.len());
        let se = std_errors(&jac, &r0);
        let s = (r0.iter().map(|v| v * v).sum::<f64>() / dof.max(1) as f64).sqrt();
        let t = t_quantile(dof);
        for &i in &idx {
            let p = &PARAMS[i];
            let base = Interval {
                parameter: p.name.to_string(),
                fitted: x[i],
                column: col,
                residuals: n,
                dof,
                residual_sd: s,
                std_error: None,
                low: None,
                high: None,
                degenerate: None,
            };
            let iv = if held.contains(&i) {
                Interval {
                    degenerate: Some(format!(
                        "at the search bound {} of [{}, {}]: the fit is not stationary there, so \
                         the linearised interval does not hold",
                        if x[i] <= p.bounds[0] {
                            p.bounds[0]
                        } else {
                            p.bounds[1]
                        },
                        p.bounds[0],
                        p.bounds[1]
                    )),
                    ..base
                }
            } else {
                let k = free.iter().position(|&f| f == i).unwrap_or(0);
                match &se {
                    Some((e, _)) if e[k].is_finite() && t.is_finite() => Interval {
                        std_error: Some(e[k]),
                        low: Some(x[i] - t * e[k]),
                        high: Some(x[i] + t * e[k]),
                        ..base
                    },
                    _ => Interval {
                        degenerate: Some(
                            "J^T J is singular or no degrees of freedom remain: the residuals do \
                             not determine this parameter (unidentifiable)"
                                .into(),
                        ),
                        ..base
                    },
                }
            };
            out[i] = Some(iv);
        }
    }
    Ok(out.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_t_quantile_matches_the_table() {
        // Student's t, 97.5 %: 2.365 at 7 dof, 2.571 at 5 dof, 1.960 in the limit
        assert!((t_quantile(7) - 2.3646).abs() < 1e-3);
        assert!((t_quantile(5) - 2.5706).abs() < 1e-3);
        assert!((t_quantile(100_000) - 1.95996).abs() < 1e-3);
    }

    #[test]
    fn a_straight_line_fit_gives_the_textbook_standard_errors() {
        // y = a + b x at x = 0..4 with residuals r: se(b) = s / sqrt(Sxx), Sxx = 10
        let xs = [0.0, 1.0, 2.0, 3.0, 4.0];
        let r = [0.1, -0.2, 0.05, 0.15, -0.1];
        let jac = nalgebra::DMatrix::from_fn(5, 2, |i, j| if j == 0 { 1.0 } else { xs[i] });
        let (se, s) = std_errors(&jac, &r).unwrap();
        let s_want = (r.iter().map(|v| v * v).sum::<f64>() / 3.0).sqrt();
        assert!((s - s_want).abs() < 1e-12);
        assert!((se[1] - s_want / 10f64.sqrt()).abs() < 1e-12, "{se:?}");
        // se(a) = s sqrt(1/n + xbar^2/Sxx) = s sqrt(0.2 + 0.4)
        assert!((se[0] - s_want * 0.6f64.sqrt()).abs() < 1e-12, "{se:?}");
        // a column of zeros: the parameter does not act, no interval
        let flat = nalgebra::DMatrix::from_fn(5, 2, |i, j| if j == 0 { 1.0 } else { 0.0 * xs[i] });
        assert!(std_errors(&flat, &r).is_none());
    }
}
