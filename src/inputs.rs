//! Every kind of input file tracksim reads, each with the parser the command line uses on it.
//!
//! The fuzz targets (`fuzz/`) and their regression tests (`tests/fuzz_regressions.rs`) drive
//! these, so what is fuzzed is exactly what a user's file goes through: the text is parsed,
//! validated and built (a course is resampled and checked, a vehicle's every subsystem built).

use crate::course::{Course, ImportOptions};
use crate::sim::files::driver_file::DriverFile;
use crate::vehicle::model::Vehicle;

/// A kind of input file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A course centreline as CSV (`--course-file F.csv`).
    CourseCsv,
    /// A course centreline as GPX (`--course-file F.gpx`).
    CourseGpx,
    /// A designed course as segment TOML (`--course-file F.toml`).
    CourseToml,
    /// A vehicle file (`--vehicle F.toml`).
    Vehicle,
    /// A driver file (`--driver F.toml`).
    Driver,
    /// A course descriptor (`tracksim course generate F.toml`): parsed, checked, and its
    /// course 0 of seed 0 generated and loaded.
    CourseDescriptor,
    /// An ensemble samples file (`tracksim ensemble --shard I/N --out F`, read by `ensemble
    /// merge F...`).
    EnsembleSamples,
}

impl InputKind {
    /// Every kind.
    pub const ALL: [InputKind; 7] = [
        InputKind::CourseCsv,
        InputKind::CourseGpx,
        InputKind::CourseToml,
        InputKind::Vehicle,
        InputKind::Driver,
        InputKind::CourseDescriptor,
        InputKind::EnsembleSamples,
    ];

    /// The kind's short name (the fuzz target's and the corpus folder's name).
    pub fn name(self) -> &'static str {
        match self {
            InputKind::CourseCsv => "course_csv",
            InputKind::CourseGpx => "course_gpx",
            InputKind::CourseToml => "course_toml",
            InputKind::Vehicle => "vehicle_toml",
            InputKind::Driver => "driver_toml",
            InputKind::CourseDescriptor => "course_descriptor",
            InputKind::EnsembleSamples => "ensemble_samples",
        }
    }

    /// A file name of the kind's extension, for error messages.
    pub fn file_name(self) -> &'static str {
        match self {
            InputKind::CourseCsv => "input.csv",
            InputKind::CourseGpx => "input.gpx",
            InputKind::CourseToml => "course.toml",
            InputKind::Vehicle => "vehicle.toml",
            InputKind::Driver => "driver.toml",
            InputKind::CourseDescriptor => "descriptor.toml",
            InputKind::EnsembleSamples => "shard.json",
        }
    }

    /// Parses, validates and builds `text` as a file called `file` of this kind, as the command
    /// line does; the error is the message a user would see.
    pub fn load(self, file: &str, text: &str) -> Result<(), String> {
        let opts = ImportOptions::default();
        match self {
            InputKind::CourseCsv => Course::from_csv_str(file, text, &opts).map(drop),
            InputKind::CourseGpx => Course::from_gpx_str(file, text, &opts).map(drop),
            InputKind::CourseToml => Course::from_toml_str(file, text).map(drop),
            InputKind::Vehicle => {
                return Vehicle::load(file, text)
                    .map(drop)
                    .map_err(|e| e.to_string())
            }
            InputKind::Driver => {
                return DriverFile::parse(file, text)
                    .map(drop)
                    .map_err(|e| e.to_string())
            }
            InputKind::CourseDescriptor => {
                return crate::course::generate::generate_all(file, text, 0, 1)
                    .map(drop)
                    .map_err(|e| e.to_string())
            }
            InputKind::EnsembleSamples => {
                return crate::ensemble::samples_file::parse(file, text)
                    .map(drop)
                    .map_err(|e| e.to_string())
            }
        }
        .map_err(|e| e.to_string())
    }

    /// What a fuzz target checks of one input: bytes that are not UTF-8 are refused before any
    /// parser sees them (as reading the file does); otherwise [`InputKind::load`] must return,
    /// and an error must name the file. Panics when that fails, which the fuzzer reports.
    pub fn check(self, bytes: &[u8]) {
        let Ok(text) = std::str::from_utf8(bytes) else {
            return;
        };
        let file = self.file_name();
        if let Err(message) = self.load(file, text) {
            assert!(
                message.contains(file),
                "the error does not name the file: {message}"
            );
        }
    }
}
