//! `tracksim ensemble`: Table 1 as bands. The quasi-dynamic method, the dynamic laps with the
//! PID driver, or both, over a scrambled Sobol sample of the vehicle and course bands, with
//! P5-P50-P95 per target, the paper's percentiles and first-order sensitivity indices; shards of
//! a run written as samples files and merged.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use serde::Serialize;

use super::bands::input_files;
use crate::bands::list::{FileText, Group, Listed};
use crate::cli::VehicleSource;
use crate::course::Direction;
use crate::ensemble::attribution::{attribute, Attribution, TARGETS_KPH};
use crate::ensemble::condition::{condition, Conditioning};
use crate::ensemble::design;
use crate::ensemble::evaluate::{sample, SampleResult, Setup};
use crate::ensemble::samples_file::{self, digest, Header, SamplesFile, Shard, FORMAT};
use crate::ensemble::sensitivity::SENSITIVITY_METHOD;
use crate::ensemble::summary::{delta_noise_floor, ranking, summarise, BandRow, SensitivityEntry};
use crate::sim::files::driver_file::DriverFile;

pub use crate::ensemble::method::Method;

/// The groups of bands `vary` can name.
pub const GROUPS: [&str; 3] = ["vehicle", "course", "curvature"];

/// What an ensemble run computes.
#[derive(Debug, Clone)]
pub struct EnsembleOptions {
    /// Number of samples N of the whole run.
    pub samples: usize,
    /// Seed of the scrambled Sobol design.
    pub seed: u32,
    /// Which model to run.
    pub method: Method,
    /// The course: a built-in name or a segment-TOML file.
    pub course: String,
    /// Direction round the loop (`None`: the course file's own).
    pub direction: Option<Direction>,
    /// A course descriptor: each sample drives a course generated from it (seed: `seed`,
    /// stream: the sample index) instead of `course`.
    pub course_descriptor: Option<std::path::PathBuf>,
    /// Groups of bands that vary (of [`GROUPS`]).
    pub vary: Vec<String>,
    /// Target speeds, km/h.
    pub targets_kph: Vec<f64>,
    /// Which part of the run to compute ([`Shard::WHOLE`]: all of it).
    pub shard: Shard,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// Show a progress bar of the samples on the terminal.
    pub progress: bool,
    /// The dynamic laps' driver file (`None`: the embedded `drivers/pid-follower.toml`).
    pub driver: Option<PathBuf>,
}

impl EnsembleOptions {
    /// `samples` samples of `seed` on the Munson course, the vehicle and course bands varied, at
    /// `targets_kph` (km/h), the whole run, all cores, no progress bar.
    pub fn new(samples: usize, seed: u32, targets_kph: Vec<f64>) -> Self {
        Self {
            samples,
            seed,
            method: Method::Quasi,
            course: "munson".into(),
            direction: None,
            course_descriptor: None,
            vary: GROUPS.iter().map(|g| g.to_string()).collect(),
            targets_kph,
            shard: Shard::WHOLE,
            threads: None,
            progress: false,
            driver: None,
        }
    }

    /// Checks the varied groups and the sample count; returns the varied groups without
    /// repeats.
    pub fn check(&self) -> anyhow::Result<Vec<String>> {
        let vary = check_vary(&self.vary)?;
        if self.samples == 0 {
            anyhow::bail!("--samples must be at least 1");
        }
        Ok(vary)
    }
}

/// Wall time and throughput of a run.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Timing {
    /// Wall time of the whole command, s.
    pub wall_s: f64,
    /// Samples per second of wall time.
    pub samples_per_s: f64,
    /// Summed per-sample wall time over (threads × wall time of the parallel part): how busy
    /// the workers were kept. A machine shared with other work slows each sample and leaves
    /// this high; `cpu_utilisation` shows that case.
    pub parallel_efficiency: f64,
    /// CPU time of the process (user + system), s (`null` where the system does not say).
    pub cpu_s: Option<f64>,
    /// `cpu_s` over (threads × wall time): below `parallel_efficiency` when other processes
    /// took the cores.
    pub cpu_utilisation: Option<f64>,
    /// Worker threads.
    pub threads: usize,
}

