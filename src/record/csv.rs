//! [`CsvRecorder`]: one CSV row per sample, a version-independent export of a run.
//!
//! Files, for `run.csv`:
//! - `run.csv`: `time_s, distance_m, x_m, y_m, z_m, heading_rad`, then one column per signal
//!   headed `entity [unit]` (e.g. `engine/speed [rpm]`);
//! - `run.events.csv`: `time_s, distance_m, level, text` (distance of the last sample);
//! - `run.profile-NAME.csv`: `distance_m` and one column per profile series.
//!
//! Numbers are written in the shortest form that reads back bit-identically (`ryu`), so the
//! output is deterministic. A write error is latched (later rows are dropped) and returned by
//! `finish`, naming the file; what was written before it stays on disk.
//!
//! Each file is written under its partial name (`run.partial.csv`, see [`crate::files`]) and
//! renamed over `run.csv` by a successful [`Recorder::finish`]; after
//! [`Recorder::finish_failed`], an error, or a killed run, the earlier `run.csv` is untouched and
//! the run's rows are in the partial files.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};

use super::recorder::check_profile;
use super::{EventLevel, Pose2, RecordError, RecordSummary, Recorder, RunMeta};
use crate::files::Output;

type Writer = csv::Writer<BufWriter<File>>;

/// Writes samples, events and profiles as CSV files.
pub struct CsvRecorder {
    path: PathBuf,
    /// Every file opened so far (samples, events, profiles), committed together by `finish`.
    outputs: Vec<Output>,
    samples: Writer,
    events: Option<Writer>,
    n_signals: Option<usize>,
    last_distance_m: f64,
    error: Option<RecordError>,
    summary: RecordSummary,
    num: ryu::Buffer,
}

