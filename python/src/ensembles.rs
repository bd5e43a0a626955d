//! The bands listing and ensembles: a whole run, one shard of it (its samples file's text) and
//! the merge of shards. Each runs with the GIL released and returns JSON text, as the command's
//! `--json` prints it (a shard: the samples file `--out` writes).

use pyo3::prelude::*;
use tracksim::ensemble::samples_file::Shard;
use tracksim::jobs;
use tracksim::jobs::ensemble::{EnsembleOptions, Method};

use crate::errors::{input, to_py};
use crate::inputs::{parse_direction, Vehicle};

fn json<T: serde::Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| to_py(e.into()))
}

/// Every parameter band of the vehicle, course (a built-in name or a segment-TOML file) and
/// driver file (`None`: the embedded path follower); the `tracksim bands --json` report.
#[pyfunction]
#[pyo3(signature = (vehicle, course="munson", driver=None))]
pub fn bands(
    py: Python<'_>,
    vehicle: &Vehicle,
    course: &str,
    driver: Option<std::path::PathBuf>,
) -> PyResult<String> {
    let source = vehicle.source.clone();
    let report = py
        .detach(|| jobs::bands::run(&source, course, driver.as_deref()))
        .map_err(to_py)?;
    json(&report)
}

/// An ensemble of `samples` samples with design seed `seed` at `speeds_kph` (km/h). With no
/// `shard`, the `tracksim ensemble --json` report; with `shard` = (I, N), the samples file of
/// shard I of N (what `--shard I/N --out FILE` writes).
#[pyfunction]
#[pyo3(signature = (vehicle, samples, seed, speeds_kph, method="quasi", course="munson", direction=None, vary=jobs::ensemble::GROUPS.iter().map(|g| g.to_string()).collect(), shard=None, threads=None, driver=None, course_descriptor=None, condition_speeds=None))]
#[allow(clippy::too_many_arguments)]
pub fn ensemble(
    py: Python<'_>,
    vehicle: &Vehicle,
    samples: usize,
    seed: u32,
    speeds_kph: Vec<f64>,
    method: &str,
    course: &str,
    direction: Option<&str>,
    vary: Vec<String>,
    shard: Option<(usize, usize)>,
    threads: Option<usize>,
    driver: Option<std::path::PathBuf>,
    course_descriptor: Option<std::path::PathBuf>,
    condition_speeds: Option<f64>,
) -> PyResult<String> {
    jobs::inputs::check_speeds(&speeds_kph).map_err(input)?;
    let method = Method::parse(method).map_err(input)?;
    let whole = shard.is_none();
    let shard = match shard {
        None => Shard::WHOLE,
        Some((i, n)) => Shard::parse(&format!("{i}/{n}")).map_err(input)?,
    };
    if threads == Some(0) {
        return Err(input("threads must be at least 1"));
    }
    let opts = EnsembleOptions {
        samples,
        seed,
        method,
        course: course.to_string(),
        direction: parse_direction(direction)?,
        course_descriptor,
        vary,
        targets_kph: speeds_kph,
        shard,
        threads,
        progress: false,
        driver,
    };
    let source = vehicle.source.clone();
    let text = py
        .detach(|| -> anyhow::Result<String> {
            let run = jobs::ensemble::run(&source, &opts)?;
            if whole {
                Ok(serde_json::to_string(&report(
                    run.file,
                    Some(run.timing),
                    condition_speeds,
                )?)?)
            } else {
                jobs::ensemble::samples_text(&run.file)
            }
        })
        .map_err(to_py)?;
    Ok(text)
}

/// The report of `file`, conditioned on Table 1's speed columns within `condition_speeds` %
/// when given (as `--condition-speeds`).
fn report(
    file: tracksim::ensemble::samples_file::SamplesFile,
    timing: Option<jobs::ensemble::Timing>,
    condition_speeds: Option<f64>,
) -> anyhow::Result<jobs::ensemble::EnsembleReport> {
    Ok(match condition_speeds {
        None => jobs::ensemble::report(file, timing),
        Some(tol) => jobs::ensemble::report_conditioned(file, timing, tol)?,
    })
}

/// Merges shards given as (name used in errors, samples file text) into the whole run's
/// `tracksim ensemble merge --json` report.
#[pyfunction]
#[pyo3(signature = (shards, condition_speeds=None))]
pub fn ensemble_merge(
    py: Python<'_>,
    shards: Vec<(String, String)>,
    condition_speeds: Option<f64>,
) -> PyResult<String> {
    let text = py
        .detach(|| -> anyhow::Result<String> {
            let merged = jobs::ensemble::merge_texts(&shards)?;
            Ok(serde_json::to_string(&report(
                merged,
                None,
                condition_speeds,
            )?)?)
        })
        .map_err(to_py)?;
    Ok(text)
}
