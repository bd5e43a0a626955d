//! Attaching a recorder to a run from the command line: `--rrd FILE` (a Rerun recording),
//! `--connect [URL]` (stream to a running viewer), `--csv FILE`, or nothing (null recorder).

use std::path::PathBuf;

use drivers::DriverTelemetry;

use crate::course::Course;
use crate::record::{
    CsvRecorder, Decimator, EventLevel, Footprint, NullRecorder, Pose2, RecordSummary, Recorder,
    RerunOptions, RerunRecorder, RunMeta,
};
use crate::sim::plant::StepSignals;
use crate::sim::run::Simulation;
use crate::sim::signals::{fill_row, plant_signal_set, N_SIGNALS};
use crate::sim::state::idx;
use crate::vehicle::model::Vehicle;

/// A course's samples as (east, north, elevation) points, m: the geometry a recording shows.
pub fn course_geometry(course: &Course) -> Vec<[f64; 3]> {
    (0..course.sample_count())
        .map(|i| [course.x_m()[i], course.y_m()[i], course.z_m()[i]])
        .collect()
}

/// Where a run's signals go.
#[derive(Debug, Clone, Default)]
pub struct RecordTarget {
    /// A `.rrd` file.
    pub rrd: Option<PathBuf>,
    /// A running viewer's URL.
    pub connect: Option<String>,
    /// A CSV file.
    pub csv: Option<PathBuf>,
    /// Recording rate, Hz.
    pub rate_hz: f64,
}

/// A recorder with its decimator and row buffer, fed step by step.
pub struct RunRecorder {
    rec: Box<dyn Recorder>,
    dec: Decimator,
    k: u64,
    row: [f64; N_SIGNALS],
    density: f64,
    last_range: Option<usize>,
    /// The recorder drops everything (the null recorder): steps are not assembled into rows.
    discards: bool,
}

impl RunRecorder {
    /// Opens the target and writes the static parts (signal names, course, hull footprint).
    pub fn open(
        target: &RecordTarget,
        vehicle: &Vehicle,
        run_name: &str,
        course: &[[f64; 3]],
        closed: bool,
        dt_s: f64,
    ) -> anyhow::Result<Self> {
        let rec: Box<dyn Recorder> = if let Some(p) = &target.rrd {
            Box::new(RerunRecorder::to_file(p.clone(), RerunOptions::default())?)
        } else if let Some(url) = &target.connect {
            Box::new(RerunRecorder::connect(url, RerunOptions::live())?)
        } else if let Some(p) = &target.csv {
            Box::new(CsvRecorder::create(p.clone())?)
        } else {
            Box::new(NullRecorder)
        };
        Self::with_recorder(rec, target.rate_hz, vehicle, run_name, course, closed, dt_s)
    }

    /// Like [`RunRecorder::open`] with a recorder made by the caller (e.g. an in-memory Rerun
    /// recording of one of several parallel laps) and a recording rate in Hz.
    pub fn with_recorder(
        mut rec: Box<dyn Recorder>,
        rate_hz: f64,
        vehicle: &Vehicle,
        run_name: &str,
        course: &[[f64; 3]],
        closed: bool,
        dt_s: f64,
    ) -> anyhow::Result<Self> {
        rec.begin(&RunMeta {
            run_name,
            signals: plant_signal_set(),
            course,
            course_closed: closed,
            footprint: Footprint {
                length_m: vehicle.hull.length_m,
                width_m: vehicle.hull.width_m,
                height_m: vehicle.hull.height_m,
            },
        })?;
        Ok(Self {
            dec: Decimator::new(dt_s, rate_hz)?,
            k: 0,
            row: [0.0; N_SIGNALS],
            density: vehicle.engine.fuel_density_kg_per_l(),
            last_range: None,
            discards: rec.discards_everything(),
            rec,
        })
    }

