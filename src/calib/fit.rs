//! The fit: block-coordinate least squares over the five parameters of [`super::params`].
//!
//! Each block has its own published column, so the blocks are fitted in turn and the round is
//! repeated until the parameters settle (the coupling is weak: the running-gear loss changes the
//! speed on grade a little, the grades change the fuel):
//!
//! 1. `grade_scale` minimises the squared relative errors of the W/O-steer average speeds
//!    (a scan of the bounds, then golden-section refinement around the best scan point);
//! 2. `radius_scale` the same for the with-steer average speeds;
//! 3. `(accessory_power_w, c_rr0_pct)` minimise the squared relative errors of the W/O-steer
//!    fuel by Gauss-Newton (fuel is nearly linear in both: a per-time and a per-distance term),
//!    with finite-difference Jacobians, clamped to the bounds.
//!
//! Every evaluation rebuilds the vehicle and the course from their edited TOML text and reruns
//! the quasi-dynamic laps, so the fit exercises exactly what `tracksim quasi` computes.

use serde::Serialize;

use super::params::{
    Doc, FileKind, Param, FUEL_BLOCK, GRADE_SCALE, N_PARAMS, PARAMS, RADIUS_SCALE,
};
use crate::course::Course;
use crate::quasi::paper::PaperRow;
use crate::quasi::{quasi_table, QuasiModel, QuasiRow, Start};
use crate::vehicle::model::Vehicle;

/// Scan points of a one-parameter block before refinement.
const SCAN_POINTS: usize = 15;
/// Golden-section steps after the scan (the bracket shrinks by 0.618 each).
const GOLDEN_STEPS: usize = 14;
/// Gauss-Newton iterations of the fuel block.
const GN_STEPS: usize = 6;
/// Step halvings of the fuel block's line search.
const LINE_SEARCH_HALVINGS: usize = 6;
/// Relative finite-difference step of the fuel block.
const FD_REL: f64 = 0.02;
/// Block rounds.
const ROUNDS: usize = 3;

/// The two input files as text.
#[derive(Debug, Clone)]
pub struct Inputs {
    /// Vehicle file name and text.
    pub vehicle: (String, String),
    /// Course file name and text.
    pub course: (String, String),
}

/// What one evaluation gives.
#[derive(Debug, Clone, Serialize)]
pub struct Evaluation {
    /// Parameter values, in [`PARAMS`] order.
    pub values: [f64; N_PARAMS],
    /// Quasi rows at the paper's targets.
    pub rows: Vec<QuasiRow>,
}

/// Why the fit stopped.
#[derive(Debug, thiserror::Error)]
pub enum FitError {
    /// A file or key problem.
    #[error(transparent)]
    Param(#[from] super::params::ParamError),
    /// The edited vehicle does not load.
    #[error("vehicle: {0}")]
    Vehicle(String),
    /// The edited course does not load.
    #[error("course: {0}")]
    Course(String),
    /// The quasi calculation failed.
    #[error("quasi-dynamic lap: {0}")]
    Quasi(String),
}

/// The model with parameter values applied.
pub struct Model<'a> {
    inputs: &'a Inputs,
    paper: &'a [PaperRow],
    threads: usize,
    /// Evaluations run so far.
    pub evaluations: usize,
}

impl<'a> Model<'a> {
    /// A model of `inputs` compared with `paper` on `threads` threads.
    pub fn new(inputs: &'a Inputs, paper: &'a [PaperRow], threads: usize) -> Self {
        Self {
            inputs,
            paper,
            threads,
            evaluations: 0,
        }
    }

    /// The published rows the model is compared with.
    pub fn paper(&self) -> &'a [PaperRow] {
        self.paper
    }

    /// The inputs' current values of the parameters (the fit itself starts from the estimate
    /// set, [`super::prior::Prior`]).
    pub fn current(&self) -> Result<[f64; N_PARAMS], FitError> {
        let vd = Doc::parse(&self.inputs.vehicle.0, &self.inputs.vehicle.1)?;
        let cd = Doc::parse(&self.inputs.course.0, &self.inputs.course.1)?;
        let get = |p: &Param| match p.file {
            FileKind::Vehicle => vd.get(p.key, f64::NAN),
            FileKind::Course => cd.get(p.key, 1.0),
        };
        let mut out = [0.0; N_PARAMS];
        for (o, p) in out.iter_mut().zip(&PARAMS) {
            *o = get(p)?;
        }
        Ok(out)
    }

    /// The vehicle and course texts with `values` written in (with `comment`s if given).
    pub fn texts(
        &self,
        values: &[f64; N_PARAMS],
        comment: Option<&dyn Fn(&Param) -> String>,
    ) -> Result<(String, String), FitError> {
        let mut vd = Doc::parse(&self.inputs.vehicle.0, &self.inputs.vehicle.1)?;
        let mut cd = Doc::parse(&self.inputs.course.0, &self.inputs.course.1)?;
        for (p, &x) in PARAMS.iter().zip(values) {
            let c = comment.map(|f| f(p));
            match p.file {
                FileKind::Vehicle => vd.set(p.key, x, c.as_deref())?,
                FileKind::Course => cd.set(p.key, x, c.as_deref())?,
            }
        }
        Ok((vd.text(), cd.text()))
    }

    /// Runs the quasi laps at the paper's targets with `values`.
    pub fn evaluate(&mut self, values: &[f64; N_PARAMS]) -> Result<Evaluation, FitError> {
        self.evaluations += 1;
        let (vt, ct) = self.texts(values, None)?;
        let v = Vehicle::load(&self.inputs.vehicle.0, &vt)
            .map_err(|e| FitError::Vehicle(e.to_string()))?;
        let course = Course::from_toml_str(&self.inputs.course.0, &ct)
            .map_err(|e| FitError::Course(e.to_string()))?;
        let surface = v
            .surface(v.default_surface)
            .map_err(|e| FitError::Vehicle(e.to_string()))?;
        let targets: Vec<f64> = self.paper.iter().map(|r| r.target_kph).collect();
        let model = QuasiModel::for_targets(&v, &surface, &course, &targets, self.threads)
            .map_err(|e| FitError::Quasi(e.to_string()))?;
        let table = quasi_table(&model, &course, &targets, Start::Standing)
            .map_err(|e| FitError::Quasi(e.to_string()))?;
        Ok(Evaluation {
            values: *values,
            rows: table.rows,
        })
    }
}

