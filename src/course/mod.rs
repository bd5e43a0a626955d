//! The course: a centreline imported from CSV, GPX or a segment spec (TOML), resampled at 1 m
//! of plan arc length with curvature and grade per sample, and the drivers' [`PathPreview`].
//!
//! - Import: [`import_csv::read_csv`] (columns `easting_m,northing_m,elevation_m`, `#`
//!   comments for provenance), [`import_gpx::read_gpx`] (track points projected WGS-84 ->
//!   ECEF -> local ENU about the first point, [`geodesy`]), and the segment spec for designed
//!   courses ([`segments`]: straights, arcs, turns with clothoid ends, clothoids, lane changes,
//!   grades or an elevation expression; closure solved for loops).
//! - Measured points are smoothed before curvature is taken ([`smooth`]: a cubic smoothing
//!   spline in Whittaker form whose cut-off follows from the noise estimated in the points) and
//!   resampled ([`resample`]). Designed courses are sampled exactly.
//! - [`gps`] samples a designed course as a GPS receiver would (fix spacing, white and
//!   Gauss-Markov position noise, seeded) and refits the fixes with the importer.
//! - The samples are stored once as a struct of arrays ([`Course::stations_m`],
//!   [`Course::curvature_per_m`], [`Course::grade`], ...); [`PathPreview::point_at`] interpolates
//!   them and [`PathPreview::project`] finds a pose's station, offset and heading error in
//!   constant time from a hint.
//!
//! Stations are plan arc length from the start, m; on a loop they wrap at [`Course::length_m`].
//! Curvature is positive turning left, grade positive uphill, both in the driving direction:
//! [`Course::reversed`] drives the other way and flips both signs.

pub mod builtin;
pub mod design;
pub mod elevation;
pub mod error;
pub mod generate;
pub mod geodesy;
pub mod geometry;
pub mod gps;
pub mod import_csv;
pub mod import_gpx;
mod piece;
pub mod projection;
pub mod resample;
mod samples;
pub mod segments;
pub mod smooth;
mod straightened;
pub mod track;

pub use error::{CourseError, PointRef};
pub use geometry::{CourseStats, Turn};
pub use resample::{Smoothing, SmoothingReport};
pub use samples::SAMPLE_SPACING_M;
pub use track::{Closure, Track};

use drivers::path::{PathPoint, PathPreview, Projection};
use samples::Samples;
use std::path::Path;

/// The tightest bend any course may have, m. A tracked vehicle can pivot (R = 0), but a
/// centreline tighter than 1 m is not a path to follow: in imported data it is a fold or a spike
/// that survived smoothing.
pub const MIN_COURSE_RADIUS_M: f64 = 1.0;

/// The longest course accepted, m (1000 km: a million samples, 56 MB of arrays). Anything
/// longer is a stray point or a unit mix-up, and would only exhaust memory.
pub const MAX_COURSE_LENGTH_M: f64 = 1.0e6;

/// Options for importing measured points (CSV, GPX).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImportOptions {
    /// How much to smooth.
    pub smoothing: Smoothing,
    /// Accept a path that crosses itself (a figure-eight).
    pub allow_crossings: bool,
    /// Override the file's (or the detected) closure.
    pub closed: Option<bool>,
}

/// The sense in which a loop is driven.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Direction {
    /// Counter-clockwise seen from above (left turns dominate, total turning +360 degrees).
    Ccw,
    /// Clockwise (total turning -360 degrees).
    Cw,
    /// An open course, or a loop with no net turning (figure-eight).
    Neither,
}

/// A course centreline, sampled at uniform spacing of (at most) 1 m of plan arc length.
#[derive(Debug, Clone)]
pub struct Course {
    name: String,
    source: String,
    file: String,
    closure: Closure,
    reversed: bool,
    samples: Samples,
    stats: CourseStats,
    smoothing: Option<SmoothingReport>,
    /// Station of each input point or segment start, for naming places in errors.
    ref_stations: Vec<(f64, PointRef)>,
}

