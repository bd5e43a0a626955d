//! [`RerunRecorder`]: a run recorded as a Rerun 0.36 `.rrd` file or streamed to a live viewer.
//!
//! The simulation thread only copies each sample into a preallocated block. Full blocks go over
//! a bounded crossbeam channel to a writer thread (`writer.rs`) that converts them into columns
//! and hands them to the SDK as whole chunks (`chunks.rs`); emptied blocks come back over a return
//! channel, so steady-state recording allocates nothing on the simulation thread. When the
//! writer falls behind, the bounded channel makes the simulation wait (memory stays bounded).
//!
//! The writer thread first writes the static parts: course geometry, hull shapes, trail and
//! look-ahead styles and the blueprint (`blueprint.rs`, which carries the plots' series names
//! and colours), which travels in the same stream and so lands in the file; `begin` only
//! copies what they need and starts the thread.
//!
//! Not bit-reproducible: Rerun stamps recording, chunk and row ids with random and wall-clock
//! parts, so two `.rrd` files of the same run differ in bytes while holding the same data. Use
//! the CSV recorder where bit-identical output matters.

mod block;
mod blueprint;
mod chunks;
pub mod entities;
mod geometry;
mod plots;
mod sink;
mod writer;

use std::net::{SocketAddr, TcpStream, ToSocketAddrs};
use std::path::PathBuf;
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam::channel::{bounded, Receiver, Sender};
use re_sdk::{RecordingStream, RecordingStreamBuilder};

use self::block::Block;
use self::writer::{Msg, WriterConfig};
use super::recorder::check_profile;
use super::signals::{is_entity_path, LOOKAHEAD_X_ENTITY, LOOKAHEAD_Y_ENTITY};
use super::{EventLevel, Pose2, RecordError, RecordSummary, Recorder, RunMeta, SignalSet};
use crate::files::Output;

/// Application id under which the viewer groups tracksim recordings.
pub const APP_ID: &str = "tracksim";
/// The address of a viewer started with plain `rerun` on this machine.
pub const DEFAULT_VIEWER_URL: &str = re_sdk::DEFAULT_CONNECT_URL;

/// How long `connect` waits for the viewer's port to accept a TCP connection.
const VIEWER_PROBE_TIMEOUT: Duration = Duration::from_secs(2);
/// Upper bound on the final flush to a live viewer (a file is always flushed to the end).
const VIEWER_FLUSH_TIMEOUT: Duration = Duration::from_secs(60);

/// Tuning of the Rerun recorder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RerunOptions {
    /// Sample rows per block (and so per chunk of each entity). A file gets 16,384 (5.5 min at
    /// 50 Hz; a chunk of the signals entity is about 9 MB): every chunk costs the encoder a
    /// schema, a parse of it and an entry in the file's manifest whatever its size, and the
    /// viewer splits chunks above its own target (4,096 rows) when it loads them, so larger
    /// chunks cost nothing in the viewer but a split at load.
    pub block_rows: usize,
    /// Blocks that may wait in the channel before the simulation thread blocks.
    pub blocks_in_flight: usize,
    /// Scale of elevations in the 3-D view (1 = true scale; grades of a few percent look flat,
    /// so a value of 5 to 20 makes the terrain readable).
    pub elevation_exaggeration: f64,
    /// Trail points per second of simulated time.
    pub trail_rate_hz: f64,
    /// Seconds of simulated time the trail spans.
    pub trail_seconds: f64,
    /// The timeline the viewer shows first.
    pub open_on: OpenOn,
    /// Send the viewer layout (the blueprint) with the recording. Recordings written into one
    /// file with [`write_memory_recordings`] share one layout instead (the viewer gives every
    /// recording of an application the same blueprint), so theirs are recorded without.
    pub blueprint: bool,
}

/// The timeline a recording opens on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OpenOn {
    /// Simulated time ([`entities::SIM_TIME`]).
    #[default]
    SimTime,
    /// Course distance ([`entities::DISTANCE_CM`]), where the quasi-dynamic profile overlays.
    Distance,
}

impl Default for RerunOptions {
    fn default() -> Self {
        Self {
            block_rows: 16384,
            blocks_in_flight: 4,
            elevation_exaggeration: 1.0,
            trail_rate_hz: 2.0,
            trail_seconds: 60.0,
            open_on: OpenOn::SimTime,
            blueprint: true,
        }
    }
}

impl RerunOptions {
    /// Options for a live viewer: small blocks (256 rows, 5 s at 50 Hz), so the viewer is
    /// updated often; larger blocks would hold data back until a block fills.
    pub fn live() -> Self {
        Self {
            block_rows: 256,
            ..Self::default()
        }
    }
}

