//! Courses generated from a descriptor: closed loops that do not cross themselves, drawn from
//! the bands of a descriptor file ([`descriptor`]) and written as segment TOML that every
//! command reads.
//!
//! Course `i` of seed `S` is drawn from its own random stream ([`draw::Draw`]: ChaCha8 keyed by
//! `S`, stream `i`), so it is the same bytes on every machine and whatever the count. First the
//! length and an elevation profile are drawn ([`profile`]: redrawn up to
//! [`profile::PROFILE_DRAWS`] times until it meets the elevation bands). Then each attempt draws
//! a layout ([`plan`]: turns, their angles closed to one whole turn, the straights solved for
//! closure and length), writes it ([`write`]), loads the text through the segment loader
//! (which checks closure and refuses a loop that crosses itself) and checks the clearance
//! ([`clearance`]) and that the loaded course shows the drawn number of turns and switchbacks.
//! An attempt that misses draws again from the same stream; after [`MAX_ATTEMPTS`] the error
//! names the descriptor key that failed most.

pub mod clearance;
pub mod descriptor;
pub mod draw;
pub mod plan;
pub mod profile;
pub mod write;

pub use descriptor::{Descriptor, Dist, Quantity};
pub use profile::PROFILE_DRAWS;

use std::collections::BTreeMap;

use thiserror::Error;

use super::{Course, CourseError};
use crate::validate::SpecError;
use draw::Draw;
use plan::Plan;
use profile::Profile;

/// Layout attempts per course before the descriptor is called unmeetable. On the shipped
/// Munson-like descriptor about one attempt in eight succeeds (40 courses took 339 attempts; the
/// misses came too close to themselves or crossed, or their angles or straights could not
/// close the loop), so 200 attempts all fail by chance with probability about 1e-11, and an
/// unmeetable descriptor is reported in a few seconds.
pub const MAX_ATTEMPTS: usize = 200;

/// Tolerances of the turn checks on the loaded course: a detected turn leaves out the ends of
/// its clothoids where the radius is above the turn threshold, so its angle is a little below
/// the designed one, degrees.
pub const DETECTED_ANGLE_TOL_DEG: f64 = 2.0;

/// Why one attempt did not give a course: the descriptor key it failed on and how.
#[derive(Debug, Clone, PartialEq)]
pub struct Miss {
    /// The dotted descriptor key.
    pub key: String,
    /// What went wrong.
    pub reason: String,
}

/// A problem generating courses.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum GenerateError {
    /// The descriptor could not be read, parsed or checked.
    #[error(transparent)]
    Spec(#[from] SpecError),
    /// No attempt gave a course meeting the descriptor.
    #[error("{0}")]
    Unmet(Box<Unmet>),
    /// A generated course did not load (a fault of the generator, not of the descriptor).
    #[error("{file}: generated course {index} (seed {seed}) does not load: {source}")]
    Course {
        /// Descriptor file.
        file: String,
        /// Seed.
        seed: u64,
        /// Course index.
        index: u64,
        /// The loader's error.
        source: Box<CourseError>,
    },
}

/// Why no course met a descriptor.
#[derive(Debug, Error, Clone, PartialEq)]
#[error(
    "{file}: key `{key}`: no closed, non-self-intersecting course meeting the descriptor was \
     found in {attempts} attempts (seed {seed}, course {index}); `{key}` failed in {count} of \
     them: {reason}{others}"
)]
pub struct Unmet {
    /// Descriptor file.
    pub file: String,
    /// The key that failed most.
    pub key: String,
    /// Attempts made.
    pub attempts: usize,
    /// Attempts that failed on `key`.
    pub count: usize,
    /// The last reason given for `key`.
    pub reason: String,
    /// The other keys that failed, with their counts (may be empty).
    pub others: String,
    /// Seed.
    pub seed: u64,
    /// Course index.
    pub index: u64,
}

/// A generated course.
#[derive(Debug, Clone)]
pub struct Generated {
    /// Its index under the seed.
    pub index: u64,
    /// The segment TOML as written.
    pub text: String,
    /// The course as the loader builds it from `text`.
    pub course: Course,
    /// The drawn layout.
    pub plan: Plan,
    /// The drawn elevation.
    pub profile: Profile,
    /// Attempts it took (1 = the first).
    pub attempts: usize,
    /// The attempts that missed, by the descriptor key they missed on.
    pub misses: BTreeMap<String, usize>,
}

impl Generated {
    /// The file name it is written to: `course-INDEX.toml`.
    pub fn file_name(&self) -> String {
        format!("course-{}.toml", self.index)
    }
}

/// True if a loaded turn is a switchback by the descriptor's bands (radius at most the
/// switchback band's top, angle at least its bottom less [`DETECTED_ANGLE_TOL_DEG`]).
pub fn is_switchback(d: &Descriptor, t: &super::Turn) -> bool {
    let (_, r_hi) = d.switchback_radius_m.support();
    let (a_lo, _) = d.switchback_angle_deg.support();
    t.min_radius_m <= r_hi * (1.0 + 1e-9)
        && t.angle_rad.abs().to_degrees() >= a_lo - DETECTED_ANGLE_TOL_DEG
}

