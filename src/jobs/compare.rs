//! `tracksim compare` (and bare `tracksim`): the main job. Dynamic laps with the PID driver and
//! the paper's quasi-dynamic method at the same targets, in parallel, beside the paper's Table 1;
//! a per-lap fuel breakdown; optional `.rrd` with every lap and its quasi-dynamic profile
//! overlaid on the course-distance timeline; optional PNG plots.

use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use serde::Serialize;

use crate::analysis::breakdown::FuelBreakdown;
use crate::cli::record_run::{course_geometry, RunRecorder};
use crate::course::Course;
use crate::plot::{write_compare_plots, ComparePlotData};
use crate::quasi::paper::{PaperRow, Side};
use crate::quasi::{quasi_table, QuasiModel, QuasiRow, Start};
use crate::record::{
    write_memory_recordings, MemoryLayout, MemoryRecording, OpenOn, RerunOptions, RerunRecorder,
    DEFAULT_RECORD_RATE_HZ,
};
use crate::sim::files::driver_file::DriverFile;
use crate::sim::lap::{run_lap, LapOptions, LapReport};
use crate::sim::signals::plant_signal_set;
use crate::sim::state::idx;
use crate::units::mps_to_kph;
use crate::vehicle::model::Vehicle;

/// What a comparison runs and writes.
#[derive(Debug, Clone)]
pub struct CompareOptions {
    /// Target speeds, km/h.
    pub targets_kph: Vec<f64>,
    /// Write every dynamic lap with its quasi-dynamic profile to this Rerun file.
    pub rrd: Option<PathBuf>,
    /// Recording rate, Hz.
    pub record_hz: f64,
    /// Write the PNG plots into this folder.
    pub plots: Option<PathBuf>,
    /// Worker threads (`None`: all cores).
    pub threads: Option<usize>,
    /// The dynamic laps' driver file.
    pub driver: Arc<DriverFile>,
    /// Show a progress bar of the dynamic laps on the terminal.
    pub progress: bool,
}

impl CompareOptions {
    /// The paper's Table 1 targets (`targets_kph`), nothing written, all cores, the embedded
    /// driver, no progress bar.
    pub fn new(targets_kph: Vec<f64>) -> Self {
        Self {
            targets_kph,
            rrd: None,
            record_hz: DEFAULT_RECORD_RATE_HZ,
            plots: None,
            threads: None,
            driver: Arc::new(DriverFile::embedded().clone()),
            progress: false,
        }
    }
}

/// The dynamic lap's figures.
#[derive(Debug, Clone, Serialize)]
pub struct Dynamic {
    /// Average speed, km/h.
    pub avg_speed_kph: f64,
    /// Fuel economy, L/100 km.
    pub fuel_l_per_100km: f64,
    /// Largest cross-track error, m.
    pub cross_track_max_m: f64,
    /// RMS cross-track error, m.
    pub cross_track_rms_m: f64,
    /// Throttle/brake crossings over the lap (a few are driving, hundreds a chattering loop).
    pub pedal_crossings: usize,
    /// Whether the lap was completed.
    pub completed: bool,
    /// Lap time, s.
    pub lap_time_s: f64,
    /// Fuel, L.
    pub fuel_l: f64,
    /// Where the fuel went.
    pub breakdown: FuelBreakdown,
    /// Energy audit closure of the lap.
    pub audit_closure: f64,
    /// Wall time of this lap, s.
    pub wall_time_s: f64,
}

/// One row of the comparison.
#[derive(Debug, Clone, Serialize)]
pub struct CompareRow {
    /// Target speed, km/h.
    pub target_kph: f64,
    /// Quasi-dynamic, course curvature set to zero.
    pub quasi_no_steer: Side,
    /// Quasi-dynamic with steering.
    pub quasi_steer: Side,
    /// Dynamic lap with the PID driver.
    pub dynamic: Dynamic,
    /// The paper's Table 1 row at this target, if any.
    pub paper: Option<PaperRow>,
    /// Quasi steering delta, %.
    pub quasi_steer_delta_pct: f64,
    /// Dynamic fuel against quasi with steering, %.
    pub dynamic_vs_quasi_pct: f64,
    /// Quasi with steering against the paper's with-steering fuel, %.
    pub quasi_vs_paper_pct: Option<f64>,
    /// The ensemble's P5-P50-P95 at this target (`--bands N` only; absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bands: Option<super::compare_bands::RowBands>,
}