/// Where the recording goes; named in errors.
#[derive(Debug, Clone)]
enum Target {
    File(PathBuf),
    Viewer(String),
    /// In memory, to be written with others into one file ([`write_memory_recordings`]).
    Memory(String),
}

impl Target {
    fn name(&self) -> String {
        match self {
            Self::File(p) => p.display().to_string(),
            Self::Viewer(u) | Self::Memory(u) => u.clone(),
        }
    }

    fn write_error(&self, message: String) -> RecordError {
        match self {
            Self::File(path) => RecordError::Write {
                path: path.clone(),
                message: format!(
                    "{message} (the file writer stops at its first failed write, e.g. \
                     a full disk; what was written before stays readable)"
                ),
            },
            Self::Viewer(url) => RecordError::Viewer {
                url: url.clone(),
                message,
            },
            Self::Memory(name) => RecordError::Write {
                path: PathBuf::from(name),
                message,
            },
        }
    }
}

/// The simulation side of a started recording.
struct Running {
    n_signals: usize,
    current: Block,
    tx: Option<Sender<Msg>>,
    free_rx: Receiver<Block>,
    writer: Option<JoinHandle<Result<(), RecordError>>>,
    /// Set when the writer has gone away; later samples are dropped.
    dead: bool,
}

/// Records a run with Rerun; see the module docs.
pub struct RerunRecorder {
    rec: Option<RecordingStream>,
    target: Target,
    options: RerunOptions,
    running: Option<Running>,
    error: Option<RecordError>,
    summary: RecordSummary,
    last_distance_m: f64,
    /// The file sink's writer-thread error slot (file targets only).
    file_error: Option<sink::ErrorSlot>,
    /// Where a file target is written and renamed to.
    output: Option<Output>,
}

impl RerunRecorder {
    /// Records into the `.rrd` file at `path` (created now, so a bad path fails here).
    ///
    /// The file is written under its partial name (`lap.partial.rrd`, see [`crate::files`]) and
    /// renamed over `path` by a successful [`Recorder::finish`]; a failed run
    /// ([`Recorder::finish_failed`]), an error or a kill leaves an earlier `path` untouched and
    /// the run's recording in the partial file (a killed run's without its footer, which the
    /// viewer streams all the same).
    ///
    /// A stale partial file is removed first and a new one created, rather than truncated in
    /// place: truncating a file of tens of megabytes frees its blocks in the `create` call,
    /// about 10 ms on ext4 for a lap's 17 MB file, where unlinking it costs about 2 ms (timed
    /// around the calls).
    pub fn to_file(path: impl Into<PathBuf>, options: RerunOptions) -> Result<Self, RecordError> {
        let path = path.into();
        let output = Output::new(&path);
        if let Some(partial) = output.partial() {
            if std::fs::symlink_metadata(partial).is_ok_and(|m| m.file_type().is_file()) {
                // A failure here (permissions) shows up as the create error below.
                let _ = std::fs::remove_file(partial);
            }
        }
        let create_err = |message: String| RecordError::Create {
            path: path.clone(),
            message,
        };
        let (sink, file_error) =
            sink::UncompressedFileSink::create(output.write_path()).map_err(create_err)?;
        let rec = RecordingStreamBuilder::new(APP_ID)
            .buffered()
            .map_err(|e| create_err(e.to_string()))?;
        rec.set_sink(Box::new(sink));
        let mut r = Self::new(rec, Target::File(path), options);
        r.summary.files = vec![output.write_path().to_path_buf()];
        r.file_error = Some(file_error);
        r.output = Some(output);
        Ok(r)
    }

    /// Streams to a running viewer at `url` (e.g. [`DEFAULT_VIEWER_URL`]) over gRPC.
    ///
    /// The viewer's port is probed first: the SDK's gRPC client retries a missing viewer
    /// forever and, once its 100-message queue is full, blocks the sender, which would stall
    /// the run. So a viewer that is not listening is an error here, naming the URL.
    pub fn connect(url: &str, options: RerunOptions) -> Result<Self, RecordError> {
        let viewer_err = |message: String| RecordError::Viewer {
            url: url.to_owned(),
            message,
        };
        let uri: re_sdk::external::re_uri::ProxyUri = url
            .parse()
            .map_err(|e| viewer_err(format!("not a Rerun gRPC proxy URL: {e}")))?;
        let host_port = format!("{}:{}", uri.origin.format_host(), uri.origin.port);
        let addrs: Vec<SocketAddr> = host_port
            .to_socket_addrs()
            .map_err(|e| viewer_err(format!("cannot resolve {host_port}: {e}")))?
            .collect();
        if !addrs
            .iter()
            .any(|a| TcpStream::connect_timeout(a, VIEWER_PROBE_TIMEOUT).is_ok())
        {
            return Err(viewer_err(format!(
                "no viewer listens at {host_port} (start one with `rerun`)"
            )));
        }
        let rec = RecordingStreamBuilder::new(APP_ID)
            .connect_grpc_opts(url)
            .map_err(|e| RecordError::Viewer {
                url: url.to_owned(),
                message: e.to_string(),
            })?;
        Ok(Self::new(rec, Target::Viewer(url.to_owned()), options))
    }

