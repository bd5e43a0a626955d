//! One ensemble sample: the band numbers at the sample's design point written into the vehicle
//! and course files, the files loaded as any command loads them, and the quasi-dynamic method
//! run at every target (standing start, as `tracksim quasi`).

use serde::{Deserialize, Serialize};

use super::design;
use crate::bands::apply::{apply, Assignment};
use crate::bands::list::{FileText, Group, Listed};
use crate::course::generate::{generate, Descriptor};
use crate::course::{Course, Direction};
use crate::quasi::{quasi_table, QuasiModel, Start};
use crate::vehicle::model::Vehicle;

/// The ensemble's inputs: the files, the bands that vary, the targets.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The vehicle file.
    pub vehicle: FileText,
    /// The course file (segment TOML).
    pub course: FileText,
    /// Direction to drive the course in (`None`: the file's own).
    pub direction: Option<Direction>,
    /// The varied bands, in design-coordinate order.
    pub parameters: Vec<Listed>,
    /// Target speeds, km/h.
    pub targets_kph: Vec<f64>,
    /// The design's seed.
    pub seed: u32,
    /// When set, each sample's course is generated from this descriptor (seed: the design's
    /// seed, stream: the sample index, so a sample's course is the same in any shard) instead of
    /// being read from `course`, which then holds the descriptor file.
    pub descriptor: Option<Descriptor>,
}

/// One target's quasi-dynamic results in one sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TargetResult {
    /// W/O-steer average speed, km/h.
    pub no_steer_speed_kph: f64,
    /// W/O-steer fuel, L/100 km.
    pub no_steer_fuel_l_per_100km: f64,
    /// With-steer average speed, km/h.
    pub steer_speed_kph: f64,
    /// With-steer fuel, L/100 km.
    pub steer_fuel_l_per_100km: f64,
    /// Steering delta, %.
    pub steer_delta_pct: f64,
}

/// One sample: its band numbers and its results (or why it could not be run).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SampleResult {
    /// Sample index in the design.
    pub index: usize,
    /// The band numbers, in [`Setup::parameters`] order.
    pub values: Vec<f64>,
    /// Per target, in [`Setup::targets_kph`] order; empty when the sample failed.
    pub targets: Vec<TargetResult>,
    /// Why the sample could not be run (a course that does not close, a lap the model cannot
    /// drive), else `None`.
    pub error: Option<String>,
    /// Wall time of this sample, s (not part of the results: it varies run to run).
    #[serde(skip)]
    pub wall_s: f64,
}

/// The band numbers of sample `index`.
pub fn values(setup: &Setup, index: usize) -> Vec<f64> {
    let u = design::point(setup.seed, index, setup.parameters.len());
    setup
        .parameters
        .iter()
        .zip(u)
        .map(|(p, u)| p.parameter.quantile(u))
        .collect()
}

/// The file texts with `values` written in (bands removed).
pub fn texts(setup: &Setup, values: &[f64]) -> Result<(String, String), String> {
    let of = |g: Group| -> Vec<Assignment> {
        setup
            .parameters
            .iter()
            .zip(values)
            .filter(|(p, _)| p.group == g)
            .map(|(p, &x)| Assignment {
                key: p.parameter.key.clone(),
                applies: p.parameter.applies,
                x,
            })
            .collect()
    };
    let v = apply(
        &setup.vehicle.name,
        &setup.vehicle.text,
        &of(Group::Vehicle),
    )
    .map_err(|e| e.to_string())?;
    let c = match &setup.descriptor {
        // The course is generated per sample (see [`sample`]).
        Some(_) => String::new(),
        None => apply(&setup.course.name, &setup.course.text, &of(Group::Course))
            .map_err(|e| e.to_string())?,
    };
    Ok((v, c))
}

/// Runs the quasi-dynamic method on the files `texts` at every target on one thread.
pub fn run_quasi(setup: &Setup, vehicle: &str, course: &str) -> Result<Vec<TargetResult>, String> {
    let v = Vehicle::load(&setup.vehicle.name, vehicle).map_err(|e| e.to_string())?;
    let mut c = Course::from_toml_str(&setup.course.name, course).map_err(|e| e.to_string())?;
    if let Some(d) = setup.direction {
        let have = c.direction();
        if have != Direction::Neither && have != d {
            c = c.reversed();
        }
    }
    let surface = v.surface(v.default_surface).map_err(|e| e.to_string())?;
    let model = QuasiModel::for_targets(&v, &surface, &c, &setup.targets_kph, 1)
        .map_err(|e| e.to_string())?;
    let table =
        quasi_table(&model, &c, &setup.targets_kph, Start::Standing).map_err(|e| e.to_string())?;
    Ok(table
        .rows
        .iter()
        .map(|r| TargetResult {
            no_steer_speed_kph: r.no_steer.avg_speed_kph,
            no_steer_fuel_l_per_100km: r.no_steer.fuel_l_per_100km,
            steer_speed_kph: r.steer.avg_speed_kph,
            steer_fuel_l_per_100km: r.steer.fuel_l_per_100km,
            steer_delta_pct: r.steer_delta_pct,
        })
        .collect())
}

/// Sample `index`, run.
pub fn sample(setup: &Setup, index: usize) -> SampleResult {
    let t = std::time::Instant::now();
    let values = values(setup, index);
    let outcome = texts(setup, &values).and_then(|(v, c)| {
        let c = match &setup.descriptor {
            Some(d) => {
                generate(d, u64::from(setup.seed), index as u64)
                    .map_err(|e| e.to_string())?
                    .text
            }
            None => c,
        };
        run_quasi(setup, &v, &c)
    });
    let (targets, error) = match outcome {
        Ok(t) => (t, None),
        Err(e) => (Vec::new(), Some(e)),
    };
    SampleResult {
        index,
        values,
        targets,
        error,
        wall_s: t.elapsed().as_secs_f64(),
    }
}
