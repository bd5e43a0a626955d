//! [`TeeRecorder`]: one run recorded to several recorders at once (a `.rrd` file and in-memory
//! columns, say).

use super::{EventLevel, Pose2, RecordError, RecordSummary, Recorder, RunMeta};

/// Forwards every call to each of its recorders, in order.
pub struct TeeRecorder {
    recorders: Vec<Box<dyn Recorder>>,
}

impl TeeRecorder {
    /// A tee over `recorders`.
    pub fn new(recorders: Vec<Box<dyn Recorder>>) -> Self {
        Self { recorders }
    }
}

impl Recorder for TeeRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        self.recorders.iter_mut().try_for_each(|r| r.begin(meta))
    }

    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        for r in &mut self.recorders {
            r.record(time_s, distance_m, pose, values);
        }
    }

    fn event(&mut self, time_s: f64, level: EventLevel, text: &str) {
        for r in &mut self.recorders {
            r.event(time_s, level, text);
        }
    }

    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        self.recorders
            .iter_mut()
            .try_for_each(|r| r.profile(name, distance_m, series))
    }

    /// Finishes every recorder (all of them, even after one fails, so each flushes what it
    /// holds); the summaries are added up, and the first error is returned.
    fn finish(self: Box<Self>) -> Result<RecordSummary, RecordError> {
        let mut total = RecordSummary::default();
        let mut first_error = None;
        for r in self.recorders {
            match r.finish() {
                Ok(s) => {
                    total.rows = total.rows.max(s.rows);
                    total.events = total.events.max(s.events);
                    total.profiles = total.profiles.max(s.profiles);
                    total.files.extend(s.files);
                    total.bytes += s.bytes;
                }
                Err(e) => {
                    first_error.get_or_insert(e);
                }
            }
        }
        match first_error {
            Some(e) => Err(e),
            None => Ok(total),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{ColumnRecorder, Footprint, Signal, SignalSet};

    #[test]
    fn both_recorders_get_every_sample() {
        const SET: &[Signal] = &[Signal::new("vehicle/speed", "speed", "km/h")];
        let (a, ha) = ColumnRecorder::new();
        let (b, hb) = ColumnRecorder::new();
        let mut tee: Box<dyn Recorder> = Box::new(TeeRecorder::new(vec![Box::new(a), Box::new(b)]));
        tee.begin(&RunMeta {
            run_name: "tee",
            signals: SignalSet::new(SET),
            course: &[],
            course_closed: false,
            footprint: Footprint {
                length_m: 1.0,
                width_m: 1.0,
                height_m: 1.0,
            },
        })
        .unwrap();
        tee.record(0.0, 0.0, Pose2::default(), &[1.0]);
        tee.record(0.1, 1.0, Pose2::default(), &[2.0]);
        let s = tee.finish().unwrap();
        assert_eq!(s.rows, 2);
        for h in [ha, hb] {
            assert_eq!(
                h.lock().unwrap().as_ref().unwrap().values[0],
                vec![1.0, 2.0]
            );
        }
    }
}
