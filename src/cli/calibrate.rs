//! `tracksim calibrate`: reruns the fit of the five calibrated parameters against Table 1, from
//! the estimate set (calibration/prior.toml), and writes the calibrated vehicle and course files
//! with a fit report.

use std::path::{Path, PathBuf};

use clap::Args;

use super::course_arg::{parse_speeds, TABLE1_SPEEDS};
use super::tune::tuned_driver;
use super::{print_json, VehicleSource};
use crate::analysis::performance::max_speed_kph;
use crate::calib::diagnose::{diagnose, Diagnosis, MARGINAL_MAX_TARGET_KPH};
use crate::calib::interval::{intervals, Interval};
use crate::calib::params::Doc;
use crate::calib::params::{FileKind, Param, PARAMS};
use crate::calib::prior::PriorBand;
use crate::calib::{fit, summary, ErrorSummary, FitResult, Inputs, Model, Prior};
use crate::course::builtin::MUNSON;
use crate::quasi::paper::table1;
use crate::sim::files::driver_file::PID_FOLLOWER_TOML;
use crate::vehicle::hull::surface::SurfaceKind;
use crate::vehicle::model::Vehicle;
use drivers::TuningRule;

/// Options of `tracksim calibrate`.
#[derive(Debug, Clone, Args)]
pub struct CalibrateArgs {
    /// Course file to calibrate (segment TOML). Default: the embedded Munson stand-in.
    #[arg(long, value_name = "FILE")]
    pub course_file: Option<PathBuf>,
    /// The estimate set the fit starts from: one table per parameter with its value and
    /// reasoning. Default: the embedded calibration/prior.toml.
    #[arg(long, value_name = "FILE")]
    pub prior: Option<PathBuf>,
    /// Directory for the calibrated vehicle file, course file and fit report (fit-report.md).
    #[arg(long, default_value = "calibration", value_name = "DIR")]
    pub out: PathBuf,
    /// Also overwrite the input files (vehicles/bradley-m2a2.toml and courses/munson.toml in a
    /// checkout when the embedded defaults are used) with the calibrated values.
    #[arg(long)]
    pub in_place: bool,
    /// Worker threads, at least 1 (default: the TRACKSIM_THREADS environment variable, else
    /// all cores). Results do not depend on it.
    #[arg(long, value_name = "N", env = crate::parallel::THREADS_ENV, value_parser = crate::parallel::parse_threads)]
    pub threads: Option<usize>,
    /// Skip the fit: compute the fit's 95 % intervals at the values the files hold now (the
    /// optimum of an earlier fit) and write only the bands next to them (into --out, and with
    /// --in-place over the inputs). About 11 quasi evaluations instead of the fit's ~340.
    #[arg(long)]
    pub intervals_only: bool,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// What `tracksim calibrate --json` prints.
#[derive(Debug, serde::Serialize)]
struct CalibrationReport {
    parameters: Vec<ParamReport>,
    errors: ErrorSummary,
    diagnosis: Diagnosis,
    top_speed_kph: f64,
    evaluations: usize,
    wall_time_s: f64,
    rows: Vec<crate::quasi::QuasiRow>,
    /// Each fitted value's 95 % interval from the fit's Jacobian and residuals.
    intervals: Vec<Interval>,
    /// The band written next to each calibrated value (`null` where there is none).
    bands: Vec<Option<crate::bands::Parameter>>,
    written: Vec<String>,
}

#[derive(Debug, serde::Serialize)]
struct ParamReport {
    #[serde(flatten)]
    param: Param,
    initial: f64,
    fitted: f64,
}

/// The note written next to a calibrated value: what it was fitted against, its source tag
/// (so the value keeps resolving in docs/sources.md after a refit) and the prior file.
fn comment(p: &Param, prior: &str) -> String {
    format!(
        "calibrated: against {} (tracksim calibrate) {}; prior: {prior}",
        p.against,
        cite(p.tag)
    )
}

fn write(path: &Path, text: &str) -> anyhow::Result<()> {
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow::anyhow!("{}: cannot create directory: {e}", dir.display()))?;
    }
    crate::files::write_replacing(path, text.as_bytes())
        .map_err(|e| anyhow::anyhow!("{}: cannot write: {e}", path.display()))
}

