//! The course loader's error: every variant names the file and where in it the problem is
//! (CSV line, GPX track point, TOML key or course station) and what was expected.

use crate::validate::SpecError;
use std::fmt;
use thiserror::Error;

/// Where in an input file a problem sits.
#[derive(Debug, Clone, PartialEq)]
pub enum PointRef {
    /// A line of a text file (1-based).
    Line(u64),
    /// A GPX track point: its index among all track points (0-based) and, when it could be
    /// found in the text, its line (1-based).
    TrackPoint {
        /// Index among all track points of the file, 0-based.
        index: usize,
        /// Line of its `<trkpt` tag, 1-based, if found.
        line: Option<u64>,
    },
    /// A TOML key (dotted path, e.g. `segment[3].radius_m`).
    Key(String),
}

impl fmt::Display for PointRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PointRef::Line(l) => write!(f, "line {l}"),
            PointRef::TrackPoint {
                index,
                line: Some(l),
            } => write!(f, "track point {index} (line {l})"),
            PointRef::TrackPoint { index, line: None } => write!(f, "track point {index}"),
            PointRef::Key(k) => write!(f, "key `{k}`"),
        }
    }
}

/// A problem loading, importing or building a course.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum CourseError {
    /// The file could not be read.
    #[error("{file}: cannot read the file: {message}")]
    Io {
        /// File name.
        file: String,
        /// What the operating system said.
        message: String,
    },
    /// The file name does not end in a known course format.
    #[error("{file}: unknown course format `{extension}`: expected a .csv, .gpx or .toml file")]
    UnknownFormat {
        /// File name.
        file: String,
        /// The extension found (may be empty).
        extension: String,
    },
    /// No built-in course of that name.
    #[error("no built-in course named `{name}`: the built-in courses are {available}")]
    UnknownBuiltin {
        /// The name asked for.
        name: String,
        /// The names there are, comma-separated.
        available: String,
    },
    /// The CSV reader could not read a record.
    #[error("{file}: {at}: {message}")]
    Csv {
        /// File name.
        file: String,
        /// Where.
        at: PointRef,
        /// What went wrong and what was expected.
        message: String,
    },
    /// The CSV file's first non-comment line is not the column header.
    #[error("{file}: {at}: missing header: expected the column names `easting_m,northing_m,elevation_m`, found `{found}`")]
    MissingHeader {
        /// File name.
        file: String,
        /// Where the header should be.
        at: PointRef,
        /// The line found there.
        found: String,
    },
    /// A field that must hold a finite number does not.
    #[error("{file}: {at}: `{field}` must be a finite number, found `{value}`")]
    BadNumber {
        /// File name.
        file: String,
        /// Where.
        at: PointRef,
        /// Column or attribute name.
        field: String,
        /// The text found.
        value: String,
    },
    /// The GPX text could not be parsed.
    #[error("{file}: GPX parse error{}: {message}", at.as_ref().map(|a| format!(" at {a}")).unwrap_or_default())]
    Gpx {
        /// File name.
        file: String,
        /// Where, when it could be found.
        at: Option<PointRef>,
        /// What the parser said.
        message: String,
    },
    /// A latitude outside [-90, 90] degrees.
    #[error("{file}: {at}: latitude {value} is outside [-90, 90] degrees")]
    LatitudeOutOfRange {
        /// File name.
        file: String,
        /// Where.
        at: PointRef,
        /// The latitude found, degrees.
        value: f64,
    },
    /// A GPX file without any track point.
    #[error("{file}: the GPX file holds no track (<trk> with <trkpt> points); found {waypoints} waypoints and {routes} routes, which are not read as a course")]
    NoTrack {
        /// File name.
        file: String,
        /// Number of `<wpt>` found.
        waypoints: usize,
        /// Number of `<rte>` found.
        routes: usize,
    },
    /// Some track points have an elevation and some do not.
    #[error("{file}: {at}: elevation (<ele>) missing; give it on every track point or on none (none means a level course)")]
    MissingElevation {
        /// File name.
        file: String,
        /// The first point without one.
        at: PointRef,
    },
    /// No points at all.
    #[error("{file}: no course points found (expected at least {needed})")]
    Empty {
        /// File name.
        file: String,
        /// How many points a course needs.
        needed: usize,
    },
    /// Too few distinct points after dropping exact duplicates.
    #[error("{file}: only {found} distinct point(s) after dropping exact repeats; a course needs at least {needed}")]
    TooFewPoints {
        /// File name.
        file: String,
        /// Distinct points found.
        found: usize,
        /// Needed.
        needed: usize,
    },
    /// Every point lies at the same place.
    #[error(
        "{file}: all {count} points coincide at east {x_m} m, north {y_m} m: a course needs extent"
    )]
    AllPointsCoincide {
        /// File name.
        file: String,
        /// Number of points.
        count: usize,
        /// East, m.
        x_m: f64,
        /// North, m.
        y_m: f64,
    },
    /// The path reverses direction between consecutive points.
    #[error("{file}: {at}: the course folds back on itself (turns by {angle_deg:.0} degrees between consecutive points, more than the {limit_deg:.0} allowed)")]
    FoldsBack {
        /// File name.
        file: String,
        /// The point where it turns back.
        at: PointRef,
        /// The turn between the chords in and out of that point, degrees.
        angle_deg: f64,
        /// The largest turn accepted, degrees.
        limit_deg: f64,
    },
    /// Two parts of the path cross (or touch).
    #[error("{file}: the course crosses itself at east {x_m:.1} m, north {y_m:.1} m: station {station_a_m:.1} m (near {at_a}) meets station {station_b_m:.1} m (near {at_b}); a course meant to cross itself (figure-eight) must say `allow_crossings = true`")]
    SelfIntersects {
        /// File name.
        file: String,
        /// East of the crossing, m.
        x_m: f64,
        /// North of the crossing, m.
        y_m: f64,
        /// The earlier station, m.
        station_a_m: f64,
        /// The later station, m.
        station_b_m: f64,
        /// Input location nearest the earlier station.
        at_a: PointRef,
        /// Input location nearest the later station.
        at_b: PointRef,
    },
    /// A bend tighter than any course may have.
    #[error("{file}: near {at}: the centreline bends with radius {radius_m:.2} m at station {station_m:.1} m, below the {min_radius_m} m a course may have (a fold or a spike in the data?)")]
    TooSharp {
        /// File name.
        file: String,
        /// Input location nearest the bend.
        at: PointRef,
        /// Station, m.
        station_m: f64,
        /// Radius found, m.
        radius_m: f64,
        /// Smallest radius accepted, m.
        min_radius_m: f64,
    },
    /// Longer than any course the loader accepts (a unit mix-up or a stray point far away).
    #[error("{file}: the course is {length_m:.0} m long, more than the {max_m:.0} m a course may be (a stray point, or coordinates in the wrong unit?)")]
    TooLong {
        /// File name.
        file: String,
        /// Length found, m.
        length_m: f64,
        /// Longest accepted, m.
        max_m: f64,
    },
    /// A segment-spec (TOML) problem: parse error or a key out of range.
    #[error(transparent)]
    Spec(#[from] SpecError),
}

