//! What can go wrong while recording. Every I/O error names the path or address it concerns.

use std::path::PathBuf;

use thiserror::Error;

/// An error of a recorder.
#[derive(Debug, Error)]
pub enum RecordError {
    /// The output file could not be created (bad directory, no permission).
    #[error("cannot create recording `{path}`: {message}")]
    Create {
        /// The file the recorder tried to create.
        path: PathBuf,
        /// What the operating system or encoder said.
        message: String,
    },
    /// Writing or flushing the output failed (disk full, file removed). What was written before
    /// the failure stays in the file.
    #[error("writing recording `{path}` failed: {message}")]
    Write {
        /// The file being written.
        path: PathBuf,
        /// What the operating system or encoder said.
        message: String,
    },
    /// The live viewer address was not a valid Rerun gRPC proxy URL, or the stream to it failed.
    #[error("streaming to viewer `{url}` failed: {message}")]
    Viewer {
        /// The gRPC URL, e.g. `rerun+http://127.0.0.1:9876/proxy`.
        url: String,
        /// What the SDK said.
        message: String,
    },
    /// A signal descriptor is malformed.
    #[error("signal `{entity}` {reason}")]
    BadSignal {
        /// The offending entity path.
        entity: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A sample row did not hold one value per signal; the row was skipped.
    #[error("sample at t = {time_s} s has {got} values, the signal set has {expected}")]
    RowLength {
        /// Time of the first offending sample, s.
        time_s: f64,
        /// Values the signal set expects.
        expected: usize,
        /// Values the row had.
        got: usize,
    },
    /// A profile's series did not have one value per distance point.
    #[error("profile `{name}` series `{series}` has {got} values for {expected} distances")]
    ProfileLength {
        /// Profile name.
        name: String,
        /// Series name.
        series: String,
        /// Number of distance points.
        expected: usize,
        /// Number of series values.
        got: usize,
    },
    /// A method was called out of order (`record` before `begin`, `begin` twice).
    #[error("recorder used out of order: {0}")]
    Order(&'static str),
    /// A decimation setting is not a positive finite number.
    #[error("bad decimation: {0}")]
    Decimation(String),
    /// The Rerun SDK rejected data (a bug in the conversion, not in the caller's input).
    #[error("rerun: {0}")]
    Rerun(String),
    /// The background writer thread panicked; the recording may be truncated.
    #[error("the recording writer thread for `{0}` panicked")]
    WriterPanicked(String),
}