/// Where the calibrated files go: `--out DIR` (named as the inputs) and, with `--in-place`, the
/// input files themselves.
#[derive(Debug, Clone, PartialEq)]
struct Destinations {
    out: PathBuf,
    vehicle_name: String,
    course_name: String,
    in_place: Option<(PathBuf, PathBuf)>,
}

/// The file name of `source` (an embedded default's name without its `<embedded ...>`), or
/// `fallback`.
fn output_name(source: &str, fallback: &str) -> String {
    let name = Path::new(source)
        .file_name()
        .map(|s| s.to_string_lossy().to_string())
        .unwrap_or_else(|| fallback.into());
    name.trim_start_matches("<embedded ")
        .trim_end_matches('>')
        .to_string()
}

impl Destinations {
    /// The destinations of a run, checked before the fit: with `--in-place` both input files
    /// must exist where they will be written.
    fn new(vehicle: &VehicleSource, args: &CalibrateArgs, inputs: &Inputs) -> anyhow::Result<Self> {
        let in_place = if args.in_place {
            let vpath = if vehicle.is_embedded() {
                PathBuf::from("vehicles/bradley-m2a2.toml")
            } else {
                PathBuf::from(&vehicle.name)
            };
            let cpath = match &args.course_file {
                Some(p) => p.clone(),
                None => PathBuf::from(MUNSON.0),
            };
            for (p, kind) in [(&vpath, FileKind::Vehicle), (&cpath, FileKind::Course)] {
                if !p.exists() {
                    anyhow::bail!("--in-place: {} ({kind:?} file) not found; run from the repository root or pass the file", p.display());
                }
            }
            Some((vpath, cpath))
        } else {
            None
        };
        Ok(Self {
            out: args.out.clone(),
            vehicle_name: output_name(&inputs.vehicle.0, "vehicle.toml"),
            course_name: output_name(&inputs.course.0, "course.toml"),
            in_place,
        })
    }

    /// The calibrated vehicle file in the output folder.
    fn out_vehicle(&self) -> PathBuf {
        self.out.join(&self.vehicle_name)
    }

    /// Writes the calibrated vehicle and course texts into the output folder; their paths.
    fn write_out(&self, vehicle: &str, course: &str) -> anyhow::Result<Vec<String>> {
        let mut written = Vec::new();
        for (name, text) in [(&self.vehicle_name, vehicle), (&self.course_name, course)] {
            let p = self.out.join(name);
            write(&p, text)?;
            written.push(p.display().to_string());
        }
        Ok(written)
    }

