//! Recorders: where the signals of a run go.
//!
//! A run declares its [`SignalSet`] (static [`Signal`] descriptors, one value per signal in each
//! sample row), picks a [`Recorder`] and calls `begin`, `record` per decimated step (see
//! [`Decimator`]), `event` for discrete happenings, `profile` for per-metre profiles and
//! `finish`. Implementations:
//!
//! - [`NullRecorder`]: nothing, at no cost;
//! - [`ColumnRecorder`]: every sample in memory, one column per signal (for in-process analysis);
//! - [`TeeRecorder`]: several of these at once;
//! - [`CsvRecorder`]: one CSV row per sample, deterministic, version-independent;
//! - [`RerunRecorder`]: a Rerun 0.36 `.rrd` file ([`RerunRecorder::to_file`]) or a live viewer
//!   ([`RerunRecorder::connect`]), columnar from a writer thread, with a blueprint.
//!
//! [`synthetic`] holds a fake run (a circle with sinusoidal signals) for tests and demos.

mod columns;
mod csv;
mod decimate;
mod error;
mod recorder;
#[cfg(feature = "rerun")]
pub mod rerun;
mod signals;
pub mod synthetic;
mod tee;

pub use self::columns::{ColumnRecorder, Columns, ColumnsHandle, RecordedEvent};
pub use self::csv::CsvRecorder;
pub use self::decimate::{Decimator, DEFAULT_RECORD_RATE_HZ};
pub use self::error::RecordError;
pub use self::recorder::{
    EventLevel, Footprint, NullRecorder, Pose2, RecordSummary, Recorder, RunMeta,
};
#[cfg(feature = "rerun")]
pub use self::rerun::{
    write_memory_recordings, MemoryLayout, MemoryRecording, OpenOn, RerunOptions, RerunRecorder,
    DEFAULT_VIEWER_URL,
};
pub use self::signals::{
    Signal, SignalSet, LOOKAHEAD_X_ENTITY, LOOKAHEAD_Y_ENTITY, RESERVED_ROOTS,
};
pub use self::tee::TeeRecorder;
