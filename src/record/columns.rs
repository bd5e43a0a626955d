//! [`ColumnRecorder`]: a run's samples kept in memory as one column per signal, for callers that
//! analyse the signals in the same process (the Python package hands the columns to Arrow).
//!
//! The columns hold what a `.rrd` or CSV recording of the same run holds, sample for sample: the
//! simulated time, the course distance, the ground elevation under the hull (the pose's `z`),
//! one column per signal of the set in set order, and the events.

use std::sync::{Arc, Mutex};

use super::recorder::check_profile;
use super::{EventLevel, Pose2, RecordError, RecordSummary, Recorder, RunMeta, Signal};

/// Rows reserved before the first sample: 10 minutes at 50 Hz, so a typical lap never regrows
/// its columns (longer runs regrow them, amortised, as any `Vec`).
const RESERVED_ROWS: usize = 30_000;

/// One recorded event.
#[derive(Debug, Clone, PartialEq)]
pub struct RecordedEvent {
    /// Simulated time, s (NaN for an event of the run as a whole, such as a diagnosis).
    pub time_s: f64,
    /// Severity.
    pub level: EventLevel,
    /// What happened.
    pub text: String,
}

/// A finished in-memory recording: columns of equal length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Columns {
    /// The signals, in column order of [`Columns::values`].
    pub signals: &'static [Signal],
    /// Simulated time of each row, s.
    pub time_s: Vec<f64>,
    /// Course distance driven at each row, m.
    pub distance_m: Vec<f64>,
    /// Ground elevation under the hull at each row, m.
    pub elevation_m: Vec<f64>,
    /// One column per signal, in the units of [`Signal::unit`].
    pub values: Vec<Vec<f64>>,
    /// Events in the order recorded.
    pub events: Vec<RecordedEvent>,
}

impl Columns {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.time_s.len()
    }
}

/// Where a [`ColumnRecorder`] leaves its columns at [`Recorder::finish`].
pub type ColumnsHandle = Arc<Mutex<Option<Columns>>>;

/// A recorder that keeps every sample in memory, column by column.
#[derive(Debug)]
pub struct ColumnRecorder {
    columns: Columns,
    handle: ColumnsHandle,
    error: Option<RecordError>,
}

impl ColumnRecorder {
    /// A recorder and the handle its columns are left in when it finishes.
    pub fn new() -> (Self, ColumnsHandle) {
        let handle: ColumnsHandle = Arc::new(Mutex::new(None));
        (
            Self {
                columns: Columns::default(),
                handle: Arc::clone(&handle),
                error: None,
            },
            handle,
        )
    }
}

impl Recorder for ColumnRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        meta.signals.validate()?;
        let c = &mut self.columns;
        c.signals = meta.signals.signals();
        c.time_s = Vec::with_capacity(RESERVED_ROWS);
        c.distance_m = Vec::with_capacity(RESERVED_ROWS);
        c.elevation_m = Vec::with_capacity(RESERVED_ROWS);
        c.values = (0..c.signals.len())
            .map(|_| Vec::with_capacity(RESERVED_ROWS))
            .collect();
        Ok(())
    }

    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        let c = &mut self.columns;
        if values.len() != c.values.len() {
            if self.error.is_none() {
                self.error = Some(RecordError::RowLength {
                    time_s,
                    expected: c.values.len(),
                    got: values.len(),
                });
            }
            return;
        }
        c.time_s.push(time_s);
        c.distance_m.push(distance_m);
        c.elevation_m.push(pose.z);
        for (col, v) in c.values.iter_mut().zip(values) {
            col.push(*v);
        }
    }

    fn event(&mut self, time_s: f64, level: EventLevel, text: &str) {
        self.columns.events.push(RecordedEvent {
            time_s,
            level,
            text: text.to_owned(),
        });
    }

    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        // Profiles live on the distance axis, not in the time columns; only their shape is
        // checked, as every recorder does.
        check_profile(name, distance_m, series)
    }

    fn finish(self: Box<Self>) -> Result<RecordSummary, RecordError> {
        let this = *self;
        let summary = RecordSummary {
            rows: this.columns.rows() as u64,
            events: this.columns.events.len() as u64,
            ..RecordSummary::default()
        };
        *this.handle.lock().unwrap_or_else(|p| p.into_inner()) = Some(this.columns);
        match this.error {
            Some(e) => Err(e),
            None => Ok(summary),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Footprint, SignalSet};

    const SET: &[Signal] = &[
        Signal::new("engine/speed", "engine speed", "rpm"),
        Signal::new("vehicle/speed", "speed", "km/h"),
    ];

    fn meta() -> RunMeta<'static> {
        RunMeta {
            run_name: "test",
            signals: SignalSet::new(SET),
            course: &[],
            course_closed: false,
            footprint: Footprint {
                length_m: 1.0,
                width_m: 1.0,
                height_m: 1.0,
            },
        }
    }

    #[test]
    fn keeps_every_sample_in_column_order() {
        let (rec, handle) = ColumnRecorder::new();
        let mut rec: Box<dyn Recorder> = Box::new(rec);
        rec.begin(&meta()).unwrap();
        for k in 0..5 {
            let t = k as f64 * 0.02;
            let pose = Pose2 {
                z: 10.0 + t,
                ..Pose2::default()
            };
            rec.record(t, 2.0 * t, pose, &[1000.0 + t, 30.0 - t]);
        }
        rec.event(0.04, EventLevel::Info, "range shift");
        let summary = rec.finish().unwrap();
        assert_eq!(summary.rows, 5);
        assert_eq!(summary.events, 1);
        let c = handle.lock().unwrap().take().unwrap();
        assert_eq!(c.signals, SET);
        assert_eq!(c.rows(), 5);
        assert_eq!(c.time_s[4], 0.08);
        assert_eq!(c.distance_m[4], 0.16);
        assert_eq!(c.elevation_m[4], 10.08);
        assert_eq!(c.values[0][3], 1000.06);
        assert_eq!(c.values[1][3], 30.0 - 0.06);
        assert_eq!(c.events[0].text, "range shift");
    }

    #[test]
    fn a_short_row_is_skipped_and_reported_at_finish() {
        let (rec, handle) = ColumnRecorder::new();
        let mut rec: Box<dyn Recorder> = Box::new(rec);
        rec.begin(&meta()).unwrap();
        rec.record(0.0, 0.0, Pose2::default(), &[1.0, 2.0]);
        rec.record(0.5, 0.0, Pose2::default(), &[1.0]);
        let err = rec.finish().unwrap_err().to_string();
        assert!(err.contains("t = 0.5 s has 1 values"), "{err}");
        // What was recorded before the bad row is kept.
        assert_eq!(handle.lock().unwrap().as_ref().unwrap().rows(), 1);
    }
}
