//! Recorder plumbing for a drive session: two recordings at once (a live viewer and a file),
//! and a time offset so that attempts after a reset follow each other on the timelines instead
//! of overwriting the first.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

use crate::record::{EventLevel, Pose2, RecordError, RecordSummary, Recorder, RunMeta};

/// Offsets added to the time and distance of everything recorded, shared with the session
/// (stored as `f64` bits).
#[derive(Debug, Default, Clone)]
pub struct TimelineOffset {
    time_s: Arc<AtomicU64>,
    distance_m: Arc<AtomicU64>,
}

impl TimelineOffset {
    /// Adds `time_s` and `distance_m` to the offsets (at a reset, the run just ended).
    pub fn advance(&self, time_s: f64, distance_m: f64) {
        let add = |a: &AtomicU64, d: f64| {
            let v = f64::from_bits(a.load(Ordering::Relaxed)) + d;
            a.store(v.to_bits(), Ordering::Relaxed);
        };
        add(&self.time_s, time_s);
        add(&self.distance_m, distance_m);
    }

    /// The time offset, s.
    pub fn time_s(&self) -> f64 {
        f64::from_bits(self.time_s.load(Ordering::Relaxed))
    }

    /// The distance offset, m.
    pub fn distance_m(&self) -> f64 {
        f64::from_bits(self.distance_m.load(Ordering::Relaxed))
    }
}

/// Forwards to `inner` with the shared offsets added.
pub struct OffsetRecorder {
    /// Where the samples go.
    pub inner: Box<dyn Recorder>,
    /// The offsets.
    pub offset: TimelineOffset,
}

impl Recorder for OffsetRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        self.inner.begin(meta)
    }

    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        self.inner.record(
            time_s + self.offset.time_s(),
            distance_m + self.offset.distance_m(),
            pose,
            values,
        );
    }

    fn event(&mut self, time_s: f64, level: EventLevel, text: &str) {
        self.inner.event(time_s + self.offset.time_s(), level, text);
    }

    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        self.inner.profile(name, distance_m, series)
    }

    fn finish(self: Box<Self>) -> Result<RecordSummary, RecordError> {
        self.inner.finish()
    }
}

/// Sends everything to two recorders (a live viewer and a file).
pub struct TeeRecorder {
    /// First recorder.
    pub a: Box<dyn Recorder>,
    /// Second recorder.
    pub b: Box<dyn Recorder>,
}

impl Recorder for TeeRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        self.a.begin(meta)?;
        self.b.begin(meta)
    }

    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        self.a.record(time_s, distance_m, pose, values);
        self.b.record(time_s, distance_m, pose, values);
    }

    fn event(&mut self, time_s: f64, level: EventLevel, text: &str) {
        self.a.event(time_s, level, text);
        self.b.event(time_s, level, text);
    }

    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        self.a.profile(name, distance_m, series)?;
        self.b.profile(name, distance_m, series)
    }

    fn finish(self: Box<Self>) -> Result<RecordSummary, RecordError> {
        let a = self.a.finish();
        let b = self.b.finish();
        let mut s = a?;
        s.files.extend(b?.files);
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn offsets_add_up() {
        let o = TimelineOffset::default();
        o.advance(10.0, 100.0);
        o.advance(2.5, 1.0);
        assert_eq!(o.time_s(), 12.5);
        assert_eq!(o.distance_m(), 101.0);
    }
}