    /// With `--in-place`, writes them over the input files too.
    fn write_in_place(&self, vehicle: &str, course: &str) -> anyhow::Result<()> {
        if let Some((vpath, cpath)) = &self.in_place {
            write(vpath, vehicle)?;
            write(cpath, course)?;
        }
        Ok(())
    }
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &CalibrateArgs) -> anyhow::Result<()> {
    let wall = std::time::Instant::now();
    let course = match &args.course_file {
        Some(p) => (
            p.display().to_string(),
            std::fs::read_to_string(p)
                .map_err(|e| anyhow::anyhow!("{}: cannot read course file: {e}", p.display()))?,
        ),
        None => (MUNSON.0.to_string(), MUNSON.1.to_string()),
    };
    let inputs = Inputs {
        vehicle: (vehicle.name.clone(), vehicle.text.clone()),
        course,
    };
    let dest = Destinations::new(vehicle, args, &inputs)?;
    let prior = match &args.prior {
        Some(p) => Prior::load(p)?,
        None => Prior::embedded(),
    };
    let note = |p: &Param| comment(p, &prior.file);
    let paper = table1();
    let threads = crate::parallel::threads_or_default(args.threads);
    let mut model = Model::new(&inputs, &paper, threads);
    // Every key must read and take its calibrated value with its note before the fit starts,
    // so a file problem is found in a second, not after the fit.
    let current = model.current()?;
    model.texts(&prior.values, Some(&note))?;
    if args.intervals_only {
        return intervals_only(&mut model, &inputs, &dest, &prior, current, args.json);
    }
    let bar = indicatif::ProgressBar::new_spinner();
    bar.set_message(
        "fitting grade and radius scales, accessory load and running-gear loss against Table 1",
    );
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    let result = fit(&mut model, prior.values);
    bar.finish_and_clear();
    let result: FitResult = result?;
    let ivs = intervals(&mut model, &result.fitted)?;
    let bands: Vec<Option<crate::bands::Parameter>> = PARAMS
        .iter()
        .zip(&ivs)
        .zip(&prior.bands)
        .zip(&result.fitted)
        .map(|(((p, iv), pb), &x)| band_of(p, iv, pb.as_ref(), x, &prior.file))
        .collect();
    let (vt, ct) = model.texts(&result.fitted, Some(&note))?;
    let (vt, ct) = with_bands(&inputs, &vt, &ct, &bands)?;
    let v = Vehicle::load(&inputs.vehicle.0, &vt)?;
    let paved = v.surface(SurfaceKind::DryPaved)?;
    let top = max_speed_kph(&v, 0.0, &paved);
    let errors = summary(&result.evaluation.rows, &paper);
    let written = dest.write_out(&vt, &ct)?;
    let parameters: Vec<ParamReport> = PARAMS
        .iter()
        .enumerate()
        .map(|(i, p)| ParamReport {
            param: *p,
            initial: result.initial[i],
            fitted: result.fitted[i],
        })
        .collect();
    let mut rep = CalibrationReport {
        parameters,
        errors,
        diagnosis: diagnose(&result.evaluation.rows, &paper),
        top_speed_kph: top,
        evaluations: result.evaluations,
        wall_time_s: wall.elapsed().as_secs_f64(),
        rows: result.evaluation.rows.clone(),
        intervals: ivs,
        bands,
        written: written.clone(),
    };
    // The speed-loop gains depend on the resistances and the accessory load the fit changed:
    // the relay tests are rerun on the calibrated vehicle, which then gets the gains measured
    // on it rather than on the estimates.
    let dname = "pid-follower.toml";
    let dpath = args.out.join(dname);
    let speeds = parse_speeds(TABLE1_SPEEDS).expect("the Table 1 speeds parse");
    let command = format!(
        "tracksim --vehicle {} tune --speeds {TABLE1_SPEEDS} --rule {}",
        dest.out_vehicle().display(),
        TuningRule::default().name()
    );
    let (_, dtext, _) = tuned_driver(
        &v,
        PID_FOLLOWER_TOML,
        &speeds.0,
        TuningRule::default(),
        &command,
        &dpath.display().to_string(),
        threads,
    )?;
    write(&dpath, &dtext)?;
    rep.written.push(dpath.display().to_string());
    let md = markdown(&rep);
    let rp = args.out.join("fit-report.md");
    write(&rp, &md)?;
    dest.write_in_place(&vt, &ct)?;
    if args.json {
        let mut rep = rep;
        rep.written.push(rp.display().to_string());
        return print_json(&rep);
    }
    print!("{md}");
    println!("written: {}, {}", rep.written.join(", "), rp.display());
    Ok(())
}

/// What `tracksim calibrate --intervals-only --json` prints.
#[derive(Debug, serde::Serialize)]
struct IntervalsReport {
    intervals: Vec<Interval>,
    bands: Vec<Option<crate::bands::Parameter>>,
    evaluations: usize,
    written: Vec<String>,
}

fn intervals_only(
    model: &mut Model<'_>,
    inputs: &Inputs,
    dest: &Destinations,
    prior: &Prior,
    x: [f64; crate::calib::params::N_PARAMS],
    json: bool,
) -> anyhow::Result<()> {
    let ivs = intervals(model, &x)?;
    let bands: Vec<Option<crate::bands::Parameter>> = PARAMS
        .iter()
        .zip(&ivs)
        .zip(&prior.bands)
        .zip(&x)
        .map(|(((p, iv), pb), &v)| band_of(p, iv, pb.as_ref(), v, &prior.file))
        .collect();
    let (vt, ct) = with_bands(inputs, &inputs.vehicle.1, &inputs.course.1, &bands)?;
    Vehicle::load(&inputs.vehicle.0, &vt)?;
    crate::course::Course::from_toml_str(&inputs.course.0, &ct)?;
    let written = dest.write_out(&vt, &ct)?;
    dest.write_in_place(&vt, &ct)?;
    let rep = IntervalsReport {
        bands,
        intervals: ivs,
        evaluations: model.evaluations,
        written,
    };
    if json {
        return print_json(&rep);
    }
    print!("{}", intervals_markdown(&rep.intervals, &rep.bands));
    println!(
        "{} model evaluations; written: {}",
        rep.evaluations,
        rep.written.join(", ")
    );
    Ok(())
}