/// Timing of the run.
#[derive(Debug, Clone, Serialize)]
pub struct Timing {
    /// Whole command, s.
    pub wall_time_s: f64,
    /// Quasi-dynamic tables and laps, s.
    pub quasi_s: f64,
    /// Steady-state table build alone, s.
    pub quasi_tables_s: f64,
    /// Dynamic laps (parallel), s.
    pub dynamic_s: f64,
    /// Sum of the single laps' wall times, s.
    pub dynamic_serial_s: f64,
    /// Threads used.
    pub threads: usize,
    /// `dynamic_serial_s / (threads x dynamic_s)`.
    pub parallel_efficiency: f64,
}

/// What `tracksim compare --json` prints.
#[derive(Debug, Clone, Serialize)]
pub struct CompareReport {
    /// Course name.
    pub course: String,
    /// Both methods start from rest on the start line.
    pub start: Start,
    /// The rows.
    pub rows: Vec<CompareRow>,
    /// Timing.
    pub timing: Timing,
    /// Files written.
    pub written: Vec<String>,
    /// The ensemble behind the rows' `bands` (`--bands N` only; absent otherwise).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bands: Option<super::compare_bands::BandsSummary>,
}

/// One dynamic lap's results: report, closed-throttle fuel, per-metre speed, recording.
struct LapRun {
    report: LapReport,
    idle_l: f64,
    speed_profile: Vec<(f64, f64)>,
    recording: Option<MemoryRecording>,
    wall_s: f64,
}

fn dynamic_lap(
    v: &Vehicle,
    course: &Course,
    target: f64,
    quasi: &QuasiRow,
    record_hz: Option<f64>,
    driver: &Arc<DriverFile>,
) -> anyhow::Result<LapRun> {
    let wall = std::time::Instant::now();
    // Standing start, as the quasi lap: from rest on the start line, one lap.
    let opts = LapOptions::standing_start(Arc::clone(driver));
    let density = v.engine.fuel_density_kg_per_l();
    let mut rec = match record_hz {
        Some(hz) => {
            let name = format!("{} dynamic lap {target} km/h", course.name());
            // The laps share one layout, written once into the file (`write_memory_recordings`).
            let options = RerunOptions {
                blueprint: false,
                ..RerunOptions::default()
            };
            let (r, storage) = RerunRecorder::to_memory(&name, options)?;
            let geometry = course_geometry(course);
            Some((
                RunRecorder::with_recorder(
                    Box::new(r),
                    hz,
                    v,
                    &name,
                    &geometry,
                    course.is_closed(),
                    opts.dt_s,
                )?,
                storage,
            ))
        }
        None => None,
    };
    let mut idle_kg = 0.0;
    let mut profile = Vec::with_capacity(course.sample_count() + 16);
    let mut next_m = 0.0;
    let dt = opts.dt_s;
    let report = run_lap(v, course, target, &opts, &mut |sim, s, d| {
        if s.controls.throttle <= 0.0 {
            idle_kg += s.fuel_kgps * dt;
        }
        let dist = sim.state.y[idx::DISTANCE];
        if dist >= next_m {
            profile.push((dist, mps_to_kph(s.speed_mps)));
            next_m += course.spacing_m();
        }
        if let Some((r, _)) = rec.as_mut() {
            r.step_on(sim, s, d, course);
        }
    });
    let recording = match rec {
        Some((mut r, storage)) => {
            if let Err(e) = &report {
                r.event(f64::NAN, crate::record::EventLevel::Error, &e.to_string());
            }
            let lap = &quasi.laps[1];
            let st: Vec<f64> = lap.profile.iter().map(|p| p.station_m).collect();
            let sp: Vec<f64> = lap
                .profile
                .iter()
                .map(|p| mps_to_kph(p.speed_mps))
                .collect();
            let fr: Vec<f64> = lap.profile.iter().map(|p| p.fuel_rate_lph).collect();
            r.profile("quasi", &st, &[("vehicle/speed", &sp), ("fuel/rate", &fr)])?;
            r.finish()?;
            Some(storage)
        }
        None => None,
    };
    let report = report?;
    Ok(LapRun {
        report,
        idle_l: idle_kg / density,
        speed_profile: profile,
        recording,
        wall_s: wall.elapsed().as_secs_f64(),
    })
}

