//! `tracksim ensemble`: Table 1 as bands. The quasi-dynamic method over a scrambled Sobol
//! sample of the vehicle and course bands, with P5-P50-P95 per target, the paper's percentiles
//! and first-order sensitivity indices; `ensemble merge` joins shards.

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand, ValueEnum};
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};
use serde::Serialize;

use super::bands::input_files;
use super::course_arg::{parse_speeds, CourseArgs, DirectionChoice, Speeds, TABLE1_SPEEDS};
use super::{print_json, VehicleSource};
use crate::bands::list::{Group, Listed};
use crate::course::Direction;
use crate::ensemble::evaluate::{sample, SampleResult, Setup};
use crate::ensemble::samples_file::{self, digest, Header, SamplesFile, Shard, FORMAT};
use crate::ensemble::sensitivity::SENSITIVITY_METHOD;
use crate::ensemble::summary::{ranking, summarise, BandRow, SensitivityEntry};
use crate::ensemble::{design, stats::Band3};

/// Which model the ensemble runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodChoice {
    /// The source paper's quasi-dynamic method (both laps per target).
    Quasi,
    /// The fully dynamic model with the PID driver.
    Dynamic,
    /// Both.
    Both,
}

impl MethodChoice {
    fn name(self) -> &'static str {
        match self {
            Self::Quasi => "quasi",
            Self::Dynamic => "dynamic",
            Self::Both => "both",
        }
    }
}

/// Options of `tracksim ensemble`.
#[derive(Debug, Clone, Args)]
#[command(args_conflicts_with_subcommands = true)]
pub struct EnsembleArgs {
    /// `merge`: join shard files.
    #[command(subcommand)]
    pub action: Option<EnsembleAction>,
    /// A run.
    #[command(flatten)]
    pub run: RunArgs,
}

/// What `tracksim ensemble` can do besides a run.
#[derive(Debug, Clone, Subcommand)]
pub enum EnsembleAction {
    /// Merges the samples files of shards (`--shard I/N --out FILE`) into the one run's result:
    /// the same numbers as one run with the same seed and N.
    Merge(MergeArgs),
}

/// Options of `tracksim ensemble merge`.
#[derive(Debug, Clone, Args)]
pub struct MergeArgs {
    /// The shards' samples files.
    #[arg(required = true, value_name = "FILE")]
    pub files: Vec<PathBuf>,
    /// Write the merged samples file here.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write the fan and tornado charts (PNG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Options of an ensemble run.
#[derive(Debug, Clone, Args)]
pub struct RunArgs {
    /// Number of samples N of the whole run (a power of two stratifies every band exactly).
    #[arg(long, default_value_t = 256, value_name = "N")]
    pub samples: usize,
    /// Seed of the scrambled Sobol design: the same seed and N give the same numbers.
    #[arg(long, default_value_t = 1, value_name = "S")]
    pub seed: u32,
    /// Which model to run.
    #[arg(long, value_enum, default_value_t = MethodChoice::Quasi)]
    pub method: MethodChoice,
    /// The course (segment TOML: a built-in name or a .toml file).
    #[command(flatten)]
    pub course: CourseArgs,
    /// Which groups of bands vary, comma-separated: vehicle, course, curvature.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "vehicle,course",
        value_name = "GROUP,..."
    )]
    pub vary: Vec<String>,
    /// Target speeds, km/h, comma-separated.
    #[arg(long, default_value = TABLE1_SPEEDS, value_parser = parse_speeds, value_name = "KPH,...")]
    pub speeds: Speeds,
    /// Run only shard I of N (samples split in N contiguous parts); needs --out.
    #[arg(long, value_parser = Shard::parse, value_name = "I/N")]
    pub shard: Option<Shard>,
    /// Write the samples file (every sample's band numbers and results) here.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
    /// Write the fan chart (fuel against target speed, P5-P95, P50, the paper's points) and the
    /// tornado chart of the sensitivity (PNG) into this folder.
    #[arg(long, value_name = "DIR")]
    pub plots: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub threads: Option<usize>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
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
    /// Why.
    pub error: String,
}

/// What `tracksim ensemble --json` prints.
#[derive(Debug, Serialize)]
pub struct EnsembleReport {
    /// The run's header (version, method, seed, samples, vary, targets, input digest).
    #[serde(flatten)]
    pub header: Header,
    /// Samples that ran without error.
    pub succeeded: usize,
    /// The varied bands, as `tracksim bands` lists them.
    pub parameters: Vec<Listed>,
    /// Per target: P5-P50-P95 and the paper's percentiles.
    pub rows: Vec<BandRow>,
    /// How `sensitivity` is computed.
    pub sensitivity_method: &'static str,
    /// First-order index of each band on the steering delta and the with-steer fuel, per target.
    pub sensitivity: Vec<SensitivityEntry>,
    /// Samples that could not be run.
    pub failures: Vec<Failure>,
    /// Wall time (`null` for a merge).
    pub timing: Option<Timing>,
}

