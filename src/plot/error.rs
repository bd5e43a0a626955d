//! What can go wrong while drawing a chart. Every error names the file or folder it concerns.

use std::path::{Path, PathBuf};

use thiserror::Error;

/// An error of [`super::line_chart`] or [`super::plot_dir`].
#[derive(Debug, Error)]
pub enum PlotError {
    /// The output folder could not be created or is not a writable folder.
    #[error("cannot write plots into `{path}`: {message}")]
    Dir {
        /// The folder.
        path: PathBuf,
        /// What the operating system said.
        message: String,
    },
    /// Drawing or encoding the PNG failed (bad directory, no permission, disk full).
    #[error("cannot write plot `{path}`: {message}")]
    Write {
        /// The PNG file.
        path: PathBuf,
        /// What the operating system, encoder or plotting library said.
        message: String,
    },
    /// There is nothing finite to draw: every series is empty or holds only NaN/infinite values.
    #[error("plot `{path}` has no finite data point to draw")]
    NoData {
        /// The PNG file that was not written.
        path: PathBuf,
    },
    /// A logarithmic axis was asked for but some point has a value at or below zero there.
    #[error("plot `{path}`: the logarithmic {axis} axis needs positive values, series `{series}` has {value}")]
    NonPositiveLog {
        /// The PNG file that was not written.
        path: PathBuf,
        /// `x` or `y`.
        axis: &'static str,
        /// The series holding the value.
        series: String,
        /// The offending value.
        value: f64,
    },
    /// The embedded font could not be registered (a corrupt build).
    #[error("the embedded plot font is not a valid TrueType font")]
    Font,
}

impl PlotError {
    /// The [`PlotError::Write`] error of `path` for a message: what a drawing or encoding call
    /// maps its error through.
    pub(crate) fn writing(path: &Path) -> impl Fn(String) -> PlotError + '_ {
        move |message| PlotError::Write {
            path: path.to_path_buf(),
            message,
        }
    }
}
