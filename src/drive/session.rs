//! One `tracksim drive` session: the interactive driver on a course, paced to the wall clock,
//! with input polled and the heads-up panel drawn at the driver rate, until the lap is done or
//! the person quits.
//!
//! The run is an ordinary lap run ([`run_lap_with`]) from rest on the start line; at each driver
//! update, before the driver acts, the session sleeps until the wall clock reaches the update's
//! simulated time, polls its input sources, hands the events to the driver and carries out
//! pause, reset and quit. Pausing stops simulated time (the pacer starts afresh on resume); a
//! reset ends the run and starts a new one from the start line at rest (the recording's
//! timeline goes on, the input log starts again); quitting ends the run where it is, and the
//! report covers the run so far.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use drivers::interactive::{InputEvent, InputSource, SessionCommand};
use drivers::{Driver, InteractiveDriver};
use serde::Serialize;

use super::hud::{hud_lines, HudState};
use super::log::LoggedDriver;
use super::pacing::{PaceMonitor, PacingReport};
use super::recorders::TimelineOffset;
use super::terminal::Terminal;
use crate::cli::record_run::RunRecorder;
use crate::course::Course;
use crate::record::EventLevel;
use crate::sim::lap::{run_lap_with, LapFlow, LapOptions, LapPlan, LapReport, LapUpdate};
use crate::sim::run::Simulation;
use crate::sim::state::idx;
use crate::units::{mps_to_kph, radps_to_rpm};
use crate::vehicle::model::Vehicle;

/// How often the panel is redrawn (estimate: 10 Hz reads as live to a person and keeps the
/// terminal's share of the driver loop small).
const HUD_PERIOD: Duration = Duration::from_millis(100);

/// How long a paused session waits for input before it looks at the quit flag again
/// (estimate: short enough that a signal ends a paused session at once).
const PAUSE_POLL: Duration = Duration::from_millis(50);

/// How a session ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum SessionEnd {
    /// The course (one lap of a loop) was covered.
    Finished,
    /// The person quit (a key, a button, the script, or a signal).
    Quit,
}

/// What a session reports: the lap report of the last run (since the last reset) and the
/// session's own figures.
#[derive(Debug, Clone, Serialize)]
pub struct SessionReport {
    /// The run since the last reset, as `tracksim lap` reports a lap.
    #[serde(flatten)]
    pub lap: LapReport,
    /// Runs started (1 + resets).
    pub attempts: usize,
    /// How the session ended.
    pub ended: SessionEnd,
    /// How well the driver updates kept to the wall clock (all runs).
    pub pacing: PacingReport,
}

/// Everything a session needs.
pub struct Session<'a> {
    /// The vehicle.
    pub vehicle: &'a Vehicle,
    /// The course.
    pub course: &'a Course,
    /// The driver, with the input log it writes.
    pub driver: LoggedDriver<InteractiveDriver>,
    /// Where input comes from.
    pub sources: Vec<Box<dyn InputSource>>,
    /// The terminal, when the panel is shown.
    pub terminal: Option<Terminal>,
    /// The recording.
    pub recorder: RunRecorder,
    /// The recording's timeline offset (advanced at a reset).
    pub offset: TimelineOffset,
    /// Set by a signal handler: quit at the next driver update.
    pub quit: Arc<AtomicBool>,
    /// Lap settings (integration step).
    pub lap: LapOptions,
}

/// What to do after a run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Next {
    Finished,
    Quit,
    Reset,
}

/// The input and panel side of a session, borrowed by the per-update hook.
struct Console<'s> {
    sources: &'s mut Vec<Box<dyn InputSource>>,
    terminal: &'s mut Option<Terminal>,
    quit: &'s AtomicBool,
    events: Vec<InputEvent>,
    hud: HudState,
    last_draw: Option<Instant>,
    error: Option<std::io::Error>,
}

impl Console<'_> {
    /// Polls (or, with `wait`, waits for) input and applies it; returns a command that ends
    /// the run, and toggles `paused`.
    fn handle_input(
        &mut self,
        t: f64,
        driver: &mut InteractiveDriver,
        paused: &mut bool,
        wait: Option<Duration>,
    ) -> Option<Next> {
        self.events.clear();
        for s in self.sources.iter_mut() {
            let r = match wait {
                Some(d) => s.wait(t, d, &mut self.events),
                None => s.poll(t, &mut self.events),
            };
            if let Err(e) = r {
                self.error.get_or_insert(e);
                return Some(Next::Quit);
            }
        }
        for &ev in &self.events {
            match driver.apply(ev) {
                Some(SessionCommand::Pause) => *paused = !*paused,
                Some(SessionCommand::Reset) => return Some(Next::Reset),
                Some(SessionCommand::Quit) => return Some(Next::Quit),
                None => {}
            }
        }
        if self.quit.load(Ordering::Relaxed) {
            return Some(Next::Quit);
        }
        None
    }

    /// Redraws the panel if one is shown and it is due (or `now`).
    fn draw(&mut self, now: bool) {
        let Some(term) = self.terminal.as_mut() else {
            return;
        };
        if !now && self.last_draw.is_some_and(|t| t.elapsed() < HUD_PERIOD) {
            return;
        }
        self.last_draw = Some(Instant::now());
        if let Err(e) = term.draw(&hud_lines(&self.hud)) {
            self.error.get_or_insert(e);
        }
    }
}