/// The input location for station `s`: the segment containing it (designed) or the nearest
/// input point (measured).
fn locate_ref(refs: &[(f64, PointRef)], s: f64, containing: bool) -> PointRef {
    if refs.is_empty() {
        return PointRef::Key(String::from("?"));
    }
    let i = refs.partition_point(|r| r.0 <= s);
    if containing {
        return refs[i.saturating_sub(1)].1.clone();
    }
    let cand = [i.saturating_sub(1), i.min(refs.len() - 1)];
    let best = cand
        .into_iter()
        .min_by(|&a, &b| (refs[a].0 - s).abs().total_cmp(&(refs[b].0 - s).abs()))
        .expect("two candidates");
    refs[best].1.clone()
}

/// Everything a course is built from.
struct Parts {
    name: String,
    source: String,
    file: String,
    closure: Closure,
    samples: Samples,
    smoothing: Option<SmoothingReport>,
    ref_stations: Vec<(f64, PointRef)>,
    allow_crossings: bool,
    designed: bool,
}

impl Course {
    /// Checks the samples (no bend tighter than [`MIN_COURSE_RADIUS_M`], no self-crossing unless
    /// allowed) and computes the statistics.
    fn finish(p: Parts) -> Result<Course, CourseError> {
        let s = &p.samples;
        let kmax = 1.0 / MIN_COURSE_RADIUS_M;
        if let Some(i) = s
            .curvature_per_m
            .iter()
            .position(|k| k.is_nan() || k.abs() > kmax)
        {
            return Err(CourseError::TooSharp {
                file: p.file.clone(),
                at: locate_ref(&p.ref_stations, s.station_m[i], p.designed),
                station_m: s.station_m[i],
                radius_m: 1.0 / s.curvature_per_m[i].abs(),
                min_radius_m: MIN_COURSE_RADIUS_M,
            });
        }
        if !p.allow_crossings {
            if let Some((i, j, x, y)) = geometry::first_self_intersection(s) {
                let (sa, sb) = (s.station_m[i], s.station_m[j]);
                return Err(CourseError::SelfIntersects {
                    file: p.file.clone(),
                    x_m: x,
                    y_m: y,
                    station_a_m: sa,
                    station_b_m: sb,
                    at_a: locate_ref(&p.ref_stations, sa, p.designed),
                    at_b: locate_ref(&p.ref_stations, sb, p.designed),
                });
            }
        }
        let stats = geometry::stats(s);
        Ok(Course {
            name: p.name,
            source: p.source,
            file: p.file,
            closure: p.closure,
            reversed: false,
            samples: p.samples,
            stats,
            smoothing: p.smoothing,
            ref_stations: p.ref_stations,
        })
    }

    /// Loads a course file, choosing the format by extension: `.csv`, `.gpx` or `.toml`.
    pub fn load(path: impl AsRef<Path>) -> Result<Course, CourseError> {
        Self::load_with(path, &ImportOptions::default())
    }

