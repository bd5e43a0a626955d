//! `tracksim drive`: drive a course yourself at real time.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

use clap::Args;
use drivers::interactive::script::ScriptedInput;
use drivers::interactive::InputSource;
use drivers::{Controls, InteractiveDriver, InteractiveParams};

use super::course_arg::CourseArgs;
use super::record_run::{course_geometry, RunRecorder};
use super::{print_json, VehicleSource};
use crate::drive::log::{InputLog, LoggedDriver};
use crate::drive::recorders::{OffsetRecorder, TeeRecorder, TimelineOffset};
use crate::drive::session::{Session, SessionEnd, SessionReport};
use crate::drive::terminal::{KeyboardInput, Terminal};
use crate::record::{NullRecorder, Recorder, RerunOptions, RerunRecorder};
use crate::sim::lap::LapOptions;
use crate::vehicle::model::Vehicle;

/// Where the driver's input comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum InputChoice {
    /// The terminal's keyboard.
    Keyboard,
    /// The first attached gamepad (the keyboard still pauses, resets and quits).
    Gamepad,
    /// Timed key presses from a script file.
    Script(PathBuf),
}

/// Parses `keyboard`, `gamepad` or `script:FILE`.
fn parse_input(s: &str) -> Result<InputChoice, String> {
    match s {
        "keyboard" => Ok(InputChoice::Keyboard),
        "gamepad" => Ok(InputChoice::Gamepad),
        _ => match s.strip_prefix("script:") {
            Some(p) if !p.is_empty() => Ok(InputChoice::Script(PathBuf::from(p))),
            _ => Err(format!(
                "`{s}` is not an input: expected keyboard, gamepad or script:FILE"
            )),
        },
    }
}

/// Options of `tracksim drive`.
#[derive(Debug, Clone, Args)]
pub struct DriveArgs {
    /// The course and the direction round it; the run starts at rest on the start line and ends
    /// after one lap (at the end of an open course) or when you quit.
    #[command(flatten)]
    pub course: CourseArgs,
    /// Input: `keyboard` (the terminal; arrows or WASD), `gamepad` (right trigger throttle, left
    /// trigger brake, left stick yoke; the keyboard still pauses and quits) or `script:FILE`
    /// (timed key presses in simulated seconds, no terminal needed; see docs/drive.md).
    #[arg(long, default_value = "keyboard", value_parser = parse_input, value_name = "keyboard|gamepad|script:FILE")]
    pub input: InputChoice,
    /// Stream every signal live to a running Rerun viewer at this gRPC URL (default: the Rerun
    /// default, rerun+http://127.0.0.1:9876/proxy; start a viewer with `rerun`).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = crate::record::DEFAULT_VIEWER_URL)]
    pub connect: Option<String>,
    /// Also (or instead) write the recording to this Rerun file (.rrd).
    #[arg(long, value_name = "FILE")]
    pub rrd: Option<PathBuf>,
    /// Write every driver input with its simulated time to this CSV (`time_s,throttle,brake,
    /// steer`; units s, 0-1, 0-1, -1 right to +1 left), which `tracksim lap --replay` re-drives.
    #[arg(long, value_name = "FILE")]
    pub log: Option<PathBuf>,
    /// Recording rate, Hz.
    #[arg(long, default_value_t = crate::record::DEFAULT_RECORD_RATE_HZ, value_name = "HZ")]
    pub record_hz: f64,
    /// Print one JSON object at the end instead of the table.
    #[arg(long)]
    pub json: bool,
}

/// Quits at the next driver update on SIGINT, SIGTERM or SIGHUP (in raw mode Ctrl-C is a key).
fn quit_on_signals() -> anyhow::Result<Arc<AtomicBool>> {
    let flag = Arc::new(AtomicBool::new(false));
    #[cfg(unix)]
    for sig in [
        signal_hook::consts::SIGINT,
        signal_hook::consts::SIGTERM,
        signal_hook::consts::SIGHUP,
    ] {
        signal_hook::flag::register(sig, Arc::clone(&flag))?;
    }
    Ok(flag)
}

/// The recording: a live viewer, a file, both, or none.
fn open_recorder(args: &DriveArgs) -> anyhow::Result<Box<dyn Recorder>> {
    let live = match &args.connect {
        Some(url) => {
            Some(Box::new(RerunRecorder::connect(url, RerunOptions::live())?) as Box<dyn Recorder>)
        }
        None => None,
    };
    let file = match &args.rrd {
        Some(p) => Some(
            Box::new(RerunRecorder::to_file(p.clone(), RerunOptions::default())?)
                as Box<dyn Recorder>,
        ),
        None => None,
    };
    Ok(match (live, file) {
        (Some(a), Some(b)) => Box::new(TeeRecorder { a, b }),
        (Some(a), None) | (None, Some(a)) => a,
        (None, None) => Box::new(NullRecorder),
    })
}