/// A sample that could not be run.
#[derive(Debug, Clone, Serialize)]
pub struct Failure {
    /// Sample index.
    pub index: usize,
    /// The model that could not be run on it: `quasi` or `dynamic`.
    pub method: &'static str,
    /// Why.
    pub error: String,
}

/// What `tracksim ensemble --json` prints.
#[derive(Debug, Serialize)]
pub struct EnsembleReport {
    /// The run's header (version, method, seed, samples, vary, targets, input digest).
    #[serde(flatten)]
    pub header: Header,
    /// Samples that ran without error (in every model the method runs).
    pub succeeded: usize,
    /// Per model the method runs (quasi first): the samples it ran and its noise floor.
    pub methods: Vec<MethodSummary>,
    /// The varied bands, as `tracksim bands` lists them.
    pub parameters: Vec<Listed>,
    /// Per model (quasi first) and target: P5-P50-P95 and the paper's percentiles; `method`
    /// names the model.
    pub rows: Vec<BandRow>,
    /// How `sensitivity` is computed.
    pub sensitivity_method: &'static str,
    /// First-order index of each band on the steering delta and the with-steer fuel, per model
    /// and target.
    pub sensitivity: Vec<SensitivityEntry>,
    /// The estimator's noise floor: the mean index, on the steering delta over the targets, of a
    /// design coordinate no band uses (`null` with too few samples), of the first model
    /// (quasi, unless only the dynamic one runs; each model's is in `methods`).
    pub sensitivity_noise_floor: Option<f64>,
    /// Samples that could not be run.
    pub failures: Vec<Failure>,
    /// Per suspect, the value that meets the paper's mean steering delta at 15-35 km/h
    /// (`null` unless asked for, [`attribution`]).
    pub attribution: Option<Vec<Attribution>>,
    /// The condition on Table 1's speed columns the rows and indices are taken under (`null`
    /// when every sample counts, the default).
    pub conditioning: Option<Conditioning>,
    /// Wall time (`null` for a merge).
    pub timing: Option<Timing>,
}

/// One model's part of a report.
#[derive(Debug, Clone, Serialize)]
pub struct MethodSummary {
    /// `quasi` or `dynamic`.
    pub method: &'static str,
    /// Samples this model ran without error.
    pub succeeded: usize,
    /// The noise floor of its sensitivity indices on the steering delta.
    pub sensitivity_noise_floor: Option<f64>,
}

/// A run or a shard of one: the samples file it writes and its timing.
#[derive(Debug, Clone)]
pub struct EnsembleRun {
    /// The samples (the shard's, or all of them).
    pub file: SamplesFile,
    /// Wall time and throughput.
    pub timing: Timing,
    /// The course's name.
    pub course_name: String,
}

fn check_vary(vary: &[String]) -> anyhow::Result<Vec<String>> {
    let mut out = Vec::new();
    for v in vary {
        let v = v.trim();
        if !GROUPS.contains(&v) {
            anyhow::bail!(
                "--vary: `{v}` is not a group; groups are {}",
                GROUPS.join(", ")
            );
        }
        if !out.iter().any(|o: &String| o == v) {
            out.push(v.to_string());
        }
    }
    if out.is_empty() {
        anyhow::bail!("--vary: give at least one group");
    }
    Ok(out)
}