    /// Records one step (decimated) and the events it carries (range shifts).
    pub fn step(&mut self, sim: &Simulation<'_>, s: &StepSignals, d: &DriverTelemetry, z_m: f64) {
        self.step_with(sim, s, d, || z_m)
    }

    /// [`RunRecorder::step`] on `course`: the hull's elevation is looked up at the driver's
    /// station only for the steps the decimator records.
    #[inline] // every step: for the null recorder only the count below, in the caller
    pub fn step_on(
        &mut self,
        sim: &Simulation<'_>,
        s: &StepSignals,
        d: &DriverTelemetry,
        course: &Course,
    ) {
        if self.discards {
            self.k += 1;
            return;
        }
        self.step_with(sim, s, d, || {
            if d.station_m.is_finite() {
                drivers::PathPreview::point_at(course, d.station_m).z_m
            } else {
                0.0
            }
        })
    }

    /// [`RunRecorder::step`] with the elevation computed by `z_m` only when the step is recorded.
    fn step_with(
        &mut self,
        sim: &Simulation<'_>,
        s: &StepSignals,
        d: &DriverTelemetry,
        z_m: impl FnOnce() -> f64,
    ) {
        if self.discards {
            self.k += 1;
            return;
        }
        let t = sim.state.t;
        if self.last_range.is_some_and(|r| r != s.range) {
            let name = &sim.plant.vehicle.transmission.network.ranges[s.range].name;
            self.rec.event(
                t,
                EventLevel::Info,
                &format!("range shift to {name} at {:.1} km/h", s.speed_mps * 3.6),
            );
        }
        self.last_range = Some(s.range);
        if s.adhesion_exceeded && self.dec.records(self.k) {
            self.rec
                .event(t, EventLevel::Warn, "a track force exceeds adhesion");
        }
        if self.dec.records(self.k) {
            fill_row(s, &sim.state, d, self.density, &mut self.row);
            let y = &sim.state.y;
            self.rec.record(
                t,
                y[idx::DISTANCE],
                Pose2 {
                    x: y[idx::X],
                    y: y[idx::Y],
                    z: z_m(),
                    heading: y[idx::HEADING],
                },
                &self.row,
            );
        }
        self.k += 1;
    }

    /// Records an event.
    pub fn event(&mut self, t: f64, level: EventLevel, text: &str) {
        self.rec.event(t, level, text);
    }

    /// Records a per-metre profile on the distance timeline (see [`Recorder::profile`]).
    pub fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> anyhow::Result<()> {
        Ok(self.rec.profile(name, distance_m, series)?)
    }

    /// Flushes and closes; returns a description of what was written.
    pub fn finish(self) -> anyhow::Result<String> {
        Ok(describe(&self.rec.finish()?))
    }

    /// Closes the recording of a run that ended with `result`: on success the files are put
    /// in place ([`RunRecorder::finish`]); on failure the error is recorded as an event, the
    /// files stay under their partial names (earlier files of the final names untouched) and
    /// the run's error says where its recording is.
    pub fn finish_run<T>(mut self, result: anyhow::Result<T>) -> anyhow::Result<(T, String)> {
        match result {
            Ok(v) => Ok((v, self.finish()?)),
            Err(e) => {
                self.event(f64::NAN, EventLevel::Error, &e.to_string());
                match self.rec.finish_failed() {
                    Ok(s) if !s.files.is_empty() => Err(anyhow::anyhow!(
                        "{e:#}\n  the run's recording so far is in {} (earlier files of the \
                         final names were left as they were)",
                        describe(&s)
                    )),
                    Ok(_) => Err(e),
                    Err(rec_err) => Err(anyhow::anyhow!(
                        "{e:#}\n  the recording also failed: {rec_err}"
                    )),
                }
            }
        }
    }
}

/// The files of a summary, comma-separated.
fn describe(s: &RecordSummary) -> String {
    s.files
        .iter()
        .map(|f| f.display().to_string())
        .collect::<Vec<_>>()
        .join(", ")
}