    /// Records into memory; several such recordings (e.g. the laps of `tracksim compare`, run
    /// in parallel) are written into one `.rrd` by [`write_memory_recordings`], each as its own
    /// recording. `name` names it in errors.
    pub fn to_memory(
        name: &str,
        options: RerunOptions,
    ) -> Result<(Self, MemoryRecording), RecordError> {
        let (rec, storage) =
            RecordingStreamBuilder::new(APP_ID)
                .memory()
                .map_err(|e| RecordError::Create {
                    path: PathBuf::from(name),
                    message: e.to_string(),
                })?;
        Ok((
            Self::new(rec, Target::Memory(name.to_owned()), options),
            MemoryRecording(storage),
        ))
    }

    fn new(rec: RecordingStream, target: Target, options: RerunOptions) -> Self {
        let summary = RecordSummary {
            files: match &target {
                Target::File(p) => vec![p.clone()],
                Target::Viewer(_) | Target::Memory(_) => Vec::new(),
            },
            ..RecordSummary::default()
        };
        Self {
            rec: Some(rec),
            target,
            options,
            running: None,
            error: None,
            summary,
            last_distance_m: 0.0,
            file_error: None,
            output: None,
        }
    }

    fn latch(&mut self, e: RecordError) {
        if self.error.is_none() {
            self.error = Some(e);
        }
    }

    /// Sends a message to the writer; on a dead writer marks the run dead (the cause comes
    /// from joining the writer).
    fn send(run: &mut Running, msg: Msg) {
        if run.dead {
            return;
        }
        match &run.tx {
            Some(tx) if tx.send(msg).is_ok() => {}
            _ => run.dead = true,
        }
    }

    /// Ships the current block and takes an empty one from the pool.
    fn ship(run: &mut Running) {
        match run.free_rx.recv() {
            Ok(next) => {
                let full = std::mem::replace(&mut run.current, next);
                Self::send(run, Msg::Block(full));
            }
            Err(_) => {
                run.dead = true;
                run.current.clear();
            }
        }
    }

    /// Flushes and closes; shared by `finish` and `Drop` so a run that ends early (error,
    /// panic) still leaves its data in the file.
    fn close(&mut self) -> Result<RecordSummary, RecordError> {
        let Some(rec) = self.rec.take() else {
            return Err(RecordError::Order("finish called twice"));
        };
        let mut first_error = self.error.take();
        if let Some(mut run) = self.running.take() {
            if run.current.rows() > 0 {
                let last = std::mem::replace(&mut run.current, Block::new(0, 0));
                Self::send(&mut run, Msg::Block(last));
            }
            run.tx = None; // closes the channel: the writer drains it and ends
            if let Some(handle) = run.writer.take() {
                let joined = match handle.join() {
                    Ok(result) => result,
                    Err(_) => Err(RecordError::WriterPanicked(self.target.name())),
                };
                if let Err(e) = joined {
                    first_error.get_or_insert(e);
                }
            }
        }
        let flushed = match self.target {
            Target::File(_) | Target::Memory(_) => rec.flush_blocking(),
            Target::Viewer(_) => rec.flush_with_timeout(VIEWER_FLUSH_TIMEOUT),
        };
        // Dropping the file sink finishes the file (footer with the chunk manifest). A memory
        // sink must stay: disconnecting drains its messages into the replacement sink.
        if !matches!(self.target, Target::Memory(_)) {
            rec.disconnect();
        }
        drop(rec);
        if let Err(e) = flushed {
            first_error.get_or_insert(self.target.write_error(e.to_string()));
        }
        // The footer is written when the file sink is dropped (by `disconnect` above).
        let late = self
            .file_error
            .as_ref()
            .and_then(|slot| slot.lock().ok().and_then(|e| e.clone()));
        if let Some(message) = late {
            first_error.get_or_insert(self.target.write_error(message));
        }
        if let Some(e) = first_error {
            return Err(e);
        }
        let mut summary = std::mem::take(&mut self.summary);
        summary.measure_file_sizes();
        Ok(summary)
    }
}

