//! An uncompressed `.rrd` file sink.
//!
//! Rerun 0.36's `FileSink` always compresses each message with LZ4 (its constructor hard-codes
//! `EncodingOptions::PROTOBUF_COMPRESSED`). On a recorded Munson lap LZ4 was 157 M of the 448 M
//! instructions the recording added to the run (callgrind, `tracksim lap --speed-kph 30 --rrd`:
//! 1,211 M instructions in all against 763 M without the recording; 1,049 M with this sink),
//! for a file 1.5x smaller (10.7 MB against 16.0 MB). A lap is short enough that the bigger file does not matter and the
//! time does, so lap files are written uncompressed with the same encoder (stream header, every
//! message, then the footer with the chunk manifest the viewer uses for random access), on a
//! writer thread of its own as the SDK's sink does. The viewer and `rerun rrd` read both forms;
//! `rerun rrd optimize FILE -o OUT` rewrites a file compressed and compacted (a lap: 16.0 MB to
//! 10.8 MB).

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::Duration;

use crossbeam::channel::{bounded, Receiver, Sender};
use re_build_info::CrateVersion;
use re_sdk::external::re_log_encoding::{Encoder, EncodingOptions};
use re_sdk::log::LogMsg;
use re_sdk::sink::{LogSink, SinkFlushError};

/// Messages that may wait for the writer thread before `send` blocks (the SDK's file sink
/// uses the same bound).
const QUEUE_MESSAGES: usize = 1024;

enum Cmd {
    Msg(LogMsg),
    Flush(Sender<Result<(), String>>),
}

/// Writes the recording's messages, uncompressed, to one file.
pub(super) struct UncompressedFileSink {
    tx: Mutex<Option<Sender<Cmd>>>,
    writer: Mutex<Option<JoinHandle<()>>>,
}

/// Where the writer thread keeps its first error (also after the sink is gone, for the footer).
pub(super) type ErrorSlot = Arc<Mutex<Option<String>>>;

impl UncompressedFileSink {
    /// Creates `path` (an existing file is replaced) and starts the writer thread. The slot
    /// holds the first error of the writer thread: an append error is also returned by the next
    /// flush, a footer error (written when the sink is dropped) only there.
    pub(super) fn create(path: &Path) -> Result<(Self, ErrorSlot), String> {
        let file = File::create(path).map_err(|e| e.to_string())?;
        let options = EncodingOptions::PROTOBUF_UNCOMPRESSED;
        let encoder = Encoder::new_eager(CrateVersion::LOCAL, options, BufWriter::new(file))
            .map_err(|e| e.to_string())?;
        let (tx, rx) = bounded(QUEUE_MESSAGES);
        let error: ErrorSlot = Arc::new(Mutex::new(None));
        let writer = std::thread::Builder::new()
            .name("tracksim-rrd-file".into())
            .spawn({
                let error = Arc::clone(&error);
                move || write_all(encoder, rx, &error)
            })
            .map_err(|e| e.to_string())?;
        let sink = Self {
            tx: Mutex::new(Some(tx)),
            writer: Mutex::new(Some(writer)),
        };
        Ok((sink, error))
    }
}

fn note(error: &Mutex<Option<String>>, message: String) {
    if let Ok(mut e) = error.lock() {
        e.get_or_insert(message);
    }
}

/// The writer thread: encodes every message until the channel closes, then the footer.
fn write_all(
    mut encoder: Encoder<BufWriter<File>>,
    rx: Receiver<Cmd>,
    error: &Mutex<Option<String>>,
) {
    let mut failed = false;
    for cmd in rx {
        match cmd {
            Cmd::Msg(msg) => {
                if !failed {
                    if let Err(e) = encoder.append(&msg) {
                        note(error, e.to_string());
                        failed = true;
                    }
                }
            }
            Cmd::Flush(done) => {
                let result = if failed {
                    Err(error
                        .lock()
                        .ok()
                        .and_then(|e| e.clone())
                        .unwrap_or_else(|| "write failed".into()))
                } else {
                    encoder.flush_blocking().map_err(|e| e.to_string())
                };
                let _ = done.send(result);
            }
        }
    }
    if !failed {
        if let Err(e) = encoder.finish() {
            note(error, e.to_string());
        }
    }
}

impl LogSink for UncompressedFileSink {
    fn send(&self, msg: LogMsg) {
        if let Ok(tx) = self.tx.lock() {
            if let Some(tx) = tx.as_ref() {
                // A closed channel means the sink is shutting down: the message has nowhere to go.
                let _ = tx.send(Cmd::Msg(msg));
            }
        }
    }

    fn flush_blocking(&self, timeout: Duration) -> Result<(), SinkFlushError> {
        let (done_tx, done_rx) = bounded(1);
        let sent = self
            .tx
            .lock()
            .ok()
            .and_then(|tx| tx.as_ref().map(|tx| tx.send(Cmd::Flush(done_tx)).is_ok()))
            .unwrap_or(false);
        if !sent {
            return Err(SinkFlushError::failed("the file writer has stopped"));
        }
        match done_rx.recv_timeout(timeout) {
            Ok(Ok(())) => Ok(()),
            Ok(Err(message)) => Err(SinkFlushError::failed(message)),
            Err(_) => Err(SinkFlushError::Timeout),
        }
    }

    fn defers_finalization_to_shutdown(&self) -> bool {
        true
    }
}

impl Drop for UncompressedFileSink {
    /// Closes the channel and waits for the writer to write the footer, so the file is
    /// complete when the sink is gone.
    fn drop(&mut self) {
        if let Ok(mut tx) = self.tx.lock() {
            tx.take();
        }
        if let Ok(mut w) = self.writer.lock() {
            if let Some(handle) = w.take() {
                let _ = handle.join();
            }
        }
    }
}
