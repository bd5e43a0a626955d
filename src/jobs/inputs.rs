//! Loading a run's inputs by name or path, with the errors the commands print.

use std::path::Path;

use crate::course::{Course, Direction};
use crate::sim::files::driver_file::DriverFile;

/// Loads a built-in course (`munson`, `straight-2km`, ...) or a CSV / GPX / segment-TOML file,
/// turned `direction` round when one is asked (a loop is reversed when it runs the other way).
pub fn load_course(name_or_path: &str, direction: Option<Direction>) -> anyhow::Result<Course> {
    let mut course = if Course::builtin_names().contains(&name_or_path) {
        Course::builtin(name_or_path)?
    } else {
        Course::load(name_or_path)?
    };
    if let Some(want) = direction {
        match course.direction() {
            Direction::Neither => anyhow::bail!(
                "--direction needs a closed loop with net turning; `{name_or_path}` has none"
            ),
            have if have != want => course = course.reversed(),
            _ => {}
        }
    }
    Ok(course)
}

/// The embedded driver file (`drivers/pid-follower.toml`) or the named one, validated.
pub fn load_driver(path: Option<&Path>) -> anyhow::Result<DriverFile> {
    Ok(match path {
        None => DriverFile::embedded().clone(),
        Some(p) => DriverFile::load(p)?,
    })
}

/// Checks a list of target speeds, km/h: at least one, each positive and finite. The message
/// names the first bad value as `tracksim`'s `--speeds` option does.
pub fn check_speeds(speeds_kph: &[f64]) -> Result<(), String> {
    if speeds_kph.is_empty() {
        return Err("give at least one speed".into());
    }
    match speeds_kph.iter().find(|v| !(v.is_finite() && **v > 0.0)) {
        Some(v) => Err(format!("`{v}` is not a positive speed in km/h")),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speeds_must_be_positive_and_finite() {
        assert!(check_speeds(&[15.0, 30.0]).is_ok());
        assert_eq!(check_speeds(&[]).unwrap_err(), "give at least one speed");
        assert_eq!(
            check_speeds(&[30.0, -5.0]).unwrap_err(),
            "`-5` is not a positive speed in km/h"
        );
        assert!(check_speeds(&[f64::NAN]).is_err());
    }

    #[test]
    fn an_open_course_has_no_direction() {
        let e = load_course("straight-2km", Some(Direction::Cw)).unwrap_err();
        assert!(e.to_string().contains("needs a closed loop"), "{e}");
        let cw = load_course("munson", Some(Direction::Cw)).unwrap();
        let ccw = load_course("munson", Some(Direction::Ccw)).unwrap();
        assert_eq!(cw.direction(), Direction::Cw);
        assert_eq!(ccw.direction(), Direction::Ccw);
    }
}
