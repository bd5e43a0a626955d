//! `tracksim ensemble` and `ensemble merge`: the options, the table and the `--json` output of
//! an ensemble run, a shard or a merge (the computation is `jobs::ensemble`).

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand, ValueEnum};
use comfy_table::{presets::UTF8_FULL_CONDENSED, Table};

use super::course_arg::{parse_speeds, CourseArgs, DirectionChoice, Speeds, TABLE1_SPEEDS};
use super::{print_json, VehicleSource};
use crate::course::Direction;
use crate::ensemble::attribution::{paper_mean_delta_pct, Attribution};
use crate::ensemble::condition::Conditioning;
use crate::ensemble::samples_file::{SamplesFile, Shard};
use crate::ensemble::stats::Band3;
use crate::ensemble::summary::{ranking, BandRow, SensitivityEntry};
use crate::jobs::ensemble::{self as job, EnsembleOptions, EnsembleReport, Method, Timing};

/// Which model the ensemble runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodChoice {
    /// The source paper's quasi-dynamic method (both laps per target).
    Quasi,
    /// The fully dynamic model with the PID driver: per target a standing-start lap of the
    /// course (with steer) and of the course straightened (W/O steer: the same elevation
    /// against distance, no curvature). About 1.4 s of one core per sample over the eight
    /// Table 1 targets in a release build.
    Dynamic,
    /// Both, on the same samples.
    Both,
}

