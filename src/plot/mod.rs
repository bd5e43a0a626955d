//! PNG line charts of named series (plotters, bitmap backend), for `tracksim performance --plots`
//! and `tracksim compare --plots`, and the fan and tornado charts of `tracksim ensemble --plots`.
//!
//! A chart is a title, axis labels with their units, and a slice of [`Series`], each drawn as a
//! line, a dashed line or markers (published reference values, say). Text is drawn with a font
//! embedded in the binary ([`font`]), so charts render the same on a machine with no system fonts.

pub mod chart;
pub mod compare;
pub mod ensemble;
pub mod error;
pub mod font;
pub mod performance;

pub use chart::{line_chart, plot_dir, Chart, LegendCorner, Series, SeriesStyle};
pub use compare::{write_compare_plots, ComparePlotData};
pub use error::PlotError;
pub use performance::write_performance_plots;