/// Relative errors of one Table 1 column.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Column {
    /// W/O-steer average speed.
    NoSteerSpeed,
    /// With-steer average speed.
    SteerSpeed,
    /// W/O-steer fuel economy.
    NoSteerFuel,
    /// With-steer fuel economy.
    SteerFuel,
}

/// Relative error (model / paper - 1) of `col` in every row.
pub fn column_errors(rows: &[QuasiRow], paper: &[PaperRow], col: Column) -> Vec<f64> {
    rows.iter()
        .zip(paper)
        .map(|(m, p)| {
            let (a, b) = match col {
                Column::NoSteerSpeed => (m.no_steer.avg_speed_kph, p.no_steer.avg_speed_kph),
                Column::SteerSpeed => (m.steer.avg_speed_kph, p.steer.avg_speed_kph),
                Column::NoSteerFuel => (m.no_steer.fuel_l_per_100km, p.no_steer.fuel_l_per_100km),
                Column::SteerFuel => (m.steer.fuel_l_per_100km, p.steer.fuel_l_per_100km),
            };
            a / b - 1.0
        })
        .collect()
}

fn sse(e: &[f64]) -> f64 {
    e.iter().map(|x| x * x).sum()
}

/// W/O-steer fuel errors at `x`, `None` where the course cannot be driven at these values.
fn fuel_errors(model: &mut Model<'_>, x: &[f64; N_PARAMS]) -> Result<Option<Vec<f64>>, FitError> {
    let paper = model.paper;
    match model.evaluate(x) {
        Ok(e) => Ok(Some(column_errors(&e.rows, paper, Column::NoSteerFuel))),
        Err(FitError::Quasi(_)) | Err(FitError::Course(_)) => Ok(None),
        Err(e) => Err(e),
    }
}

/// Minimises `f` over `[lo, hi]`: scan, then golden section around the best scan point.
fn minimise_1d(
    lo: f64,
    hi: f64,
    mut f: impl FnMut(f64) -> Result<f64, FitError>,
) -> Result<f64, FitError> {
    let h = (hi - lo) / (SCAN_POINTS - 1) as f64;
    let mut best = (lo, f64::INFINITY);
    for i in 0..SCAN_POINTS {
        let x = lo + h * i as f64;
        let y = f(x)?;
        if y < best.1 {
            best = (x, y);
        }
    }
    let (mut a, mut b) = ((best.0 - h).max(lo), (best.0 + h).min(hi));
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - phi * (b - a);
    let mut d = a + phi * (b - a);
    let (mut fc, mut fd) = (f(c)?, f(d)?);
    for _ in 0..GOLDEN_STEPS {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - phi * (b - a);
            fc = f(c)?;
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + phi * (b - a);
            fd = f(d)?;
        }
    }
    let (x, y) = if fc < fd { (c, fc) } else { (d, fd) };
    Ok(if y <= best.1 { x } else { best.0 })
}

/// Solves the normal equations `J^T J dx = -J^T r` (columns of `j` are the parameters).
fn gauss_newton_step(
    j: &nalgebra::DMatrix<f64>,
    r: &nalgebra::DVector<f64>,
) -> Option<nalgebra::DVector<f64>> {
    let jt = j.transpose();
    (&jt * j).lu().solve(&(-(&jt * r)))
}

/// The fitted values and the final evaluation.
#[derive(Debug, Clone, Serialize)]
pub struct FitResult {
    /// Values the fit started from.
    pub initial: [f64; N_PARAMS],
    /// Fitted values.
    pub fitted: [f64; N_PARAMS],
    /// Evaluation at the fitted values.
    pub evaluation: Evaluation,
    /// Model evaluations run.
    pub evaluations: usize,
}