impl Recorder for RerunRecorder {
    fn begin(&mut self, meta: &RunMeta<'_>) -> Result<(), RecordError> {
        if self.running.is_some() {
            return Err(RecordError::Order("begin called twice"));
        }
        let Some(rec) = self.rec.clone() else {
            return Err(RecordError::Order("begin called after finish"));
        };
        meta.signals.validate()?;
        let o = self.options;
        if o.block_rows == 0 || o.blocks_in_flight == 0 {
            return Err(RecordError::Order(
                "block_rows and blocks_in_flight must be >= 1",
            ));
        }
        // The static parts (names, styles, course, hull, blueprint) are written by the writer
        // thread before the first block, so the simulation does not wait for them; an error
        // there is returned by `finish`.
        let statics = writer::Statics {
            run_name: meta.run_name.to_owned(),
            course: meta.course.to_vec(),
            course_closed: meta.course_closed,
            footprint: meta.footprint,
            open_on: o.open_on,
            live: matches!(self.target, Target::Viewer(_)),
            blueprint: o.blueprint,
        };
        let plots = plots::plots(&meta.signals);
        let n = meta.signals.len();
        let lookahead = meta
            .signals
            .index_of(LOOKAHEAD_X_ENTITY)
            .zip(meta.signals.index_of(LOOKAHEAD_Y_ENTITY));
        let trail_period_s = if o.trail_rate_hz > 0.0 {
            1.0 / o.trail_rate_hz
        } else {
            f64::INFINITY
        };
        let cfg = WriterConfig {
            signals: meta.signals,
            plots,
            statics,
            lookahead,
            exaggeration: o.elevation_exaggeration,
            trail_period_s,
            trail_points: (o.trail_seconds * o.trail_rate_hz).ceil().max(2.0) as usize,
        };
        let (tx, rx) = bounded(o.blocks_in_flight);
        // The pool: besides the block filling, enough spares for a full queue plus the one
        // being written, so the simulation only waits when the writer is really behind.
        let pool = o.blocks_in_flight + 1;
        let (free_tx, free_rx) = bounded(pool);
        for _ in 0..pool {
            free_tx
                .send(Block::new(o.block_rows, n))
                .map_err(|_| RecordError::Order("block pool closed"))?;
        }
        let writer = std::thread::Builder::new()
            .name("tracksim-rrd-writer".into())
            .spawn(move || writer::run(rec, cfg, rx, free_tx))
            .map_err(|e| {
                self.target
                    .write_error(format!("cannot start writer thread: {e}"))
            })?;
        self.running = Some(Running {
            n_signals: n,
            current: Block::new(o.block_rows, n),
            tx: Some(tx),
            free_rx,
            writer: Some(writer),
            dead: false,
        });
        Ok(())
    }

    #[inline]
    fn record(&mut self, time_s: f64, distance_m: f64, pose: Pose2, values: &[f64]) {
        let Some(run) = self.running.as_mut() else {
            self.latch(RecordError::Order("record called before begin"));
            return;
        };
        if run.dead {
            return;
        }
        if values.len() != run.n_signals {
            let e = RecordError::RowLength {
                time_s,
                expected: run.n_signals,
                got: values.len(),
            };
            self.latch(e);
            return;
        }
        run.current.push(time_s, distance_m, pose, values);
        if run.current.is_full() {
            Self::ship(run);
        }
        self.summary.rows += 1;
        self.last_distance_m = distance_m;
    }

    fn event(&mut self, time_s: f64, level: EventLevel, text: &str) {
        let distance_m = self.last_distance_m;
        let Some(run) = self.running.as_mut() else {
            self.latch(RecordError::Order("event called before begin"));
            return;
        };
        Self::send(
            run,
            Msg::Event {
                time_s,
                distance_m,
                level,
                text: text.to_owned(),
            },
        );
        self.summary.events += 1;
    }