const GROUPS: [&str; 3] = ["vehicle", "course", "curvature"];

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
        if v == "curvature" {
            anyhow::bail!(
                "--vary curvature: the GPS-sampled curvature source is not available in this \
                 version; vary vehicle and course"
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

fn direction(d: Option<DirectionChoice>) -> Option<Direction> {
    d.map(|d| match d {
        DirectionChoice::Cw => Direction::Cw,
        DirectionChoice::Ccw => Direction::Ccw,
    })
}

fn write_file(path: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("{}: cannot create folder: {e}", dir.display()))?;
    }
    crate::files::write_replacing(path, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &EnsembleArgs) -> anyhow::Result<()> {
    match &args.action {
        Some(EnsembleAction::Merge(m)) => merge(m),
        None => run_ensemble(vehicle, &args.run),
    }
}

fn run_ensemble(vehicle: &VehicleSource, a: &RunArgs) -> anyhow::Result<()> {
    let wall = std::time::Instant::now();
    if a.method != MethodChoice::Quasi {
        anyhow::bail!(
            "--method {}: only the quasi-dynamic method runs as an ensemble in this version",
            a.method.name()
        );
    }
    let vary = check_vary(&a.vary)?;
    if a.samples == 0 {
        anyhow::bail!("--samples must be at least 1");
    }
    let shard = a.shard.unwrap_or(Shard::WHOLE);
    if shard != Shard::WHOLE && a.out.is_none() {
        anyhow::bail!("--shard {}/{} needs --out FILE", shard.index, shard.count);
    }
    if let Some(dir) = &a.plots {
        crate::plot::plot_dir(dir)?;
    }
    let files = input_files(vehicle, &a.course, None)?;
    let course = files
        .iter()
        .find(|f| f.group == Group::Course)
        .cloned()
        .ok_or_else(|| {
            anyhow::anyhow!(
                "--course {}: an ensemble needs a segment-TOML course (a CSV or GPX track has no bands)",
                a.course.course
            )
        })?;
    let parameters: Vec<Listed> = crate::bands::list::list(&files)?
        .into_iter()
        .filter(|l| match l.group {
            Group::Vehicle => vary.iter().any(|v| v == "vehicle"),
            Group::Course => vary.iter().any(|v| v == "course"),
            Group::Driver => false,
        })
        .collect();
    design::check(a.samples, parameters.len())?;
    let setup = Setup {
        vehicle: files[0].clone(),
        course: course.clone(),
        direction: direction(a.course.direction),
        parameters,
        targets_kph: a.speeds.0.clone(),
        seed: a.seed,
    };
    let header = Header {
        format: FORMAT.to_string(),
        version: env!("CARGO_PKG_VERSION").to_string(),
        method: a.method.name().to_string(),
        seed: a.seed,
        samples: a.samples,
        vary,
        targets_kph: setup.targets_kph.clone(),
        inputs_digest: digest(&[
            &setup.vehicle.text,
            &setup.course.text,
            &format!("{:?}", setup.direction),
        ]),
    };
    let range = shard.range(a.samples);
    let threads = crate::parallel::threads_or_default(a.threads).clamp(1, range.len().max(1));
    let bar = if a.json {
        indicatif::ProgressBar::hidden()
    } else {
        indicatif::ProgressBar::new(range.len() as u64)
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
        shard,
        parameters: setup.parameters.clone(),
        results,
    };
    if let Some(out) = &a.out {
        write_file(out, &serde_json::to_string(&file)?)?;
    }
    let timing = Timing {
        wall_s: wall.elapsed().as_secs_f64(),
        samples_per_s: range.len() as f64 / wall.elapsed().as_secs_f64(),
        parallel_efficiency: if par_s > 0.0 {
            busy / (threads as f64 * par_s)
        } else {
            1.0
        },
        threads,
        cpu_s: cpu_seconds(),
        cpu_utilisation: cpu_seconds().map(|c| c / (threads as f64 * wall.elapsed().as_secs_f64())),
    };
    if shard != Shard::WHOLE {
        let msg = format!(
            "shard {}/{}: samples {}..{} of {} written to {} ({:.1} s)",
            shard.index,
            shard.count,
            range.start,
            range.end,
            a.samples,
            a.out
                .as_ref()
                .map(|p| p.display().to_string())
                .unwrap_or_default(),
            timing.wall_s
        );
        if a.json {
            return print_json(
                &serde_json::json!({ "shard": shard, "written": a.out, "timing": timing, "message": msg }),
            );
        }
        println!("{msg}");
        return Ok(());
    }
    report(file, Some(timing), a.plots.as_deref(), a.json, &course.name)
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

fn merge(m: &MergeArgs) -> anyhow::Result<()> {
    if let Some(dir) = &m.plots {
        crate::plot::plot_dir(dir)?;
    }
    let mut files = Vec::with_capacity(m.files.len());
    for p in &m.files {
        files.push((p.display().to_string(), samples_file::read(p)?));
    }
    let merged = samples_file::merge(files)?;
    if let Some(out) = &m.out {
        write_file(out, &serde_json::to_string(&merged)?)?;
    }
    report(merged, None, m.plots.as_deref(), m.json, "merged shards")
}

fn report(
    file: SamplesFile,
    timing: Option<Timing>,
    plots: Option<&Path>,
    json: bool,
    course: &str,
) -> anyhow::Result<()> {
    let (rows, sensitivity) = summarise(&file.parameters, &file.header.targets_kph, &file.results);
    let failures: Vec<Failure> = file
        .results
        .iter()
        .filter_map(|r| {
            r.error.as_ref().map(|e| Failure {
                index: r.index,
                error: e.clone(),
            })
        })
        .collect();
    let rep = EnsembleReport {
        succeeded: file.results.len() - failures.len(),
        header: file.header,
        parameters: file.parameters,
        rows,
        sensitivity_method: SENSITIVITY_METHOD,
        sensitivity,
        failures,
        timing,
    };
    if let Some(dir) = plots {
        crate::plot::ensemble::write_ensemble_plots(dir, &rep.rows, &rep.sensitivity)?;
    }
    if json {
        return print_json(&rep);
    }
    print_table(&rep, course);
    Ok(())
}

fn b3(b: &Band3, digits: usize) -> String {
    format!("{:.d$} {:.d$} {:.d$}", b.p5, b.p50, b.p95, d = digits)
}

fn print_table(rep: &EnsembleReport, course: &str) {
    println!(
        "Quasi-dynamic ensemble on {course}: {} of {} samples ran (seed {}, varied: {}, {} bands); \
         P5 P50 P95; paper = source paper Table 1 (its percentile among the samples)",
        rep.succeeded,
        rep.header.samples,
        rep.header.seed,
        rep.header.vary.join(", "),
        rep.parameters.len()
    );
    let mut t = Table::new();
    t.load_preset(UTF8_FULL_CONDENSED);
    t.set_header(vec![
        "Vtarget\nkm/h",
        "W/O steer\nL/100 km",
        "with steer\nL/100 km",
        "steer Δ\n%",
        "paper W/O\nL/100 km (pct)",
        "paper with\nL/100 km (pct)",
        "paper Δ\n% (pct)",
    ]);
    for r in &rep.rows {
        let (pn, ps, pd) = match &r.paper {
            Some(p) => (
                format!(
                    "{:.1} ({:.0})",
                    p.fuel_no_steer_l_per_100km, p.fuel_no_steer_percentile
                ),
                format!(
                    "{:.1} ({:.0})",
                    p.fuel_steer_l_per_100km, p.fuel_steer_percentile
                ),
                format!("{:.1} ({:.0})", p.steer_delta_pct, p.steer_delta_percentile),
            ),
            None => ("-".into(), "-".into(), "-".into()),
        };
        t.add_row(vec![
            format!("{:.0}", r.target_kph),
            b3(&r.no_steer.fuel_l_per_100km, 1),
            b3(&r.steer.fuel_l_per_100km, 1),
            b3(&r.steer_delta_pct, 2),
            pn,
            ps,
            pd,
        ]);
    }
    println!("{t}");
    let rank = ranking(&rep.sensitivity, "steer_delta_pct", &[]);
    println!("Steering delta, mean first-order index over the targets (largest first):");
    for (name, s) in rank.iter().take(8) {
        println!("  {s:>6.3}  {name}");
    }
    if !rep.failures.is_empty() {
        println!(
            "{} samples could not be run; first: sample {}: {}",
            rep.failures.len(),
            rep.failures[0].index,
            rep.failures[0].error
        );
    }
    if let Some(tm) = &rep.timing {
        println!(
            "{:.1} s wall, {:.2} samples/s, parallel efficiency {:.0} % on {} threads (CPU {:.1} s, {:.0} % of the threads' wall time)",
            tm.wall_s,
            tm.samples_per_s,
            100.0 * tm.parallel_efficiency,
            tm.threads,
            tm.cpu_s.unwrap_or(f64::NAN),
            100.0 * tm.cpu_utilisation.unwrap_or(f64::NAN)
        );
    }
}