/// The panel's view of the simulation.
fn fill_hud(hud: &mut HudState, sim: &Simulation<'_>, u: &LapUpdate<'_, '_>) {
    let v = sim.plant.vehicle;
    let y = &sim.state.y;
    hud.time_s = sim.state.t;
    hud.speed_kph = mps_to_kph(sim.observation(None).speed_mps);
    hud.engine_rpm = radps_to_rpm(y[idx::ENGINE]);
    let range = v.schedule.ratio(sim.controller.slot).range;
    hud.range.clear();
    hud.range
        .push_str(&v.transmission.network.ranges[range].name);
    hud.fuel_l = y[idx::FUEL] / v.engine.fuel_density_kg_per_l();
    hud.cross_track_m = u.projection.lateral_m;
    hud.progress_m = u.progress_m;
    hud.lap_m = u.plan.measure_len_m;
}

impl Session<'_> {
    /// Runs the session to its end; the recording and the log are finished by the caller.
    pub fn run(&mut self) -> anyhow::Result<SessionReport> {
        let plan = LapPlan::from_start(self.course, 1);
        let mut monitor = PaceMonitor::new(0.0);
        let mut console = Console {
            sources: &mut self.sources,
            terminal: &mut self.terminal,
            quit: &self.quit,
            events: Vec::with_capacity(64),
            hud: HudState {
                course: self.course.name().to_string(),
                attempt: 1,
                ..HudState::default()
            },
            last_draw: None,
            error: None,
        };
        let course = self.course;
        let rec = &mut self.recorder;
        let mut attempts = 1;
        loop {
            let mut next = Next::Finished;
            let mut paused = false;
            let mut odometer_m = 0.0;
            monitor.rebase(0.0);
            let result = run_lap_with(
                self.vehicle,
                course,
                &mut self.driver,
                &plan,
                &self.lap,
                &mut |sim, s, d| rec.step_on(sim, s, d, course),
                &mut |u: &LapUpdate<'_, '_>, drv: &mut LoggedDriver<InteractiveDriver>| {
                    let t = u.sim.state.t;
                    odometer_m = u.sim.state.y[idx::DISTANCE];
                    console.hud.late_ms = monitor.pace(t);
                    if let Some(n) = console.handle_input(t, &mut drv.inner, &mut paused, None) {
                        next = n;
                        return LapFlow::Stop;
                    }
                    fill_hud(&mut console.hud, u.sim, u);
                    console.hud.controls = drv.last;
                    console.hud.target = drv.inner.target();
                    if paused {
                        while paused {
                            console.hud.paused = true;
                            console.draw(true);
                            let wait = console.terminal.is_some().then_some(PAUSE_POLL);
                            if let Some(n) =
                                console.handle_input(t, &mut drv.inner, &mut paused, wait)
                            {
                                next = n;
                                return LapFlow::Stop;
                            }
                            console.hud.target = drv.inner.target();
                        }
                        console.hud.paused = false;
                        monitor.rebase(t);
                    }
                    console.draw(false);
                    LapFlow::Continue
                },
            );
            if let Some(e) = console.error.take() {
                return Err(anyhow::anyhow!("terminal input failed: {e}"));
            }
            let rep = match result {
                Ok(rep) => rep,
                Err(e) => {
                    let text = e.to_string();
                    rec.event(f64::NAN, EventLevel::Error, &text);
                    // With a person at the panel, offer a fresh start instead of ending.
                    if console.terminal.is_none() {
                        return Err(e.into());
                    }
                    console.hud.message = Some(format!(
                        "{text}\npress r to start again from the start line, q to quit"
                    ));
                    let mut paused = true;
                    let mut choice = None;
                    while choice.is_none() {
                        console.draw(true);
                        choice = console.handle_input(
                            console.hud.time_s,
                            &mut self.driver.inner,
                            &mut paused,
                            Some(PAUSE_POLL),
                        );
                    }
                    console.hud.message = None;
                    if choice != Some(Next::Reset) {
                        return Err(e.into());
                    }
                    offset_attempt(&self.offset, console.hud.time_s, odometer_m);
                    attempts += 1;
                    console.hud.attempt = attempts;
                    self.driver.reset();
                    continue;
                }
            };
            match next {
                Next::Reset => {
                    rec.event(rep.sim_time_s, EventLevel::Info, "reset to the start line");
                    offset_attempt(&self.offset, rep.sim_time_s, odometer_m);
                    attempts += 1;
                    console.hud.attempt = attempts;
                    self.driver.reset();
                }
                Next::Quit | Next::Finished => {
                    console.draw(true);
                    return Ok(SessionReport {
                        lap: rep,
                        attempts,
                        ended: if next == Next::Quit {
                            SessionEnd::Quit
                        } else {
                            SessionEnd::Finished
                        },
                        pacing: monitor.report(),
                    });
                }
            }
        }
    }
}

/// Moves the recording's timelines past the run that just ended.
fn offset_attempt(offset: &TimelineOffset, time_s: f64, distance_m: f64) {
    offset.advance(time_s, distance_m);
}