/// Runs the command.
pub fn run(vehicle: &VehicleSource, args: &DriveArgs) -> anyhow::Result<()> {
    let v = Vehicle::load(&vehicle.name, &vehicle.text)?;
    let course = args.course.load()?;
    let mut sources: Vec<Box<dyn InputSource>> = Vec::new();
    let mut gamepad_name = None;
    let interactive =
        match &args.input {
            InputChoice::Script(p) => {
                let text = std::fs::read_to_string(p).map_err(|e| {
                    anyhow::anyhow!("{}: cannot read the input script: {e}", p.display())
                })?;
                sources.push(Box::new(ScriptedInput::parse(
                    &text,
                    &p.display().to_string(),
                )?));
                false
            }
            InputChoice::Keyboard | InputChoice::Gamepad => {
                if !(std::io::stdin().is_terminal() && std::io::stdout().is_terminal()) {
                    anyhow::bail!(
                    "--input {} needs a terminal on stdin and stdout for the keys and the panel; \
                     use --input script:FILE to drive without one",
                    if args.input == InputChoice::Keyboard { "keyboard" } else { "gamepad" }
                );
                }
                if args.input == InputChoice::Gamepad {
                    gamepad_name = Some(open_gamepad(&mut sources)?);
                }
                sources.push(Box::new(KeyboardInput));
                true
            }
        };
    let log = args.log.as_deref().map(InputLog::create).transpose()?;
    let lap = LapOptions::default();
    let offset = TimelineOffset::default();
    let recorder = RunRecorder::with_recorder(
        Box::new(OffsetRecorder {
            inner: open_recorder(args)?,
            offset: offset.clone(),
        }),
        args.record_hz,
        &v,
        &format!("{} drive", course.name()),
        &course_geometry(&course),
        course.is_closed(),
        lap.dt_s,
    )?;
    let quit = quit_on_signals()?;
    let terminal = if interactive {
        Some(Terminal::enter()?)
    } else {
        None
    };
    let mut session = Session {
        vehicle: &v,
        course: &course,
        driver: LoggedDriver {
            inner: InteractiveDriver::new(InteractiveParams::default()),
            log,
            last: Controls::default(),
        },
        sources,
        terminal,
        recorder,
        offset,
        quit,
        lap,
    };
    let wall = std::time::Instant::now();
    let result = session.run();
    let wall_s = wall.elapsed().as_secs_f64();
    // Terminal first, so every message below reaches a working terminal.
    drop(session.terminal.take());
    let Session {
        driver, recorder, ..
    } = session;
    let written = recorder.finish();
    let end_s = result.as_ref().map_or(f64::NAN, |r| r.lap.sim_time_s);
    let logged = driver
        .log
        .map(|l| {
            l.finish(if end_s.is_finite() {
                end_s
            } else {
                f64::NEG_INFINITY
            })
        })
        .transpose();
    let mut rep = result?;
    let written = written?;
    let logged = logged?;
    rep.lap.wall_time_s = wall_s;
    if args.json {
        return print_json(&rep);
    }
    print_report(&rep, gamepad_name.as_deref());
    if let Some((path, rows)) = logged {
        println!("  input log: {} ({rows} rows)", path.display());
    }
    if let Some(url) = &args.connect {
        println!("  streamed to the viewer at {url}");
    }
    if !written.is_empty() {
        println!("  recorded: {written}");
    }
    Ok(())
}

#[cfg(feature = "gamepad")]
fn open_gamepad(sources: &mut Vec<Box<dyn InputSource>>) -> anyhow::Result<String> {
    let (g, name) = crate::drive::gamepad::GamepadInput::open()?;
    sources.push(Box::new(g));
    Ok(name)
}

#[cfg(not(feature = "gamepad"))]
fn open_gamepad(_sources: &mut Vec<Box<dyn InputSource>>) -> anyhow::Result<String> {
    anyhow::bail!("--input gamepad: this tracksim was built without the `gamepad` feature")
}

fn print_report(r: &SessionReport, gamepad: Option<&str>) {
    let l = &r.lap;
    println!(
        "Drive on {}: {} after {} attempt(s){}",
        l.course,
        match r.ended {
            SessionEnd::Finished => "finished",
            SessionEnd::Quit => "quit",
        },
        r.attempts,
        gamepad.map_or(String::new(), |g| format!(", gamepad {g}"))
    );
    println!(
        "  distance {:.0} m in {:.1} s (average {:.2} km/h); fuel {:.3} L = {:.1} L/100 km",
        l.distance_m, l.sim_time_s, l.avg_speed_kph, l.fuel_l, l.fuel_l_per_100km
    );
    println!(
        "  cross-track RMS {:.2} m, max {:.2} m; end pose x {:.2} m, y {:.2} m, heading {:.4} rad",
        l.cross_track_rms_m,
        l.cross_track_max_m,
        l.end_pose.x_m,
        l.end_pose.y_m,
        l.end_pose.heading_rad
    );
    let p = &r.pacing;
    println!(
        "  pacing over {} driver updates: |lateness| median {:.2} ms, p99 {:.2} ms, max {:.2} ms; {} over {} ms",
        p.updates, p.median_ms, p.p99_ms, p.max_ms, p.over_target, p.target_ms
    );
}