/// Runs the samples of `opts.shard` of the ensemble `opts` describes on `vehicle`.
pub fn run(vehicle: &VehicleSource, opts: &EnsembleOptions) -> anyhow::Result<EnsembleRun> {
    let wall = std::time::Instant::now();
    let vary = opts.check()?;
    crate::jobs::inputs::check_speeds(&opts.targets_kph)
        .map_err(|e| anyhow::anyhow!("--speeds: {e}"))?;
    let mut files = input_files(vehicle, &opts.course, opts.driver.as_deref())?;
    let mut descriptor = None;
    if let Some(p) = &opts.course_descriptor {
        let name = p.display().to_string();
        let text = std::fs::read_to_string(p)
            .map_err(|e| anyhow::anyhow!("{name}: cannot read the course descriptor: {e}"))?;
        descriptor = Some(crate::course::generate::Descriptor::parse(&name, &text)?);
        // The courses come from the descriptor: no course file, so no course-file bands.
        files.retain(|f| f.group != Group::Course);
        files.push(FileText {
            group: Group::Course,
            name,
            text,
        });
    }
    let course = files
        .iter()
        .find(|f| f.group == Group::Course)
        .cloned()
        .ok_or_else(|| {
            anyhow::anyhow!(
                "--course {}: an ensemble needs a segment-TOML course (a CSV or GPX track has no bands)",
                opts.course
            )
        })?;
    let course_name = match &descriptor {
        Some(d) => format!("courses generated from {} ({})", d.file, d.name),
        None => course.name.clone(),
    };
    let band_files: Vec<FileText> = files
        .iter()
        .filter(|f| !(descriptor.is_some() && f.group == Group::Course))
        .cloned()
        .collect();
    let mut parameters: Vec<Listed> = crate::bands::list::list(&band_files)?
        .into_iter()
        .filter(|l| match l.group {
            Group::Vehicle => vary.iter().any(|v| v == "vehicle"),
            Group::Course => vary.iter().any(|v| v == "course"),
            Group::Driver | Group::Curvature => false,
        })
        .collect();
    // The curvature group: each sample's course GPS-sampled with the band's noise and refitted.
    if vary.iter().any(|v| v == "curvature") {
        parameters.push(crate::ensemble::curvature::band());
    }
    design::check(opts.samples, parameters.len())?;
    let driver_text = files
        .iter()
        .find(|f| f.group == Group::Driver)
        .cloned()
        .ok_or_else(|| anyhow::anyhow!("no driver file"))?;
    let driver = Arc::new(DriverFile::parse(&driver_text.name, &driver_text.text)?);
    let setup = Setup {
        vehicle: files[0].clone(),
        course: course.clone(),
        direction: opts.direction,
        parameters,
        targets_kph: opts.targets_kph.clone(),
        seed: opts.seed,
        descriptor,
        method: opts.method,
        driver,
    };
    let header = Header {
        format: FORMAT.to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        method: opts.method.name().to_string(),
        seed: opts.seed,
        samples: opts.samples,
        vary,
        targets_kph: setup.targets_kph.clone(),
        inputs_digest: {
            let dir = format!("{:?}", setup.direction);
            let mut parts = vec![
                setup.vehicle.text.as_str(),
                setup.course.text.as_str(),
                dir.as_str(),
            ];
            // The dynamic laps read the driver file too (a quasi run's digest is as before).
            if opts.method.runs(Method::Dynamic) {
                parts.push(&driver_text.text);
            }
            digest(&parts)
        },
    };
    let range = opts.shard.range(opts.samples);
    let threads = crate::parallel::threads_or_default(opts.threads).clamp(1, range.len().max(1));
    let bar = if opts.progress {
        indicatif::ProgressBar::new(range.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "ensemble samples {bar:30} {pos}/{len} [{elapsed} / {eta}]",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let tp = std::time::Instant::now();
    let results: Vec<SampleResult> = crate::parallel::map(range.len(), threads, |k| {
        let r = sample(&setup, range.start + k);
        bar.inc(1);
        r
    });
    let par_s = tp.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let busy: f64 = results.iter().map(|r| r.wall_s).sum();
    let file = SamplesFile {
        header,
        shard: opts.shard,
        parameters: setup.parameters,
        results,
    };
    let wall_s = wall.elapsed().as_secs_f64();
    let cpu_s = cpu_seconds();
    let timing = Timing {
        wall_s,
        samples_per_s: range.len() as f64 / wall_s,
        parallel_efficiency: if par_s > 0.0 {
            busy / (threads as f64 * par_s)
        } else {
            1.0
        },
        threads,
        cpu_s,
        cpu_utilisation: cpu_s.map(|c| c / (threads as f64 * wall_s)),
    };
    Ok(EnsembleRun {
        file,
        timing,
        course_name,
    })
}

/// The method a samples file's header names (quasi for a name no method has: a file is only
/// read after its header parsed, and merge checks the methods are equal).
fn method_of(file: &SamplesFile) -> Method {
    Method::parse(&file.header.method).unwrap_or(Method::Quasi)
}

/// The report of a whole run's (or merged shards') samples: the bands per model and target, the
/// sensitivity indices and the failures, with `timing` (`None` for a merge).
pub fn report(file: SamplesFile, timing: Option<Timing>) -> EnsembleReport {
    summarise_report(file, None, timing, None)
}

/// [`report`] over only the samples whose quasi-dynamic average speeds meet Table 1's speed
/// columns within `tolerance_pct` at every Table 1 target of the run
/// ([`crate::ensemble::condition`]); the report's `conditioning` says so and how many were
/// kept. The failures are every sample's, kept or not.
pub fn report_conditioned(
    file: SamplesFile,
    timing: Option<Timing>,
    tolerance_pct: f64,
) -> anyhow::Result<EnsembleReport> {
    if !method_of(&file).runs(Method::Quasi) {
        anyhow::bail!(
            "--condition-speeds keeps the samples whose quasi-dynamic speeds meet Table 1's: the \
             run needs --method quasi or both"
        );
    }
    let (kept, c) = condition(&file.results, &file.header.targets_kph, tolerance_pct)?;
    Ok(summarise_report(file, Some(&kept), timing, Some(c)))
}

/// The report over the samples `kept` (every sample of `file` when `None`); the failures are
/// every sample's.
fn summarise_report(
    file: SamplesFile,
    kept: Option<&[SampleResult]>,
    timing: Option<Timing>,
    conditioning: Option<Conditioning>,
) -> EnsembleReport {
    let kept = kept.unwrap_or(&file.results);
    let method = method_of(&file);
    let targets = &file.header.targets_kph;
    let mut rows = Vec::new();
    let mut sensitivity = Vec::new();
    let mut methods = Vec::new();
    let mut failures = Vec::new();
    for &model in method.models() {
        let (r, s) = if kept.is_empty() {
            (Vec::new(), Vec::new())
        } else {
            summarise(&file.parameters, targets, kept, model)
        };
        rows.extend(r);
        sensitivity.extend(s);
        methods.push(MethodSummary {
            method: model.name(),
            succeeded: kept
                .iter()
                .filter(|r| r.ok(model, targets.len()).is_some())
                .count(),
            sensitivity_noise_floor: delta_noise_floor(
                file.header.seed,
                file.parameters.len(),
                targets,
                kept,
                &[],
                model,
            ),
        });
        failures.extend(file.results.iter().filter_map(|r| {
            r.of(model).1.map(|e| Failure {
                index: r.index,
                method: model.name(),
                error: e.to_string(),
            })
        }));
    }
    failures.sort_by_key(|f| f.index);
    let succeeded = kept
        .iter()
        .filter(|r| {
            method
                .models()
                .iter()
                .all(|&m| r.ok(m, targets.len()).is_some())
        })
        .count();
    EnsembleReport {
        succeeded,
        sensitivity_noise_floor: methods.first().and_then(|m| m.sensitivity_noise_floor),
        methods,
        header: file.header,
        parameters: file.parameters,
        rows,
        sensitivity_method: SENSITIVITY_METHOD,
        sensitivity,
        failures,
        attribution: None,
        conditioning,
        timing,
    }
}

/// The attribution of the paper's mean steering delta at 15-35 km/h to single suspects
/// ([`crate::ensemble::attribution`]) on the files of `opts`, with the extra suspects taken from
/// the sensitivity of the whole run's samples `file`.
pub fn attribution(
    vehicle: &VehicleSource,
    opts: &EnsembleOptions,
    file: &SamplesFile,
) -> anyhow::Result<Vec<Attribution>> {
    if !method_of(file).runs(Method::Quasi) {
        anyhow::bail!(
            "--attribution finds values for the quasi-dynamic method's steering delta: use \
             --method quasi or both"
        );
    }
    if opts.course_descriptor.is_some() {
        anyhow::bail!(
            "--attribution needs a course file (--course), not --course-descriptor: it varies \
             one value of the files at a time"
        );
    }
    let files = input_files(vehicle, &opts.course, opts.driver.as_deref())?;
    let course = files
        .iter()
        .find(|f| f.group == Group::Course)
        .cloned()
        .ok_or_else(|| {
            anyhow::anyhow!(
                "--course {}: attribution needs a segment-TOML course",
                opts.course
            )
        })?;
    let mut all = crate::bands::list::list(&files)?;
    // The GPS-curvature noise is a suspect whether or not the run varied it.
    all.push(crate::ensemble::curvature::band());
    let setup = Setup {
        vehicle: files[0].clone(),
        course,
        direction: opts.direction,
        parameters: file.parameters.clone(),
        targets_kph: opts.targets_kph.clone(),
        seed: opts.seed,
        descriptor: None,
        method: Method::Quasi,
        driver: Arc::new(DriverFile::embedded().clone()),
    };
    let (_, sens) = summarise(
        &file.parameters,
        &file.header.targets_kph,
        &file.results,
        Method::Quasi,
    );
    let rank = ranking(&sens, "steer_delta_pct", &TARGETS_KPH);
    let floor = delta_noise_floor(
        file.header.seed,
        file.parameters.len(),
        &file.header.targets_kph,
        &file.results,
        &TARGETS_KPH,
        Method::Quasi,
    )
    .unwrap_or(0.0);
    let threads = crate::parallel::threads_or_default(opts.threads);
    Ok(attribute(&setup, &all, &rank, floor, threads))
}

/// A samples file's text (JSON), as `--out` writes it.
pub fn samples_text(file: &SamplesFile) -> anyhow::Result<String> {
    Ok(serde_json::to_string(file)?)
}

/// Writes a samples file to `path` whole (under a partial name, renamed when complete),
/// creating its folder.
pub fn write_samples(path: &Path, file: &SamplesFile) -> anyhow::Result<()> {
    let text = samples_text(file)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("{}: cannot create folder: {e}", dir.display()))?;
    }
    crate::files::write_replacing(path, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
}

/// Reads the shards' samples files at `paths` and merges them into the whole run's.
pub fn merge_files(paths: &[impl AsRef<Path>]) -> anyhow::Result<SamplesFile> {
    let mut files = Vec::with_capacity(paths.len());
    for p in paths {
        let p = p.as_ref();
        files.push((p.display().to_string(), samples_file::read(p)?));
    }
    Ok(samples_file::merge(files)?)
}

/// Merges shards given as (name for errors, samples file text) into the whole run's.
pub fn merge_texts(texts: &[(String, String)]) -> anyhow::Result<SamplesFile> {
    let mut files = Vec::with_capacity(texts.len());
    for (name, text) in texts {
        files.push((name.clone(), samples_file::parse(name, text)?));
    }
    Ok(samples_file::merge(files)?)
}

/// User plus system CPU time of this process so far, s.
#[cfg(unix)]
fn cpu_seconds() -> Option<f64> {
    // SAFETY: getrusage writes one rusage struct into the zeroed value we own.
    let mut r: libc::rusage = unsafe { std::mem::zeroed() };
    let ok = unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut r) } == 0;
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    ok.then(|| tv(r.ru_utime) + tv(r.ru_stime))
}

/// No CPU time where there is no getrusage.
#[cfg(not(unix))]
fn cpu_seconds() -> Option<f64> {
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_options_and_shard_texts_are_named() {
        let mut o = EnsembleOptions::new(4, 1, vec![30.0]);
        o.vary = vec!["tyres".into()];
        assert!(o.check().unwrap_err().to_string().contains("`tyres`"));
        o.vary = vec!["vehicle".into()];
        o.method = Method::Dynamic;
        assert_eq!(o.check().unwrap(), vec!["vehicle".to_string()]);
        let e = merge_texts(&[("shard-a".into(), "{}".into())]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("shard-a: not an ensemble samples file"),
            "{e}"
        );
        assert!(merge_texts(&[])
            .unwrap_err()
            .to_string()
            .contains("at least one"));
    }
}
