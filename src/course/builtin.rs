//! Courses embedded in the binary (`include_str!`), so a bare run works from any folder.

/// `(name, file name, TOML text)` of every built-in course.
pub(crate) const BUILTIN: &[(&str, &str, &str)] = &[
    (
        "munson",
        "courses/munson.toml",
        include_str!("../../courses/munson.toml"),
    ),
    (
        "straight-2km",
        "courses/straight-2km.toml",
        include_str!("../../courses/straight-2km.toml"),
    ),
    (
        "circle-50m",
        "courses/circle-50m.toml",
        include_str!("../../courses/circle-50m.toml"),
    ),
    (
        "figure-eight",
        "courses/figure-eight.toml",
        include_str!("../../courses/figure-eight.toml"),
    ),
    (
        "grade-ramp",
        "courses/grade-ramp.toml",
        include_str!("../../courses/grade-ramp.toml"),
    ),
    (
        "double-lane-change",
        "courses/double-lane-change.toml",
        include_str!("../../courses/double-lane-change.toml"),
    ),
];

/// The embedded Munson stand-in's file name and text (the calibration's default input).
pub const MUNSON: (&str, &str) = (
    "courses/munson.toml",
    include_str!("../../courses/munson.toml"),
);