/// The band of a calibrated value: the fit's 95 % interval as a normal band, or, where the fit
/// gives none, the prior's estimate band (if it holds the fitted value), saying so.
fn band_of(
    p: &Param,
    iv: &Interval,
    prior_band: Option<&PriorBand>,
    fitted: f64,
    prior_file: &str,
) -> Option<crate::bands::Parameter> {
    use crate::bands::{Applies, Distribution, Parameter};
    let make = |low: f64, high: f64, distribution, source: String| Parameter {
        name: p.name.to_string(),
        file: String::new(),
        key: p.key.to_string(),
        nominal: fitted,
        low,
        high,
        distribution,
        applies: Applies::Value,
        source,
    };
    let x = crate::calib::params::round_sig(fitted, crate::calib::params::SIGNIFICANT_DIGITS);
    match (iv.low, iv.high, &iv.degenerate) {
        (Some(lo), Some(hi), None) if lo < x && x < hi => Some(make(
            lo,
            hi,
            Distribution::Normal,
            format!(
                "{} the fit's 95 % interval: Jacobian of the {} residuals at the optimum, covariance s2 (J^T J)^-1, Student t at {} dof (tracksim calibrate)",
                cite(p.tag),
                column_name(iv.column),
                iv.dof
            ),
        )),
        _ => prior_band
            .filter(|b| b.low <= x && x <= b.high)
            .map(|b| {
                make(
                    b.low,
                    b.high,
                    Distribution::Uniform,
                    format!(
                        "{} no fit interval ({}); the estimate band of {prior_file}: {}",
                        cite(p.tag),
                        if iv.degenerate.as_deref().unwrap_or("").starts_with("at the search bound") {
                            "the value is at a bound of the search"
                        } else {
                            "the residuals do not determine it"
                        },
                        b.source
                    ),
                )
            }),
    }
}

/// A tag citation, `[` `@` tag `]`.
fn cite(tag: &str) -> String {
    format!("[{}{tag}]", '@')
}

fn column_name(c: crate::calib::Column) -> &'static str {
    use crate::calib::Column;
    match c {
        Column::NoSteerSpeed => "Table 1 W/O-steer speed",
        Column::SteerSpeed => "Table 1 with-steer speed",
        Column::NoSteerFuel => "Table 1 W/O-steer fuel",
        Column::SteerFuel => "Table 1 with-steer fuel",
    }
}

/// The calibrated vehicle and course texts with each value's band written after it.
fn with_bands(
    inputs: &Inputs,
    vehicle: &str,
    course: &str,
    bands: &[Option<crate::bands::Parameter>],
) -> anyhow::Result<(String, String)> {
    let mut vd = Doc::parse(&inputs.vehicle.0, vehicle)?;
    let mut cd = Doc::parse(&inputs.course.0, course)?;
    for (p, b) in PARAMS.iter().zip(bands) {
        if let Some(b) = b {
            match p.file {
                FileKind::Vehicle => vd.set_band(p.key, b)?,
                FileKind::Course => cd.set_band(p.key, b)?,
            }
        }
    }
    Ok((vd.text(), cd.text()))
}