    fn profile(
        &mut self,
        name: &str,
        distance_m: &[f64],
        series: &[(&str, &[f64])],
    ) -> Result<(), RecordError> {
        check_profile(name, distance_m, series)?;
        let bad = |entity: &str| RecordError::BadSignal {
            entity: entity.to_owned(),
            reason: "is not a valid profile entity (lower-case [a-z0-9_] segments)".to_owned(),
        };
        if !is_entity_path(name) || name.contains('/') {
            return Err(bad(name));
        }
        if let Some((key, _)) = series.iter().find(|(k, _)| !is_entity_path(k)) {
            return Err(bad(key));
        }
        let Some(run) = self.running.as_mut() else {
            return Err(RecordError::Order("profile called before begin"));
        };
        Self::send(
            run,
            Msg::Profile {
                name: name.to_owned(),
                distance_m: distance_m.to_vec(),
                series: series
                    .iter()
                    .map(|(k, v)| ((*k).to_owned(), v.to_vec()))
                    .collect(),
            },
        );
        self.summary.profiles += 1;
        Ok(())
    }

    fn finish(mut self: Box<Self>) -> Result<RecordSummary, RecordError> {
        let mut summary = self.close()?;
        if let Some(out) = &self.output {
            out.commit().map_err(|e| RecordError::Write {
                path: out.target().to_path_buf(),
                message: format!("cannot rename the finished file over it: {e}"),
            })?;
            summary.files = vec![out.target().to_path_buf()];
            summary.measure_file_sizes();
        }
        Ok(summary)
    }

    fn finish_failed(mut self: Box<Self>) -> Result<RecordSummary, RecordError> {
        self.close()
    }
}

/// The storage of a recording made with [`RerunRecorder::to_memory`].
pub struct MemoryRecording(re_sdk::sink::MemorySinkStorage);

/// The viewer layout (blueprint) of recordings of `signals` opening on `open_on`, for
/// [`write_memory_recordings`]: the recordings themselves are then made without theirs
/// ([`RerunOptions::blueprint`]).
pub struct MemoryLayout(Vec<re_sdk::log::LogMsg>);

impl MemoryLayout {
    /// The layout's messages: the blueprint store, then the command that activates it.
    pub fn new(signals: SignalSet, open_on: OpenOn) -> Result<Self, RecordError> {
        let plots = plots::plots(&signals);
        let (mut msgs, activation) =
            blueprint::layout(&signals, &plots, open_on, false).messages()?;
        msgs.push(activation.into());
        Ok(Self(msgs))
    }
}

/// Writes finished memory recordings into one `.rrd` at `path`, each as its own recording
/// (the viewer lists them side by side), after `layout`, the blueprint they share. Written
/// under the partial name and renamed ([`crate::files`]), so a failure never replaces a good
/// file with half a new one. Uncompressed, as the files
/// written during a run (`sink.rs`): the SDK's own `concat_memory_sinks_as_bytes` always
/// applies LZ4, which was about 1.25 G of the bare command's 4 G recording instructions, for a
/// file about 1.5x smaller.
pub fn write_memory_recordings(
    path: &std::path::Path,
    layout: Option<&MemoryLayout>,
    recordings: &[MemoryRecording],
) -> Result<u64, RecordError> {
    use re_sdk::external::re_log_encoding::{Encoder, EncodingOptions};
    let write_err = |e: &dyn std::fmt::Display| RecordError::Write {
        path: path.to_path_buf(),
        message: e.to_string(),
    };
    // Streamed to the partial file (no copy of the whole file in memory), renamed at the end.
    let out = Output::new(path);
    let file = std::fs::File::create(out.write_path()).map_err(|e| write_err(&e))?;
    let mut encoder = Encoder::new_eager(
        re_build_info::CrateVersion::LOCAL,
        EncodingOptions::PROTOBUF_UNCOMPRESSED,
        std::io::BufWriter::new(file),
    )
    .map_err(|e| write_err(&e))?;
    for msg in layout.map_or(&[][..], |l| &l.0) {
        encoder.append(msg).map_err(|e| write_err(&e))?;
    }
    for recording in recordings {
        // `take` flushes the recording's batcher first; the storage is not read again.
        for msg in recording.0.take() {
            encoder.append(&msg).map_err(|e| write_err(&e))?;
        }
    }
    encoder.finish().map_err(|e| write_err(&e))?;
    let file = encoder
        .into_inner()
        .map_err(|e| write_err(&e))?
        .into_inner()
        .map_err(|e| write_err(&e.error()))?;
    let bytes = file.metadata().map_err(|e| write_err(&e))?.len();
    drop(file);
    out.commit().map_err(|e| write_err(&e))?;
    Ok(bytes)
}

impl Drop for RerunRecorder {
    fn drop(&mut self) {
        if self.rec.is_some() {
            // Errors cannot be returned from drop; the data written so far is flushed.
            let _ = self.close();
        }
    }
}