/// One attempt at a layout of `length_m` with the elevation `prof`.
fn attempt(
    d: &Descriptor,
    rng: &mut Draw,
    (seed, index): (u64, u64),
    length_m: f64,
    prof: &Profile,
) -> Result<Result<Generated, Miss>, GenerateError> {
    let plan = match plan::draw_plan(d, rng, length_m) {
        Ok(p) => p,
        Err(m) => return Ok(Err(m)),
    };
    let text = write::segment_toml(d, seed, index, &plan, prof);
    let file = format!("{}[course {index}]", d.file);
    let course = match Course::from_toml_str(&file, &text) {
        Ok(c) => c,
        Err(CourseError::SelfIntersects {
            station_a_m,
            station_b_m,
            ..
        }) => {
            return Ok(Err(Miss {
                key: d.clearance_m.key.clone(),
                reason: format!(
                    "the loop crossed itself (stations {station_a_m:.0} m and {station_b_m:.0} m)"
                ),
            }))
        }
        Err(e) => {
            return Err(GenerateError::Course {
                file: d.file.clone(),
                seed,
                index,
                source: Box::new(e),
            })
        }
    };
    let (_, clearance) = d.clearance_m.support();
    if let Some((dist, a, b)) = clearance::violation(
        course.x_m(),
        course.y_m(),
        course.stations_m(),
        course.length_m(),
        clearance,
    ) {
        return Ok(Err(Miss {
            key: d.clearance_m.key.clone(),
            reason: format!(
                "stations {a:.0} m and {b:.0} m came within {dist:.1} m of each other, closer than \
                 the {clearance} m clearance"
            ),
        }));
    }
    let turns = &course.stats().turns;
    if turns.len() != plan.turns.len() {
        return Ok(Err(Miss {
            key: d.turns.key.clone(),
            reason: format!(
                "the loaded course shows {} turns where {} were laid out (turns merged or too \
                 gentle to count)",
                turns.len(),
                plan.turns.len()
            ),
        }));
    }
    let sb = turns.iter().filter(|t| is_switchback(d, t)).count();
    let want = plan.turns.iter().filter(|t| t.switchback).count();
    if sb != want {
        return Ok(Err(Miss {
            key: d.switchbacks.key.clone(),
            reason: format!("the loaded course shows {sb} switchbacks where {want} were laid out"),
        }));
    }
    Ok(Ok(Generated {
        index,
        text,
        course,
        plan,
        profile: prof.clone(),
        attempts: 0,
        misses: BTreeMap::new(),
    }))
}

/// Generates course `index` of `seed` from `d`.
pub fn generate(d: &Descriptor, seed: u64, index: u64) -> Result<Generated, GenerateError> {
    let mut rng = Draw::new(seed, index);
    let length_m = plan::draw_length(d, &mut rng);
    let prof = match profile::draw_profile(d, &mut rng, length_m) {
        Ok((p, _)) => p,
        Err((m, count)) => {
            return Err(GenerateError::Unmet(Box::new(Unmet {
                file: d.file.clone(),
                key: m.key,
                attempts: profile::PROFILE_DRAWS,
                count,
                reason: m.reason,
                others: String::new(),
                seed,
                index,
            })))
        }
    };
    let mut tally: BTreeMap<String, (usize, String)> = BTreeMap::new();
    for n in 1..=MAX_ATTEMPTS {
        match attempt(d, &mut rng, (seed, index), length_m, &prof)? {
            Ok(mut g) => {
                g.attempts = n;
                g.misses = tally.into_iter().map(|(k, v)| (k, v.0)).collect();
                return Ok(g);
            }
            Err(m) => {
                let e = tally.entry(m.key).or_insert((0, String::new()));
                e.0 += 1;
                e.1 = m.reason;
            }
        }
    }
    let (key, (count, reason)) = tally
        .iter()
        .max_by_key(|(_, v)| v.0)
        .map(|(k, v)| (k.clone(), v.clone()))
        .unwrap_or_default();
    let others: Vec<String> = tally
        .iter()
        .filter(|(k, _)| **k != key)
        .map(|(k, v)| format!("`{k}` in {}", v.0))
        .collect();
    let others = if others.is_empty() {
        String::new()
    } else {
        format!("; also {}", others.join(", "))
    };
    Err(GenerateError::Unmet(Box::new(Unmet {
        file: d.file.clone(),
        key,
        attempts: MAX_ATTEMPTS,
        count,
        reason,
        others,
        seed,
        index,
    })))
}

/// Parses the descriptor in `text` (from `file`) and generates courses `0..count` of `seed`.
pub fn generate_all(
    file: &str,
    text: &str,
    seed: u64,
    count: u64,
) -> Result<Vec<Generated>, GenerateError> {
    let d = Descriptor::parse(file, text)?;
    (0..count).map(|i| generate(&d, seed, i)).collect()
}