    /// [`Course::load`] with import options (they apply to CSV and GPX; a TOML spec carries its
    /// own `closed` and `allow_crossings`).
    pub fn load_with(path: impl AsRef<Path>, opts: &ImportOptions) -> Result<Course, CourseError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase())
            .unwrap_or_default();
        if !matches!(ext.as_str(), "csv" | "gpx" | "toml") {
            return Err(CourseError::UnknownFormat {
                file,
                extension: ext,
            });
        }
        let text = std::fs::read_to_string(path).map_err(|e| CourseError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        match ext.as_str() {
            "csv" => Self::from_csv_str(&file, &text, opts),
            "gpx" => Self::from_gpx_str(&file, &text, opts),
            _ => Self::from_toml_str(&file, &text),
        }
    }

    /// A built-in course by name (see [`Course::builtin_names`]).
    pub fn builtin(name: &str) -> Result<Course, CourseError> {
        let (_, file, text) = builtin::BUILTIN
            .iter()
            .find(|b| b.0 == name)
            .ok_or_else(|| CourseError::UnknownBuiltin {
                name: name.to_string(),
                available: Self::builtin_names().join(", "),
            })?;
        Self::from_toml_str(&format!("<embedded {file}>"), text)
    }

    /// Names of the built-in courses.
    pub fn builtin_names() -> Vec<&'static str> {
        builtin::BUILTIN.iter().map(|b| b.0).collect()
    }

    /// A designed course from segment-spec TOML `text` (`file` names it in errors).
    pub fn from_toml_str(file: &str, text: &str) -> Result<Course, CourseError> {
        let d = design::build(file, text)?;
        let closure = if d.spec.closed {
            Closure::Declared
        } else {
            Closure::Open
        };
        Self::finish(Parts {
            name: d.spec.name.clone(),
            source: d.spec.source.trim().to_string(),
            file: file.to_string(),
            closure,
            samples: d.samples,
            smoothing: None,
            ref_stations: d.ref_stations,
            allow_crossings: d.spec.allow_crossings,
            designed: true,
        })
    }

    /// A course from CSV `text` (`file` names it in errors).
    pub fn from_csv_str(
        file: &str,
        text: &str,
        opts: &ImportOptions,
    ) -> Result<Course, CourseError> {
        Self::from_track(&import_csv::read_csv(file, text)?, opts)
    }

    /// A course from GPX `text` (`file` names it in errors).
    pub fn from_gpx_str(
        file: &str,
        text: &str,
        opts: &ImportOptions,
    ) -> Result<Course, CourseError> {
        Self::from_track(&import_gpx::read_gpx(file, text)?, opts)
    }

    /// A course from imported points: cleaned, smoothed, resampled, checked.
    pub fn from_track(track: &Track, opts: &ImportOptions) -> Result<Course, CourseError> {
        let mut t = track.clone();
        if opts.closed.is_some() {
            t.closed = opts.closed;
        }
        let clean = t.clean()?;
        let r =
            resample::resample(&clean, opts.smoothing).map_err(|_| CourseError::TooFewPoints {
                file: t.file.clone(),
                found: clean.points.len(),
                needed: track::MIN_TRACK_POINTS,
            })?;
        Self::finish(Parts {
            name: t.name.clone(),
            source: t.source.clone(),
            file: t.file.clone(),
            closure: clean.closure,
            samples: r.samples,
            smoothing: Some(r.report),
            ref_stations: r.ref_stations,
            allow_crossings: opts.allow_crossings,
            designed: false,
        })
    }

    /// The same course driven the other way round: station 0 stays at the start point of a
    /// loop (the finish of an open course becomes its start); curvature and grade change sign.
    pub fn reversed(&self) -> Course {
        let samples = self.samples.reversed();
        let len = samples.length_m();
        let mut refs: Vec<(f64, PointRef)> = self
            .ref_stations
            .iter()
            .map(|(s, r)| {
                let t = len - s;
                (
                    if self.is_closed() {
                        t.rem_euclid(len)
                    } else {
                        t
                    },
                    r.clone(),
                )
            })
            .collect();
        refs.sort_by(|a, b| a.0.total_cmp(&b.0));
        Course {
            name: self.name.clone(),
            source: self.source.clone(),
            file: self.file.clone(),
            closure: self.closure,
            reversed: !self.reversed,
            stats: geometry::stats(&samples),
            samples,
            smoothing: self.smoothing,
            ref_stations: refs,
        }
    }

    /// Length, m (as [`PathPreview::length_m`]).
    pub fn length_m(&self) -> f64 {
        self.samples.length_m()
    }

    /// True for a closed loop (as [`PathPreview::is_closed`]).
    pub fn is_closed(&self) -> bool {
        self.samples.closed
    }

    /// Course name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Where the geometry comes from (the file's header comment or `source` key).
    pub fn source(&self) -> &str {
        &self.source
    }

    /// The file it was loaded from (`<embedded ...>` for a built-in).
    pub fn file(&self) -> &str {
        &self.file
    }

    /// How closure was decided.
    pub fn closure(&self) -> Closure {
        self.closure
    }

    /// True if this is the file's course driven backwards ([`Course::reversed`]).
    pub fn is_reversed(&self) -> bool {
        self.reversed
    }

    /// The driving sense of a loop.
    pub fn direction(&self) -> Direction {
        let t = self.stats.total_turning_rad;
        if !self.is_closed() || t.abs() < std::f64::consts::PI {
            Direction::Neither
        } else if t > 0.0 {
            Direction::Ccw
        } else {
            Direction::Cw
        }
    }

    /// Spacing of the samples, m (at most [`SAMPLE_SPACING_M`], dividing the length evenly).
    pub fn spacing_m(&self) -> f64 {
        self.samples.spacing_m
    }

    /// Number of samples (intervals + 1; on a loop the last repeats the first).
    pub fn sample_count(&self) -> usize {
        self.samples.x_m.len()
    }

    /// Index of the sample nearest `station_m` (wrapped on a loop, clamped otherwise).
    pub fn sample_index(&self, station_m: f64) -> usize {
        let n = self.samples.intervals();
        let len = self.length_m();
        let s = if self.is_closed() {
            station_m.rem_euclid(len)
        } else {
            station_m.clamp(0.0, len)
        };
        let i = (s / self.samples.spacing_m).round() as usize;
        if self.is_closed() && i == n {
            0
        } else {
            i.min(n)
        }
    }

    /// Station of each sample, m.
    pub fn stations_m(&self) -> &[f64] {
        &self.samples.station_m
    }
    /// East of each sample, m.
    pub fn x_m(&self) -> &[f64] {
        &self.samples.x_m
    }
    /// North of each sample, m.
    pub fn y_m(&self) -> &[f64] {
        &self.samples.y_m
    }
    /// Elevation of each sample, m.
    pub fn z_m(&self) -> &[f64] {
        &self.samples.z_m
    }
    /// Heading of each sample, rad, counter-clockwise from east, in (-pi, pi].
    pub fn heading_rad(&self) -> &[f64] {
        &self.samples.heading_rad
    }
    /// Signed curvature at each sample, 1/m (positive left): what the quasi-dynamic method
    /// reads per metre.
    pub fn curvature_per_m(&self) -> &[f64] {
        &self.samples.curvature_per_m
    }
    /// Grade (rise over run) at each sample, positive uphill in the driving direction.
    pub fn grade(&self) -> &[f64] {
        &self.samples.grade
    }

    /// Summary statistics (turns, smallest radius, grades).
    pub fn stats(&self) -> &CourseStats {
        &self.stats
    }

    /// What smoothing did to imported points (`None` for a designed course).
    pub fn smoothing(&self) -> Option<&SmoothingReport> {
        self.smoothing.as_ref()
    }

    /// Smallest plan distance between two parts of the course more than `min_separation_m`
    /// apart along it: `(distance_m, station_a_m, station_b_m)`. O(n^2); for checks, not steps.
    pub fn min_clearance_m(&self, min_separation_m: f64) -> (f64, f64, f64) {
        geometry::min_clearance(&self.samples, min_separation_m)
    }

    /// [`PathPreview::project`] that also returns how many centreline segments it examined
    /// (bounded with a hint, all of them without).
    pub fn project_counted(
        &self,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        hint_station_m: Option<f64>,
    ) -> (Projection, usize) {
        projection::project(&self.samples, x_m, y_m, heading_rad, hint_station_m)
    }
}

impl PathPreview for Course {
    fn length_m(&self) -> f64 {
        self.samples.length_m()
    }

    fn is_closed(&self) -> bool {
        self.samples.closed
    }

    fn point_at(&self, station_m: f64) -> PathPoint {
        projection::point_at(&self.samples, station_m)
    }

    fn curvature_at(&self, station_m: f64) -> f64 {
        projection::curvature_at(&self.samples, station_m)
    }

    fn position_at(&self, station_m: f64) -> (f64, f64) {
        projection::position_at(&self.samples, station_m)
    }

    fn project(
        &self,
        x_m: f64,
        y_m: f64,
        heading_rad: f64,
        hint_station_m: Option<f64>,
    ) -> Projection {
        projection::project(&self.samples, x_m, y_m, heading_rad, hint_station_m).0
    }
}
