//! The [`Recorder`] trait a run talks to, the data it passes, and the [`NullRecorder`].
//!
//! The recorder is attached to a run, not built into the model (argmin's observers): the runner
//! calls [`Recorder::begin`] once, [`Recorder::record`] for every decimated step, and
//! [`Recorder::finish`] at the end (also after a diagnosed blow-up, so the recording is flushed).

use std::path::PathBuf;

use super::{RecordError, SignalSet};

/// Planar pose of the hull with its elevation, ground frame east-north-up.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose2 {
    /// East, m.
    pub x: f64,
    /// North, m.
    pub y: f64,
    /// Elevation of the ground under the hull, m.
    pub z: f64,
    /// Heading, rad, counter-clockwise from east (the drivers crate's convention).
    pub heading: f64,
}

/// Hull size for the drawn footprint and 3-D box.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Footprint {
    /// Hull length, m.
    pub length_m: f64,
    /// Hull width over the tracks, m.
    pub width_m: f64,
    /// Hull height (3-D box only), m.
    pub height_m: f64,
}

/// What a recorder needs to know before the first sample.
#[derive(Debug, Clone, Copy)]
pub struct RunMeta<'a> {
    /// Run name shown in the viewer's recording list, e.g. `"munson-lap pid"`.
    pub run_name: &'a str,
    /// The signals; each sample row has one value per signal in this order.
    pub signals: SignalSet,
    /// Course centreline as `[east m, north m, elevation m]` points (may be empty).
    pub course: &'a [[f64; 3]],
    /// True when the course is a closed loop (the last point joins the first).
    pub course_closed: bool,
    /// Hull size.
    pub footprint: Footprint,
}

/// Severity of an [`Recorder::event`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EventLevel {
    /// Detail for debugging.
    Debug,
    /// A normal occurrence: a range shift, a lap start.
    Info,
    /// Something to look at: adhesion limit reached, driver saturated.
    Warn,
    /// A run-ending diagnosis: NaN, stall.
    Error,
}

impl EventLevel {
    /// The level string Rerun's text log understands (`"INFO"` etc.), also used in CSV.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Debug => "DEBUG",
            Self::Info => "INFO",
            Self::Warn => "WARN",
            Self::Error => "ERROR",
        }
    }
}

/// What a finished recording holds.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RecordSummary {
    /// Sample rows recorded.
    pub rows: u64,
    /// Events recorded.
    pub events: u64,
    /// Profiles recorded.
    pub profiles: u64,
    /// Files written (empty for the null recorder and a live viewer).
    pub files: Vec<PathBuf>,
    /// Total size of those files after the final flush, bytes.
    pub bytes: u64,
}

impl RecordSummary {
    /// Sets `bytes` to the total size of `files` as they are on disk now.
    pub fn measure_file_sizes(&mut self) {
        self.bytes = self
            .files
            .iter()
            .filter_map(|p| std::fs::metadata(p).ok())
            .map(|m| m.len())
            .sum();
    }
}

/// A sink for the signals of one run. Object safe, so a runner holds a `Box<dyn Recorder>`.
pub trait Recorder: Send {
    /// Starts the recording: validates the signal set and writes the static parts (names,
    /// styling, course geometry, layout). Call once, before any sample.
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError>;

    /// Records one decimated sample: `values` holds one value per signal of the set given to
    /// `begin`. Must not allocate (implementations write into preallocated buffers). A failure
    /// here (short row, dead writer) is latched and returned by [`Recorder::finish`].
    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]);

    /// Records a discrete event (range shift, adhesion warning, diagnosis) at `time_s`.
    fn event(&mut self, time_s: f64, level: EventLevel, text: &str);

    /// Records a per-metre profile on the distance timeline only (the quasi-dynamic method's
    /// speed and fuel-rate profile). Each series is `(entity, values)` with one value per
    /// `distance_m` point; keyed by a signal's entity it overlays that signal's plot.
    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError>;

    /// Flushes everything, joins background work, puts the finished files in place (over any
    /// earlier ones, see [`crate::files`]) and reports what was written.
    fn finish(self: Box<Self>) -> Result<RecordSummary, RecordError>;

    /// Like [`Recorder::finish`] for a run that failed: everything is flushed, but files stay
    /// under their partial names and earlier files of the final names are left as they were.
    /// The summary lists the partial files. Recorders without files finish as usual.
    fn finish_failed(self: Box<Self>) -> Result<RecordSummary, RecordError> {
        self.finish()
    }

    /// True when samples and events are dropped unseen (the null recorder): a runner may then
    /// skip assembling them.
    fn discards_everything(&self) -> bool {
        false
    }
}

/// A recorder that records nothing, at no cost; for batch runs and benchmarks.
#[derive(Debug, Clone, Copy, Default)]
pub struct NullRecorder;

impl Recorder for NullRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        meta.signals.validate()
    }

    #[inline]
    fn record(&mut self, _time_s: f64, _distance_m: f64, _pose: Pose2, _values: &[f64]) {}

    fn event(&mut self, _time_s: f64, _level: EventLevel, _text: &str) {}

    fn profile(
        &mut self,
        _name: &str,
        _distance_m: &[f64],
        _series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        Ok(())
    }

    fn finish(self: Box<Self>) -> Result<RecordSummary, RecordError> {
        Ok(RecordSummary::default())
    }

    fn discards_everything(&self) -> bool {
        true
    }
}

/// Checks a profile's series lengths against its distance points.
pub(crate) fn check_profile(
    name: &str,
    distance_m: &[f64],
    series: &[(&str, &[f64])],
) -> Result<(), RecordError> {
    for (entity, values) in series {
        if values.len() != distance_m.len() {
            return Err(RecordError::ProfileLength {
                name: name.to_owned(),
                series: (*entity).to_owned(),
                expected: distance_m.len(),
                got: values.len(),
            });
        }
    }
    Ok(())
}