fn markdown(r: &CalibrationReport) -> String {
    let mut s = String::from("# Calibration against the source paper's Table 1\n\n");
    s.push_str("| parameter | file | key | initial | fitted | fitted against |\n|---|---|---|---|---|---|\n");
    for p in &r.parameters {
        s.push_str(&format!(
            "| {} | {:?} | `{}` | {:.4} | {:.4} | {} |\n",
            p.param.name, p.param.file, p.param.key, p.initial, p.fitted, p.param.against
        ));
    }
    s.push_str("\n| target km/h | W/O Vavg (paper) | with Vavg (paper) | W/O L/100 km (paper) | with L/100 km (paper) | Δ % (paper) |\n|---|---|---|---|---|---|\n");
    for row in &r.rows {
        let p = row.paper.as_ref();
        let f = |m: f64, q: Option<f64>| match q {
            Some(q) => format!("{m:.1} ({q:.1})"),
            None => format!("{m:.1}"),
        };
        s.push_str(&format!(
            "| {:.0} | {} | {} | {} | {} | {} |\n",
            row.target_kph,
            f(
                row.no_steer.avg_speed_kph,
                p.map(|p| p.no_steer.avg_speed_kph)
            ),
            f(row.steer.avg_speed_kph, p.map(|p| p.steer.avg_speed_kph)),
            f(
                row.no_steer.fuel_l_per_100km,
                p.map(|p| p.no_steer.fuel_l_per_100km)
            ),
            f(
                row.steer.fuel_l_per_100km,
                p.map(|p| p.steer.fuel_l_per_100km)
            ),
            f(row.steer_delta_pct, p.map(|p| p.steer_delta_pct)),
        ));
    }
    let e = &r.errors;
    s.push_str(&format!(
        "\nFitted columns: W/O-steer speed max error {:.2} %, with-steer speed {:.2} %, W/O-steer fuel {:.2} % (targets 2 %, 2 %, 3 %).\n\
         Predictions: with-steer fuel max error {:.2} % (limit 5 %), steering delta max error {:.2} points (limit 2).\n\
         Out-of-sample vehicle check: level top speed on dry paved road {:.1} km/h (FM 3-22.1: 61 km/h, limit ±3).\n\
         {} model evaluations in {:.1} s.\n",
        e.no_steer_speed_max_pct, e.steer_speed_max_pct, e.no_steer_fuel_max_pct, e.steer_fuel_max_pct, e.steer_delta_max_points, r.top_speed_kph, r.evaluations, r.wall_time_s
    ));
    s.push_str(&intervals_markdown(&r.intervals, &r.bands));
    s.push_str(&diagnosis_markdown(&r.diagnosis));
    s.push_str(
        "\nThe speed-loop gains were re-measured on the calibrated vehicle (relay tests, `pid-follower.toml` \
         in this folder): run the dynamic laps with `--driver` pointing at it.\n",
    );
    s
}

fn intervals_markdown(ivs: &[Interval], bands: &[Option<crate::bands::Parameter>]) -> String {
    let mut s = String::from(
        "\n## Intervals from the fit (src/calib/interval.rs)\n\n\
         | parameter | fitted | residual sd | dof | std error | 95 % interval | band written |\n\
         |---|---|---|---|---|---|---|\n",
    );
    let f = |x: Option<f64>| x.map_or("-".to_string(), |v| format!("{v:.4}"));
    for (iv, b) in ivs.iter().zip(bands) {
        let interval = match (iv.low, iv.high) {
            (Some(lo), Some(hi)) => format!("{lo:.4} .. {hi:.4}"),
            _ => format!("none: {}", iv.degenerate.as_deref().unwrap_or("-")),
        };
        let band = match b {
            Some(b) => format!("{:?} {:.4} .. {:.4}", b.distribution, b.low, b.high).to_lowercase(),
            None => "none".into(),
        };
        s.push_str(&format!(
            "| {} | {:.4} | {:.4} | {} | {} | {} | {} |\n",
            iv.parameter,
            iv.fitted,
            iv.residual_sd,
            iv.dof,
            f(iv.std_error),
            interval,
            band
        ));
    }
    s.push_str(
        "\nThe residuals are each block's relative errors against its Table 1 column; the Jacobian \
         is taken by central differences at the optimum. The interval is the fit's, not a \
         physical range: the parameters of the fuel block are correlated, and each interval is \
         its marginal.\n",
    );
    s
}