/// Runs both methods at every target on `course` and writes what `opts` asks for. A failed
/// dynamic lap fails the run after the recordings of the others are written.
pub fn run(v: &Vehicle, course: &Course, opts: &CompareOptions) -> anyhow::Result<CompareReport> {
    let wall = std::time::Instant::now();
    let targets = opts.targets_kph.clone();
    if let Some(dir) = &opts.plots {
        crate::plot::plot_dir(dir)?; // a bad folder fails before the runs
    }
    if let Some(p) = &opts.rrd {
        if let Some(dir) = p.parent().filter(|d| !d.as_os_str().is_empty()) {
            anyhow::ensure!(
                dir.is_dir(),
                "{}: the folder for --rrd does not exist",
                dir.display()
            );
        }
    }
    let driver = &opts.driver;
    let threads = crate::parallel::threads_or_default(opts.threads);
    let surface = v.surface(v.default_surface)?;
    let tq = std::time::Instant::now();
    let model = QuasiModel::for_targets(v, &surface, course, &targets, threads)?;
    let quasi = quasi_table(&model, course, &targets, Start::Standing)?;
    let quasi_s = tq.elapsed().as_secs_f64();

    let bar = if opts.progress {
        indicatif::ProgressBar::new(targets.len() as u64)
    } else {
        indicatif::ProgressBar::hidden()
    };
    bar.set_style(
        indicatif::ProgressStyle::with_template(
            "dynamic laps {bar:30} {pos}/{len} [{elapsed}] {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let td = std::time::Instant::now();
    let record_hz = opts.rrd.as_ref().map(|_| opts.record_hz);
    let failures = Mutex::new(Vec::new());
    let laps = crate::parallel::map(targets.len(), threads, |i| {
        let r = dynamic_lap(v, course, targets[i], &quasi.rows[i], record_hz, driver);
        bar.inc(1);
        bar.set_message(format!("{} km/h done", targets[i]));
        if let Err(e) = &r {
            failures
                .lock()
                .expect("no poisoned lock")
                .push(format!("{} km/h: {e:#}", targets[i]));
        }
        r.ok()
    });
    bar.finish_and_clear();
    let dynamic_s = td.elapsed().as_secs_f64();
    let failures = failures.into_inner().expect("no poisoned lock");
    let mut written = Vec::new();
    let mut laps = laps;
    // Write what was recorded even when a lap failed: a run never loses what it recorded. A
    // failed run writes under the partial name, so a good earlier recording stays in place.
    let partial_rrd = opts.rrd.as_ref().map(|p| {
        if failures.is_empty() {
            p.clone()
        } else {
            crate::files::partial_path(p)
        }
    });
    if let Some(p) = &partial_rrd {
        let recs: Vec<MemoryRecording> = laps
            .iter_mut()
            .flatten()
            .filter_map(|l| l.recording.take())
            .collect();
        if !recs.is_empty() {
            let layout = MemoryLayout::new(plant_signal_set(), OpenOn::default())?;
            let bytes = write_memory_recordings(p, Some(&layout), &recs)?;
            written.push(format!(
                "{} ({} laps, {:.1} MB)",
                p.display(),
                recs.len(),
                bytes as f64 / 1e6
            ));
        }
    }
    if !failures.is_empty() {
        let kept = match (&partial_rrd, written.is_empty()) {
            (Some(p), false) => format!(
                "; the laps that ran are recorded in {} (earlier outputs were left as they were)",
                p.display()
            ),
            _ => String::new(),
        };
        anyhow::bail!("dynamic laps failed: {}{kept}", failures.join("; "));
    }
    let laps: Vec<LapRun> = laps.into_iter().flatten().collect();
    let rows: Vec<CompareRow> = quasi
        .rows
        .iter()
        .zip(&laps)
        .map(|(q, l)| {
            let r = &l.report;
            let dynamic = Dynamic {
                avg_speed_kph: r.avg_speed_kph,
                fuel_l_per_100km: r.fuel_l_per_100km,
                cross_track_max_m: r.cross_track_max_m,
                cross_track_rms_m: r.cross_track_rms_m,
                pedal_crossings: r.pedal_crossings,
                completed: r.completed,
                lap_time_s: r.lap_time_s,
                fuel_l: r.fuel_l,
                breakdown: FuelBreakdown::from_audit(&r.audit, r.fuel_l, l.idle_l),
                audit_closure: r.audit.closure_error,
                wall_time_s: l.wall_s,
            };
            CompareRow {
                target_kph: q.target_kph,
                quasi_no_steer: q.no_steer,
                quasi_steer: q.steer,
                dynamic_vs_quasi_pct: 100.0
                    * (dynamic.fuel_l_per_100km / q.steer.fuel_l_per_100km - 1.0),
                quasi_vs_paper_pct: q
                    .paper
                    .map(|p| 100.0 * (q.steer.fuel_l_per_100km / p.steer.fuel_l_per_100km - 1.0)),
                dynamic,
                paper: q.paper,
                quasi_steer_delta_pct: q.steer_delta_pct,
                bands: None,
            }
        })
        .collect();
    if let Some(dir) = &opts.plots {
        let pts = |f: &dyn Fn(&CompareRow) -> Option<f64>| -> Vec<(f64, f64)> {
            rows.iter()
                .filter_map(|r| f(r).map(|y| (r.target_kph, y)))
                .collect()
        };
        let data = ComparePlotData {
            quasi_no_steer: pts(&|r| Some(r.quasi_no_steer.fuel_l_per_100km)),
            quasi_steer: pts(&|r| Some(r.quasi_steer.fuel_l_per_100km)),
            dynamic: pts(&|r| Some(r.dynamic.fuel_l_per_100km)),
            paper_no_steer: pts(&|r| r.paper.map(|p| p.no_steer.fuel_l_per_100km)),
            paper_steer: pts(&|r| r.paper.map(|p| p.steer.fuel_l_per_100km)),
            quasi_delta: pts(&|r| Some(r.quasi_steer_delta_pct)),
            paper_delta: pts(&|r| r.paper.map(|p| p.steer_delta_pct)),
            speed_profiles: quasi
                .rows
                .iter()
                .zip(&laps)
                .map(|(q, l)| {
                    let qp = q.laps[1]
                        .profile
                        .iter()
                        .map(|p| (p.station_m, mps_to_kph(p.speed_mps)))
                        .collect();
                    (
                        format!("{:.0} km/h", q.target_kph),
                        qp,
                        l.speed_profile.clone(),
                    )
                })
                .collect(),
        };
        for p in write_compare_plots(dir, &data)? {
            written.push(p.display().to_string());
        }
    }
    let dynamic_serial_s: f64 = laps.iter().map(|l| l.wall_s).sum();
    let used = threads.min(targets.len()).max(1);
    let rep = CompareReport {
        course: course.name().to_string(),
        start: Start::Standing,
        rows,
        timing: Timing {
            wall_time_s: wall.elapsed().as_secs_f64(),
            quasi_s,
            quasi_tables_s: model.tables.stats().build_s,
            dynamic_s,
            dynamic_serial_s,
            threads: used,
            parallel_efficiency: dynamic_serial_s / (used as f64 * dynamic_s),
        },
        written,
        bands: None,
    };
    Ok(rep)
}