/// Runs the block fit from `initial` (in [`PARAMS`] order: the estimate set's values).
pub fn fit(model: &mut Model<'_>, initial: [f64; N_PARAMS]) -> Result<FitResult, FitError> {
    let paper = model.paper;
    let mut x = initial;
    let clamp = |p: &Param, v: f64| v.clamp(p.bounds[0], p.bounds[1]);
    for (i, p) in PARAMS.iter().enumerate() {
        x[i] = clamp(p, if x[i].is_finite() { x[i] } else { p.bounds[0] });
    }
    for _ in 0..ROUNDS {
        for (i, p, col) in [
            (0, GRADE_SCALE, Column::NoSteerSpeed),
            (1, RADIUS_SCALE, Column::SteerSpeed),
        ] {
            x[i] = minimise_1d(p.bounds[0], p.bounds[1], |s| {
                let mut y = x;
                y[i] = s;
                match model.evaluate(&y) {
                    Ok(e) => Ok(sse(&column_errors(&e.rows, paper, col))),
                    // a course that does not close or that the model cannot drive at these
                    // values is no fit at all
                    Err(FitError::Quasi(_)) | Err(FitError::Course(_)) => Ok(f64::INFINITY),
                    Err(e) => Err(e),
                }
            })?;
        }
        let nf = N_PARAMS - FUEL_BLOCK;
        for _ in 0..GN_STEPS {
            let Some(r) = fuel_errors(model, &x)? else {
                break;
            };
            let mut jac = nalgebra::DMatrix::zeros(r.len(), nf);
            for k in 0..nf {
                let p = &PARAMS[FUEL_BLOCK + k];
                let mut h = FD_REL * (p.bounds[1] - p.bounds[0]);
                if x[FUEL_BLOCK + k] + h > p.bounds[1] {
                    h = -h; // probe inside the bounds
                }
                let mut y = x;
                y[FUEL_BLOCK + k] += h;
                let Some(rp) = fuel_errors(model, &y)? else {
                    continue;
                };
                for (i, (a, b)) in rp.iter().zip(&r).enumerate() {
                    jac[(i, k)] = (a - b) / h;
                }
            }
            let rv = nalgebra::DVector::from_vec(r.clone());
            let Some(mut dx) = gauss_newton_step(&jac, &rv) else {
                break;
            };
            // Active set: a parameter the step pushes past a bound is held there and the step
            // re-solved for the others (a clamped Gauss-Newton step is not a least-squares step).
            let held: Vec<usize> = (0..nf)
                .filter(|&k| {
                    let p = &PARAMS[FUEL_BLOCK + k];
                    let y = x[FUEL_BLOCK + k] + dx[k];
                    y < p.bounds[0] || y > p.bounds[1]
                })
                .collect();
            if !held.is_empty() && held.len() < nf {
                let free: Vec<usize> = (0..nf).filter(|k| !held.contains(k)).collect();
                let mut r_held = rv.clone();
                for &k in &held {
                    let p = &PARAMS[FUEL_BLOCK + k];
                    let to = clamp(p, x[FUEL_BLOCK + k] + dx[k]) - x[FUEL_BLOCK + k];
                    r_held += jac.column(k) * to;
                    dx[k] = to;
                }
                let jf = jac.select_columns(free.iter());
                if let Some(df) = gauss_newton_step(&jf, &r_held) {
                    for (i, &k) in free.iter().enumerate() {
                        dx[k] = df[i];
                    }
                }
            }
            // halve the step until it is drivable and no worse (a damped Gauss-Newton)
            let mut scale = 1.0;
            for _ in 0..LINE_SEARCH_HALVINGS {
                let mut y = x;
                for k in 0..nf {
                    let p = &PARAMS[FUEL_BLOCK + k];
                    y[FUEL_BLOCK + k] = clamp(p, x[FUEL_BLOCK + k] + scale * dx[k]);
                }
                if let Some(ry) = fuel_errors(model, &y)? {
                    if sse(&ry) <= sse(&r) {
                        x = y;
                        break;
                    }
                }
                scale *= 0.5;
            }
        }
    }
    let evaluation = model.evaluate(&x)?;
    Ok(FitResult {
        initial,
        fitted: x,
        evaluation,
        evaluations: model.evaluations,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimise_1d_finds_a_parabola_minimum() {
        let x = minimise_1d(0.0, 10.0, |x| Ok((x - 3.7) * (x - 3.7))).unwrap();
        assert!((x - 3.7).abs() < 1e-2, "{x}");
    }

    #[test]
    fn gauss_newton_solves_a_linear_problem_in_one_step() {
        // r = J x - y with x* = (2, -1)
        let j = nalgebra::DMatrix::from_row_slice(3, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0]);
        let x_star = nalgebra::DVector::from_vec(vec![2.0, -1.0]);
        let r = -(&j * &x_star);
        let dx = gauss_newton_step(&j, &r).unwrap();
        assert!(
            (dx[0] - 2.0).abs() < 1e-12 && (dx[1] + 1.0).abs() < 1e-12,
            "{dx:?}"
        );
    }
}