fn diagnosis_markdown(d: &Diagnosis) -> String {
    use crate::calib::diagnose::{Marginal, Shape};
    let m = |x: Option<Marginal>| match x {
        Some(x) => format!("{:.2} ({:.1}-{:.1} km/h)", x.l_per_km, x.from_kph, x.to_kph),
        None => "-".into(),
    };
    let steer = |s: &Shape| match s.steering_l_per_100km {
        Some(x) => format!("{x:.1}"),
        None => "-".into(),
    };
    let mut s = format!(
        "\n## Where the fit stops (src/calib/diagnose.rs)\n\n\
         | W/O-steer column, targets up to {MARGINAL_MAX_TARGET_KPH:.0} km/h | model | paper |\n|---|---|---|\n\
         | marginal fuel cost ΔF/ΔV at the low end, L/km | {} | {} |\n\
         | marginal fuel cost ΔF/ΔV at the high end, L/km | {} | {} |\n\
         | steering fuel where turns do not slow the vehicle, L/100 km | {} | {} |\n",
        m(d.model.marginal_low),
        m(d.paper.marginal_low),
        m(d.model.marginal_high),
        m(d.paper.marginal_high),
        steer(&d.model),
        steer(&d.paper)
    );
    s.push_str(
        "\nF is the fuel rate (L/h) at the average speed V. A constant marginal cost means F = a + b·V: the \
         accessory load sets `a`, c_rr0 and its slope set `b`. A marginal cost that rises with speed comes \
         from what grows faster than V: aero, the c_rr slope, and engine speed rising with power (friction \
         ∝ n², fan ∝ n³), which the fuel block does not hold. Where the model's rises and the paper's does not, \
         no value of the fuel block meets the whole column. The steering fuel is, to first order, eq. 8's \
         moment times the heading change per lap, the same at every speed: its ratio to the paper's is the \
         missing turning moment or turning.\n",
    );
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::Parser;

    fn args(extra: &[&str]) -> CalibrateArgs {
        #[derive(Parser)]
        struct Cli {
            #[command(flatten)]
            args: CalibrateArgs,
        }
        let mut argv = vec!["calibrate"];
        argv.extend_from_slice(extra);
        Cli::parse_from(argv).args
    }

    #[test]
    fn out_and_in_place_write_the_calibrated_files_where_they_belong() {
        let dir = tempfile::tempdir().unwrap();
        let vfile = dir.path().join("my-vehicle.toml");
        let cfile = dir.path().join("my-course.toml");
        std::fs::write(&vfile, "old vehicle").unwrap();
        std::fs::write(&cfile, "old course").unwrap();
        let out = dir.path().join("fit");
        let a = args(&[
            "--course-file",
            cfile.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--in-place",
        ]);
        let vehicle = VehicleSource {
            name: vfile.display().to_string(),
            text: "old vehicle".into(),
        };
        let inputs = Inputs {
            vehicle: (vehicle.name.clone(), vehicle.text.clone()),
            course: (cfile.display().to_string(), "old course".into()),
        };
        let d = Destinations::new(&vehicle, &a, &inputs).unwrap();
        let written = d.write_out("new vehicle", "new course").unwrap();
        assert_eq!(
            written,
            [
                out.join("my-vehicle.toml").display().to_string(),
                out.join("my-course.toml").display().to_string()
            ]
        );
        assert_eq!(d.out_vehicle(), out.join("my-vehicle.toml"));
        assert_eq!(std::fs::read_to_string(&vfile).unwrap(), "old vehicle");
        d.write_in_place("new vehicle", "new course").unwrap();
        for (p, t) in [
            (&vfile, "new vehicle"),
            (&cfile, "new course"),
            (&out.join("my-vehicle.toml"), "new vehicle"),
            (&out.join("my-course.toml"), "new course"),
        ] {
            assert_eq!(std::fs::read_to_string(p).unwrap(), t, "{}", p.display());
        }
        // without --in-place the inputs stay as they are
        let a = args(&["--out", out.to_str().unwrap()]);
        let d = Destinations::new(&vehicle, &a, &inputs).unwrap();
        assert_eq!(d.in_place, None);
        // the embedded defaults keep their repository names
        let embedded = VehicleSource::from_arg(None).unwrap();
        let inputs = Inputs {
            vehicle: (embedded.name.clone(), embedded.text.clone()),
            course: (MUNSON.0.to_string(), MUNSON.1.to_string()),
        };
        let d = Destinations::new(&embedded, &a, &inputs).unwrap();
        assert_eq!(
            (d.vehicle_name.as_str(), d.course_name.as_str()),
            ("bradley-m2a2.toml", "munson.toml")
        );
    }

    #[test]
    fn a_missing_in_place_file_is_an_error_before_the_fit() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("gone.toml");
        let a = args(&["--course-file", missing.to_str().unwrap(), "--in-place"]);
        let vehicle = VehicleSource::from_arg(None).unwrap();
        let inputs = Inputs {
            vehicle: (vehicle.name.clone(), vehicle.text.clone()),
            course: (missing.display().to_string(), String::new()),
        };
        let e = Destinations::new(&vehicle, &a, &inputs)
            .unwrap_err()
            .to_string();
        assert!(e.contains("--in-place") && e.contains("gone.toml"), "{e}");
    }

    #[test]
    fn the_note_names_the_prior_file_and_carries_the_source_tag() {
        for p in &PARAMS {
            let c = comment(p, "calibration/prior.toml");
            assert!(
                c.starts_with("calibrated: against Table 1")
                    && c.contains(&cite(p.tag))
                    && c.ends_with("; prior: calibration/prior.toml"),
                "{c}"
            );
        }
    }
}