impl From<MethodChoice> for Method {
    fn from(m: MethodChoice) -> Self {
        match m {
            MethodChoice::Quasi => Method::Quasi,
            MethodChoice::Dynamic => Method::Dynamic,
            MethodChoice::Both => Method::Both,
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
    /// Keep only the samples whose quasi-dynamic average speeds, without and with steering, are
    /// within PCT percent of Table 1's speed columns at every Table 1 target of the run
    /// (rejection sampling: the bands given the measured speeds; the fuel columns stay
    /// predictions). The report's `conditioning` says how many were kept.
    #[arg(long, value_name = "PCT")]
    pub condition_speeds: Option<f64>,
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
    /// A course descriptor (e.g. courses/munson-like.toml): each sample drives its own course
    /// generated from it (seed --seed, stream the sample index, so shards give the same
    /// courses), instead of --course.
    #[arg(long, value_name = "FILE", conflicts_with = "course")]
    pub course_descriptor: Option<PathBuf>,
    /// Which groups of bands vary, comma-separated: vehicle, course, curvature (the GPS noise
    /// per horizontal axis, 0-2 m: each sample's course GPS-sampled with it and refitted).
    /// Default: all three.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "vehicle,course,curvature",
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
    /// Driver file (TOML) for the dynamic laps (default: the embedded
    /// drivers/pid-follower.toml). Its bands are not varied.
    #[arg(long, value_name = "FILE")]
    pub driver: Option<PathBuf>,
    /// Also find, for each suspect alone (course turning per lap, the K1(R) law, mu_lateral,
    /// K0, beta and the bands the sensitivity ranks high), the value that makes the quasi
    /// steering delta averaged over 15-35 km/h equal the paper's mean (root finding; about 15
    /// quasi runs of 5 targets per suspect). Not with --shard.
    #[arg(long)]
    pub attribution: bool,
    /// Keep only the samples whose quasi-dynamic average speeds, without and with steering, are
    /// within PCT percent of Table 1's speed columns at every Table 1 target of the run
    /// (rejection sampling: the bands given the measured speeds; the fuel columns stay
    /// predictions). The report's `conditioning` says how many were kept.
    #[arg(long, value_name = "PCT")]
    pub condition_speeds: Option<f64>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

fn direction(d: Option<DirectionChoice>) -> Option<Direction> {
    d.map(|d| match d {
        DirectionChoice::Cw => Direction::Cw,
        DirectionChoice::Ccw => Direction::Ccw,
    })
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &EnsembleArgs) -> anyhow::Result<()> {
    match &args.action {
        Some(EnsembleAction::Merge(m)) => merge(m),
        None => run_ensemble(vehicle, &args.run),
    }
}

fn run_ensemble(vehicle: &VehicleSource, a: &RunArgs) -> anyhow::Result<()> {
    let opts = EnsembleOptions {
        samples: a.samples,
        seed: a.seed,
        method: a.method.into(),
        course: a.course.course.clone(),
        direction: direction(a.course.direction),
        course_descriptor: a.course_descriptor.clone(),
        vary: a.vary.clone(),
        targets_kph: a.speeds.0.clone(),
        shard: a.shard.unwrap_or(Shard::WHOLE),
        threads: a.threads,
        progress: !a.json,
        driver: a.driver.clone(),
    };
    opts.check()?;
    let shard = opts.shard;
    if shard != Shard::WHOLE && a.attribution {
        anyhow::bail!("--attribution runs on a whole ensemble, not on a --shard");
    }
    if a.attribution && !opts.method.runs(Method::Quasi) {
        anyhow::bail!(
            "--attribution finds values for the quasi-dynamic method's steering delta: use \
             --method quasi or both"
        );
    }
    if shard != Shard::WHOLE && a.condition_speeds.is_some() {
        anyhow::bail!(
            "--condition-speeds applies to a whole run or a merge; a --shard writes every sample"
        );
    }
    if shard != Shard::WHOLE && a.out.is_none() {
        anyhow::bail!("--shard {}/{} needs --out FILE", shard.index, shard.count);
    }
    if let Some(dir) = &a.plots {
        crate::plot::plot_dir(dir)?;
    }
    let run = job::run(vehicle, &opts)?;
    if let Some(out) = &a.out {
        job::write_samples(out, &run.file)?;
    }
    let timing = run.timing;
    if shard != Shard::WHOLE {
        let range = shard.range(a.samples);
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
    let attribution = if a.attribution {
        Some(job::attribution(vehicle, &opts, &run.file)?)
    } else {
        None
    };
    report(
        run.file,
        Some(timing),
        attribution,
        a.condition_speeds,
        a.plots.as_deref(),
        a.json,
        &run.course_name,
    )
}

fn merge(m: &MergeArgs) -> anyhow::Result<()> {
    if let Some(dir) = &m.plots {
        crate::plot::plot_dir(dir)?;
    }
    let merged = job::merge_files(&m.files)?;
    if let Some(out) = &m.out {
        job::write_samples(out, &merged)?;
    }
    report(
        merged,
        None,
        None,
        m.condition_speeds,
        m.plots.as_deref(),
        m.json,
        "merged shards",
    )
}

fn report(
    file: SamplesFile,
    timing: Option<Timing>,
    attribution: Option<Vec<Attribution>>,
    condition_speeds: Option<f64>,
    plots: Option<&Path>,
    json: bool,
    course: &str,
) -> anyhow::Result<()> {
    let mut rep = match condition_speeds {
        None => job::report(file, timing),
        Some(tol) => job::report_conditioned(file, timing, tol)?,
    };
    rep.attribution = attribution;
    if let Some(dir) = plots {
        if rep.rows.is_empty() {
            eprintln!("no sample meets the speed condition: no charts written");
        } else {
            crate::plot::ensemble::write_ensemble_plots(dir, &rep.rows, &rep.sensitivity)?;
        }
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
    if let Some(c) = &rep.conditioning {
        print_conditioning(c);
    }
    for m in &rep.methods {
        let title = if m.method == Method::Dynamic.name() {
            "Dynamic ensemble (PID driver; W/O steer = the course straightened)"
        } else {
            "Quasi-dynamic ensemble"
        };
        let rows: Vec<&BandRow> = rep.rows.iter().filter(|r| r.method == m.method).collect();
        let sens: Vec<SensitivityEntry> = rep
            .sensitivity
            .iter()
            .filter(|s| s.method == m.method)
            .cloned()
            .collect();
        print_method(rep, course, title, m.succeeded, &rows);
        let rank = ranking(&sens, "steer_delta_pct", &[]);
        println!(
            "Steering delta, mean first-order index over the targets (largest first; noise floor {:.3}):",
            m.sensitivity_noise_floor.unwrap_or(f64::NAN)
        );
        for (name, s) in rank.iter().take(8) {
            println!("  {s:>6.3}  {name}");
        }
    }
    if let Some(att) = &rep.attribution {
        print_attribution(att);
    }
    if !rep.failures.is_empty() {
        println!(
            "{} samples could not be run; first: sample {} ({}): {}",
            rep.failures.len(),
            rep.failures[0].index,
            rep.failures[0].method,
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

fn print_method(
    rep: &EnsembleReport,
    course: &str,
    title: &str,
    succeeded: usize,
    rows: &[&BandRow],
) {
    println!(
        "{title} on {course}: {} of {} samples ran (seed {}, varied: {}, {} bands); \
         P5 P50 P95; paper = source paper Table 1 (its percentile among the samples)",
        succeeded,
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
    for r in rows {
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
}

fn print_conditioning(c: &Conditioning) {
    println!(
        "Conditioned on Table 1's average speeds (W/O and with steer, quasi method) within {} % \
         at {} km/h: {} of {} samples kept",
        c.tolerance_pct,
        c.targets_kph
            .iter()
            .map(|t| t.to_string())
            .collect::<Vec<_>>()
            .join(", "),
        c.accepted,
        c.judged
    );
    if let (Some(i), Some(e)) = (c.closest_index, c.closest_max_error_pct) {
        println!("  closest: sample {i}, largest speed error {e:.2} %");
    }
    for (k, t) in c.targets_kph.iter().enumerate() {
        let (n, s) = (c.no_steer_error_range_pct[k], c.steer_error_range_pct[k]);
        println!(
            "  {t:>4} km/h: W/O-steer speed {:+.2} .. {:+.2} %, with steer {:+.2} .. {:+.2} % of the paper's",
            n[0], n[1], s[0], s[1]
        );
    }
}

fn print_attribution(att: &[Attribution]) {
    println!(
        "Attribution: each suspect alone, the value that makes the mean steering delta at 15-35 \
         km/h equal the paper's {:.2} %:",
        paper_mean_delta_pct()
    );
    let mut t = Table::new();
    t.load_preset(UTF8_FULL_CONDENSED);
    t.set_header(vec![
        "suspect",
        "nominal",
        "band",
        "value matching paper",
        "inside band",
        "mean Δ % in search",
    ]);
    for a in att {
        t.add_row(vec![
            a.parameter.clone(),
            format!("{:.4}", a.nominal),
            format!("{:.4} .. {:.4}", a.band_low, a.band_high),
            a.value_matching_paper
                .map_or_else(|| "none".to_string(), |x| format!("{x:.4}")),
            a.inside_band
                .map_or_else(|| "-".to_string(), |b| if b { "yes" } else { "no" }.into()),
            format!("{:.2} .. {:.2}", a.delta_range_pct[0], a.delta_range_pct[1]),
        ]);
    }
    println!("{t}");
}