/// Creates `path`'s partial file; errors name `path`.
fn create(path: &Path) -> Result<(Writer, Output), RecordError> {
    let out = Output::new(path);
    let file = File::create(out.write_path()).map_err(|e| RecordError::Create {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    Ok((csv::Writer::from_writer(BufWriter::new(file)), out))
}

fn write_err(path: &Path, e: impl std::fmt::Display) -> RecordError {
    RecordError::Write {
        path: path.to_owned(),
        message: e.to_string(),
    }
}

impl CsvRecorder {
    /// Creates `path` (the sample file) now, so a bad path fails before the run starts.
    pub fn create(path: impl Into<PathBuf>) -> Result<Self, RecordError> {
        let path = path.into();
        let (samples, out) = create(&path)?;
        Ok(Self {
            path,
            outputs: vec![out],
            samples,
            events: None,
            n_signals: None,
            last_distance_m: 0.0,
            error: None,
            summary: RecordSummary::default(),
            num: ryu::Buffer::new(),
        })
    }

    /// The path of a side file: `run.csv` -> `run.<suffix>.csv`.
    pub fn side_path(&self, suffix: &str) -> PathBuf {
        let stem = self
            .path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        self.path.with_file_name(format!("{stem}.{suffix}.csv"))
    }

    fn events_path(&self) -> PathBuf {
        self.side_path("events")
    }

    fn latch(&mut self, e: RecordError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Flushes every file; the latched error first.
    fn flush(&mut self) -> Result<(), RecordError> {
        let samples_flushed = self.samples.flush().map_err(|e| write_err(&self.path, e));
        let events_path = self.events_path();
        let events_flushed = match self.events.as_mut() {
            Some(w) => w.flush().map_err(|e| write_err(&events_path, e)),
            None => Ok(()),
        };
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        samples_flushed?;
        events_flushed
    }

    fn write_row(
        &mut self,
        time_s: f64,
        distance_m: f64,
        pose: Pose2,
        values: &[f64],
    ) -> csv::Result<()> {
        for v in [time_s, distance_m, pose.x, pose.y, pose.z, pose.heading]
            .into_iter()
            .chain(values.iter().copied())
        {
            self.samples.write_field(self.num.format(v))?;
        }
        self.samples.write_record(None::<&[u8]>)
    }
}

impl Recorder for CsvRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        if self.n_signals.is_some() {
            return Err(RecordError::Order("begin called twice"));
        }
        meta.signals.validate()?;
        let fixed = ["time_s", "distance_m", "x_m", "y_m", "z_m", "heading_rad"];
        let header = fixed
            .iter()
            .map(|s| (*s).to_owned())
            .chain(meta.signals.signals().iter().map(|s| s.csv_header()));
        self.samples
            .write_record(header)
            .map_err(|e| write_err(&self.path, e))?;
        let events_path = self.events_path();
        let (mut events, out) = create(&events_path)?;
        self.outputs.push(out);
        events
            .write_record(["time_s", "distance_m", "level", "text"])
            .map_err(|e| write_err(&events_path, e))?;
        self.events = Some(events);
        self.n_signals = Some(meta.signals.len());
        self.summary.files = vec![self.path.clone(), events_path];
        Ok(())
    }

    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        let Some(n) = self.n_signals else {
            self.latch(RecordError::Order("record called before begin"));
            return;
        };
        if self.error.is_some() {
            return;
        }
        if values.len() != n {
            self.latch(RecordError::RowLength {
                time_s,
                expected: n,
                got: values.len(),
            });
            return;
        }
        self.last_distance_m = distance_m;
        match self.write_row(time_s, distance_m, pose, values) {
            Ok(()) => self.summary.rows += 1,
            Err(e) => {
                let e = write_err(&self.path, e);
                self.latch(e);
            }
        }
    }

    fn event(&mut self, time_s: f64, level: EventLevel, text: &str) {
        let path = self.events_path();
        let Some(events) = self.events.as_mut() else {
            self.latch(RecordError::Order("event called before begin"));
            return;
        };
        let num = &mut self.num;
        let written = events
            .write_field(num.format(time_s))
            .and_then(|()| events.write_field(num.format(self.last_distance_m)))
            .and_then(|()| events.write_record([level.as_str(), text]));
        match written {
            Ok(()) => self.summary.events += 1,
            Err(e) => self.latch(write_err(&path, e)),
        }
    }

    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        check_profile(name, distance_m, series)?;
        let path = self.side_path(&format!("profile-{name}"));
        let (mut w, out) = create(&path)?;
        self.outputs.push(out);
        let header = std::iter::once("distance_m").chain(series.iter().map(|(e, _)| *e));
        w.write_record(header).map_err(|e| write_err(&path, e))?;
        let mut num = ryu::Buffer::new();
        for (i, d) in distance_m.iter().enumerate() {
            w.write_field(num.format(*d))
                .map_err(|e| write_err(&path, e))?;
            for (_, values) in series {
                w.write_field(num.format(values[i]))
                    .map_err(|e| write_err(&path, e))?;
            }
            w.write_record(None::<&[u8]>)
                .map_err(|e| write_err(&path, e))?;
        }
        w.flush().map_err(|e| write_err(&path, e))?;
        self.summary.profiles += 1;
        self.summary.files.push(path);
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<RecordSummary, RecordError> {
        self.flush()?;
        for out in &self.outputs {
            out.commit().map_err(|e| {
                write_err(
                    out.target(),
                    format!("cannot rename the finished file over it: {e}"),
                )
            })?;
        }
        let mut summary = std::mem::take(&mut self.summary);
        summary.measure_file_sizes();
        Ok(summary)
    }

    fn finish_failed(mut self: Box<Self>) -> Result<RecordSummary, RecordError> {
        self.flush()?;
        let mut summary = std::mem::take(&mut self.summary);
        summary.files = self
            .outputs
            .iter()
            .map(|o| o.write_path().to_path_buf())
            .collect();
        summary.measure_file_sizes();
        Ok(summary)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{Footprint, Signal, SignalSet};

    const SIGNALS: &[Signal] = &[
        Signal::new("engine/speed", "engine speed", "rpm"),
        Signal::new("fuel/rate", "fuel rate", "g/s"),
    ];

    fn meta() -> RunMeta<'static> {
        RunMeta {
            run_name: "csv test",
            signals: SignalSet::new(SIGNALS),
            course: &[],
            course_closed: false,
            footprint: Footprint {
                length_m: 6.5,
                width_m: 3.6,
                height_m: 3.0,
            },
        }
    }

    #[test]
    fn rows_read_back_bit_identical() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.csv");
        let mut rec: Box<dyn Recorder> = Box::new(CsvRecorder::create(&path).unwrap());
        rec.begin(&meta()).unwrap();
        let rows = [
            [2100.5, 0.1],
            [2200.0, 1.0 / 3.0],
            [f64::MIN_POSITIVE, -7.25e30],
        ];
        for (i, r) in rows.iter().enumerate() {
            let pose = Pose2 {
                x: i as f64,
                y: 2.0,
                z: 0.5,
                heading: 0.25,
            };
            rec.record(i as f64 * 0.02, i as f64 * 0.3, pose, r);
        }
        rec.event(0.04, EventLevel::Info, "shift 1 -> 2, \"quoted\"");
        rec.profile("quasi", &[0.0, 1.0], &[("fuel/rate", &[0.5, 0.6])])
            .unwrap();
        let summary = rec.finish().unwrap();
        assert_eq!((summary.rows, summary.events, summary.profiles), (3, 1, 1));
        assert_eq!(summary.files.len(), 3);

        let mut rd = csv::Reader::from_path(&path).unwrap();
        let header: Vec<String> = rd.headers().unwrap().iter().map(str::to_owned).collect();
        assert_eq!(header[6], "engine/speed [rpm]");
        assert_eq!(header[7], "fuel/rate [g/s]");
        for (rec, want) in rd.records().zip(rows.iter()) {
            let rec = rec.unwrap();
            let got: Vec<f64> = rec.iter().map(|f| f.parse().unwrap()).collect();
            assert_eq!(got[6].to_bits(), want[0].to_bits());
            assert_eq!(got[7].to_bits(), want[1].to_bits());
        }
        let ev = std::fs::read_to_string(dir.path().join("run.events.csv")).unwrap();
        assert!(ev.contains("INFO"), "{ev}");
        assert!(ev.contains("\"shift 1 -> 2, \"\"quoted\"\"\""), "{ev}");
        let pr = std::fs::read_to_string(dir.path().join("run.profile-quasi.csv")).unwrap();
        assert_eq!(pr, "distance_m,fuel/rate\n0.0,0.5\n1.0,0.6\n");
    }

    #[test]
    fn short_row_is_reported_at_finish() {
        let dir = tempfile::tempdir().unwrap();
        let mut rec = Box::new(CsvRecorder::create(dir.path().join("r.csv")).unwrap());
        rec.begin(&meta()).unwrap();
        rec.record(1.5, 0.0, Pose2::default(), &[1.0]);
        let err = rec.finish().unwrap_err();
        assert!(
            matches!(
                err,
                RecordError::RowLength {
                    expected: 2,
                    got: 1,
                    ..
                }
            ),
            "{err}"
        );
    }

    #[test]
    fn bad_directory_names_the_path() {
        let err = CsvRecorder::create("/nonexistent-dir-tracksim/run.csv")
            .err()
            .unwrap();
        let msg = err.to_string();
        assert!(msg.contains("/nonexistent-dir-tracksim/run.csv"), "{msg}");
    }

    #[test]
    fn full_disk_names_the_path() {
        // /dev/full accepts the open and fails every write with ENOSPC.
        if !Path::new("/dev/full").exists() {
            eprintln!("skipped: /dev/full not available");
            return;
        }
        // Link the sample file to it so the side files land in the temp dir.
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("full.csv");
        std::os::unix::fs::symlink("/dev/full", &path).unwrap();
        let mut rec = Box::new(CsvRecorder::create(&path).unwrap());
        // The header may sit in the buffer; push enough rows to force a write.
        let _ = rec.begin(&meta());
        for i in 0..20_000 {
            rec.record(i as f64, 0.0, Pose2::default(), &[1.0, 2.0]);
        }
        let msg = rec.finish().unwrap_err().to_string();
        assert!(msg.contains(&*path.to_string_lossy()), "{msg}");
    }
}