impl CourseError {
    /// The file the error is about (empty for [`CourseError::UnknownBuiltin`]).
    pub fn file(&self) -> &str {
        match self {
            CourseError::Io { file, .. }
            | CourseError::UnknownFormat { file, .. }
            | CourseError::Csv { file, .. }
            | CourseError::MissingHeader { file, .. }
            | CourseError::BadNumber { file, .. }
            | CourseError::Gpx { file, .. }
            | CourseError::LatitudeOutOfRange { file, .. }
            | CourseError::NoTrack { file, .. }
            | CourseError::MissingElevation { file, .. }
            | CourseError::Empty { file, .. }
            | CourseError::TooFewPoints { file, .. }
            | CourseError::AllPointsCoincide { file, .. }
            | CourseError::FoldsBack { file, .. }
            | CourseError::SelfIntersects { file, .. }
            | CourseError::TooSharp { file, .. }
            | CourseError::TooLong { file, .. } => file,
            CourseError::Spec(SpecError::Parse { file, .. })
            | CourseError::Spec(SpecError::Invalid { file, .. }) => file,
            CourseError::UnknownBuiltin { .. } => "",
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_name_file_and_place() {
        let e = CourseError::BadNumber {
            file: "a.csv".into(),
            at: PointRef::Line(7),
            field: "northing_m".into(),
            value: "NaN".into(),
        };
        let s = e.to_string();
        assert!(
            s.starts_with("a.csv: line 7:") && s.contains("northing_m"),
            "{s}"
        );
        let g = CourseError::Gpx {
            file: "t.gpx".into(),
            at: Some(PointRef::TrackPoint {
                index: 3,
                line: Some(12),
            }),
            message: "x".into(),
        };
        assert!(g.to_string().contains("track point 3 (line 12)"), "{g}");
        assert_eq!(g.file(), "t.gpx");
    }
}
