//! `tracksim drive --log FILE`: every driver input with its simulated time, as CSV in the
//! replay format (`time_s,throttle,brake,steer`, see [`drivers::replay`]).
//!
//! A row is written at every driver update with the controls the driver gave the plant for the
//! update's period, printed with the shortest digits that read back as the same `f64`, so a
//! replay gives the plant the same bits at the same times. The last row is written when the run
//! ends, at the end time, repeating the last controls: it marks how long the run lasted (a
//! replay stops there). A reset to the start empties the file: the log holds the run since the
//! last reset, the run whose fuel and pose the session reports.

use std::fs::File;
use std::io::{BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use anyhow::Context;
use drivers::{Controls, Driver, DriverTelemetry, Observation, REPLAY_COLUMNS};

/// The input log being written.
pub struct InputLog {
    path: PathBuf,
    out: BufWriter<File>,
    last: Option<(f64, Controls)>,
    error: Option<std::io::Error>,
    rows: usize,
}

impl InputLog {
    /// Creates (or empties) the file and writes the header.
    pub fn create(path: &Path) -> anyhow::Result<Self> {
        let file = File::create(path)
            .with_context(|| format!("{}: cannot create the input log", path.display()))?;
        let mut log = Self {
            path: path.to_path_buf(),
            out: BufWriter::new(file),
            last: None,
            error: None,
            rows: 0,
        };
        log.header();
        Ok(log)
    }

    fn header(&mut self) {
        let r = writeln!(self.out, "{}", REPLAY_COLUMNS.join(","));
        self.latch(r);
    }

    fn latch(&mut self, r: std::io::Result<()>) {
        if let Err(e) = r {
            self.error.get_or_insert(e);
        }
    }

    /// Writes one row: the controls given at `time_s`.
    pub fn row(&mut self, time_s: f64, c: Controls) {
        // `{}` prints an f64 with the shortest digits that parse back to the same value.
        let r = writeln!(self.out, "{time_s},{},{},{}", c.throttle, c.brake, c.steer);
        self.latch(r);
        self.last = Some((time_s, c));
        self.rows += 1;
    }

    /// Empties the file for a new run from the start.
    pub fn restart(&mut self) {
        let r = self.out.flush().and_then(|()| {
            let f = self.out.get_mut();
            f.set_len(0)?;
            f.seek(SeekFrom::Start(0)).map(|_| ())
        });
        self.latch(r);
        self.last = None;
        self.rows = 0;
        self.header();
    }

    /// Writes the end row at `end_time_s` (when the run lasted past its last row), flushes and
    /// reports the path and the number of rows, or the first write error.
    pub fn finish(mut self, end_time_s: f64) -> anyhow::Result<(PathBuf, usize)> {
        if let Some((t, c)) = self.last {
            if end_time_s > t {
                self.row(end_time_s, c);
            }
        }
        let r = self.out.flush();
        self.latch(r);
        match self.error {
            Some(e) => Err(anyhow::anyhow!(
                "{}: writing the input log failed: {e}",
                self.path.display()
            )),
            None => Ok((self.path, self.rows)),
        }
    }
}

/// A driver whose every update is written to an [`InputLog`].
pub struct LoggedDriver<D> {
    /// The driver.
    pub inner: D,
    /// The log, if any.
    pub log: Option<InputLog>,
    /// The controls of the last update.
    pub last: Controls,
}

impl<D: Driver> Driver for LoggedDriver<D> {
    fn name(&self) -> &str {
        self.inner.name()
    }

    /// Resets the driver and empties the log.
    fn reset(&mut self) {
        self.inner.reset();
        if let Some(log) = &mut self.log {
            log.restart();
        }
        self.last = Controls::default();
    }

    fn act(&mut self, obs: &Observation<'_>, dt_s: f64) -> Controls {
        let c = self.inner.act(obs, dt_s);
        if let Some(log) = &mut self.log {
            log.row(obs.time_s, c);
        }
        self.last = c;
        c
    }

    fn telemetry(&self) -> DriverTelemetry {
        self.inner.telemetry()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use drivers::ReplayTable;

    #[test]
    fn a_log_reads_back_as_the_same_bits_and_restart_empties_it() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("in.csv");
        let mut log = InputLog::create(&p).unwrap();
        log.row(0.0, Controls::default());
        log.restart();
        let odd = Controls {
            throttle: 0.1 + 0.2,
            brake: 1e-300,
            steer: -1.0 / 3.0,
        };
        let t1 = 0.01 + 0.02 + 1e-17;
        log.row(0.01, Controls::default());
        log.row(t1, odd);
        let (_, rows) = log.finish(0.05).unwrap();
        assert_eq!(rows, 3);
        let text = std::fs::read_to_string(&p).unwrap();
        let t = ReplayTable::parse(&text, "in.csv").unwrap();
        assert_eq!(t.rows().len(), 3, "{text}");
        assert_eq!(t.rows()[1].time_s.to_bits(), t1.to_bits());
        let c = t.rows()[1].controls;
        assert_eq!(c.throttle.to_bits(), odd.throttle.to_bits());
        assert_eq!(c.brake.to_bits(), odd.brake.to_bits());
        assert_eq!(c.steer.to_bits(), odd.steer.to_bits());
        assert_eq!(t.end_time_s(), 0.05);
        assert_eq!(t.rows()[2].controls, odd);
    }
}
