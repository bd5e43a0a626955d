//! The course descriptor (TOML): what a family of courses is known or estimated to be, each
//! statistic a fixed value or a band with its source.
//!
//! ```toml
//! name = "my-loop"
//! source = "what the family of courses stands for"
//! direction = { value = "cw", source = "[@paper-munson] (a tag) or estimate: reasoning" }
//! length_m = { value = 2430.0, source = "..." }
//! turns = { value = 12, source = "..." }
//! switchbacks = { low = 2, high = 4, source = "..." }
//! counter_turns = { low = 1, high = 4, source = "..." }
//! turn_radius_m = { low = 30.0, high = 150.0, source = "..." }
//! turn_angle_deg = { low = 25.0, high = 120.0, source = "..." }
//! switchback_radius_m = { low = 12.0, high = 25.0, source = "..." }
//! switchback_angle_deg = { low = 140.0, high = 180.0, source = "..." }
//! clothoid_m = { low = 5.0, high = 15.0, distribution = "triangular", mode = 10.0, source = "..." }
//! straight_min_m = { value = 20.0, source = "..." }
//! clearance_m = { value = 15.0, source = "..." }
//! [elevation]
//! harmonics = { low = 1, high = 4, source = "..." }
//! relief_m = { low = 2.0, high = 15.0, source = "..." }
//! peak_grade_pct = { low = 0.5, high = 4.0, source = "..." }
//! grade_rms_pct = { low = 0.2, high = 2.0, source = "..." }
//! ```
//!
//! A statistic is `{ value, source }` (fixed) or `{ low, high, source }` with an optional
//! `distribution`: `uniform` (default) or `triangular` (then `mode` is required). Counts
//! (`turns`, `switchbacks`, `counter_turns`, `elevation.harmonics`) are whole numbers, drawn
//! uniformly from `low..=high`. Every key is required; an unknown key is an error.

use serde::Deserialize;

use crate::course::geometry::{TURN_ANGLE_MIN_DEG, TURN_MERGE_GAP_M, TURN_RADIUS_MAX_M};
use crate::course::segments::MIN_DESIGN_RADIUS_M;
use crate::validate::{Checker, SpecError};

use super::draw::Draw;

/// Longest course a descriptor may ask for, m: test courses are a few kilometres; 20 km keeps
/// every attempt of the generator (sampled at 1 m) fast.
pub const MAX_DESCRIPTOR_LENGTH_M: f64 = 20_000.0;

/// Most turns a descriptor may ask for (a turn every 20 m of a 2 km course and more is not a
/// road).
pub const MAX_TURNS: f64 = 200.0;

/// Most harmonics of the elevation profile (whole cycles over the loop): sixteen undulations a
/// lap is already a washboard at the scale of a course, and each costs a sine per metre per draw.
pub const MAX_HARMONICS: f64 = 16.0;

/// Largest angle of one turn, degrees: a hairpin turns at most a half circle and a bit; more is
/// a loop within the loop.
pub const MAX_TURN_ANGLE_DEG: f64 = 270.0;

/// The descriptor file as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DescriptorFile {
    name: String,
    source: String,
    direction: DirectionSpec,
    length_m: QuantitySpec,
    turns: QuantitySpec,
    switchbacks: QuantitySpec,
    counter_turns: QuantitySpec,
    turn_radius_m: QuantitySpec,
    turn_angle_deg: QuantitySpec,
    switchback_radius_m: QuantitySpec,
    switchback_angle_deg: QuantitySpec,
    clothoid_m: QuantitySpec,
    straight_min_m: QuantitySpec,
    clearance_m: QuantitySpec,
    elevation: ElevationFile,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct DirectionSpec {
    value: String,
    source: String,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct ElevationFile {
    harmonics: QuantitySpec,
    relief_m: QuantitySpec,
    peak_grade_pct: QuantitySpec,
    grade_rms_pct: QuantitySpec,
}

/// One statistic as written.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
struct QuantitySpec {
    value: Option<f64>,
    low: Option<f64>,
    high: Option<f64>,
    distribution: Option<String>,
    mode: Option<f64>,
    source: String,
}

/// How a statistic is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// Always this value.
    Fixed(f64),
    /// Uniform on `[low, high]` (a count: uniform on the whole numbers `low..=high`).
    Uniform {
        /// Lower end.
        low: f64,
        /// Upper end.
        high: f64,
    },
    /// Triangular on `[low, high]` with its peak at `mode`.
    Triangular {
        /// Lower end.
        low: f64,
        /// Peak.
        mode: f64,
        /// Upper end.
        high: f64,
    },
}

/// A statistic of the descriptor: its distribution, where it comes from, and its key.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The dotted key in the descriptor.
    pub key: String,
    /// How it is drawn.
    pub dist: Dist,
    /// Its source: a tag citation or `estimate: reasoning`.
    pub source: String,
}

impl Quantity {
    /// The support `[low, high]` (a fixed value: both ends equal).
    pub fn support(&self) -> (f64, f64) {
        match self.dist {
            Dist::Fixed(v) => (v, v),
            Dist::Uniform { low, high } | Dist::Triangular { low, high, .. } => (low, high),
        }
    }

    /// True if `v` lies in the support.
    pub fn contains(&self, v: f64) -> bool {
        let (lo, hi) = self.support();
        (lo..=hi).contains(&v)
    }

    /// A draw of a real statistic.
    pub fn draw(&self, d: &mut Draw) -> f64 {
        match self.dist {
            Dist::Fixed(v) => v,
            Dist::Uniform { low, high } => low + (high - low) * d.unit(),
            Dist::Triangular { low, mode, high } => d.triangular(low, mode, high),
        }
    }

    /// A draw of a count (uniform on the whole numbers of the support).
    pub fn draw_count(&self, d: &mut Draw) -> usize {
        let (lo, hi) = self.support();
        let (lo, hi) = (lo as usize, hi as usize);
        lo + d.below(hi - lo + 1)
    }
}

/// A checked descriptor.
#[derive(Debug, Clone, PartialEq)]
pub struct Descriptor {
    /// The file it came from (for errors).
    pub file: String,
    /// Name of the family; a generated course is `NAME-INDEX`.
    pub name: String,
    /// What the family stands for.
    pub source: String,
    /// True for a clockwise loop (total turning -360 degrees).
    pub clockwise: bool,
    /// Source of the direction.
    pub direction_source: String,
    /// Total length, m.
    pub length_m: Quantity,
    /// Number of turns (switchbacks included).
    pub turns: Quantity,
    /// Number of turns that are switchbacks (small-radius hairpins).
    pub switchbacks: Quantity,
    /// Number of turns that turn against the loop's sense.
    pub counter_turns: Quantity,
    /// Radius of a turn that is not a switchback, m.
    pub turn_radius_m: Quantity,
    /// Angle of a turn that is not a switchback, degrees (magnitude).
    pub turn_angle_deg: Quantity,
    /// Radius of a switchback, m.
    pub switchback_radius_m: Quantity,
    /// Angle of a switchback, degrees (magnitude).
    pub switchback_angle_deg: Quantity,
    /// Clothoid at each end of a turn, m.
    pub clothoid_m: Quantity,
    /// Shortest straight between two turns, m.
    pub straight_min_m: Quantity,
    /// Least plan distance between two parts of the course far apart along it, m.
    pub clearance_m: Quantity,
    /// Number of elevation harmonics (whole cycles 1..=K over the loop).
    pub harmonics: Quantity,
    /// Highest minus lowest elevation, m.
    pub relief_m: Quantity,
    /// Steepest grade either way, percent.
    pub peak_grade_pct: Quantity,
    /// Root mean square of the grade over the loop, percent.
    pub grade_rms_pct: Quantity,
}

/// What a source must look like: a tag citation or an estimate with its reasoning.
fn check_source(c: &Checker, key: &str, source: &str) -> Result<(), SpecError> {
    let s = source.trim();
    let tagged = s.contains(&format!("{}{}", '[', '@'));
    let estimate = s
        .strip_prefix("estimate:")
        .is_some_and(|r| !r.trim().is_empty());
    if tagged || estimate {
        Ok(())
    } else {
        Err(c.error(
            &format!("{key}.source"),
            "must cite a source tag (a tag defined in docs/sources.md, in square brackets with \
             an at sign) or read `estimate: reasoning`",
        ))
    }
}

/// Checks one statistic: fixed or a band, `low <= high`, the distribution, whole numbers for a
/// count, all within `[min, max]`.
fn quantity(
    c: &Checker,
    key: &str,
    q: &QuantitySpec,
    min: f64,
    max: f64,
    count: bool,
) -> Result<Quantity, SpecError> {
    check_source(c, key, &q.source)?;
    let finite = |k: &str, v: f64| -> Result<f64, SpecError> {
        let kk = format!("{key}.{k}");
        if !v.is_finite() {
            return Err(c.error(&kk, format!("must be a finite number, found {v}")));
        }
        if count && v.fract() != 0.0 {
            return Err(c.error(
                &kk,
                format!("is a count and must be a whole number, found {v}"),
            ));
        }
        c.in_range(&kk, v, min, max)?;
        Ok(v)
    };
    let dist = match (q.value, q.low, q.high) {
        (Some(v), None, None) => {
            if q.distribution.is_some() || q.mode.is_some() {
                return Err(c.error(
                    key,
                    "a fixed `value` takes no `distribution` or `mode` (give low and high for a band)",
                ));
            }
            Dist::Fixed(finite("value", v)?)
        }
        (None, Some(lo), Some(hi)) => {
            let (lo, hi) = (finite("low", lo)?, finite("high", hi)?);
            if lo > hi {
                return Err(c.error(key, format!("low {lo} is above high {hi}")));
            }
            match q.distribution.as_deref().unwrap_or("uniform") {
                "uniform" => {
                    if q.mode.is_some() {
                        return Err(c.error(
                            &format!("{key}.mode"),
                            "applies to a triangular distribution only",
                        ));
                    }
                    Dist::Uniform { low: lo, high: hi }
                }
                "triangular" if !count => {
                    let m = q.mode.ok_or_else(|| {
                        c.error(
                            &format!("{key}.mode"),
                            "a triangular distribution needs its `mode`",
                        )
                    })?;
                    c.in_range(&format!("{key}.mode"), m, lo, hi)?;
                    Dist::Triangular {
                        low: lo,
                        mode: m,
                        high: hi,
                    }
                }
                "triangular" => {
                    return Err(c.error(
                        &format!("{key}.distribution"),
                        "a count is drawn uniformly; give `uniform` or leave it out",
                    ))
                }
                other => {
                    return Err(c.error(
                        &format!("{key}.distribution"),
                        format!("unknown distribution `{other}`: expected uniform or triangular"),
                    ))
                }
            }
        }
        _ => {
            return Err(c.error(
                key,
                "give either `value` (fixed) or both `low` and `high` (a band)",
            ))
        }
    };
    Ok(Quantity {
        key: c.key(key),
        dist,
        source: q.source.trim().to_string(),
    })
}

impl Descriptor {
    /// Parses and checks the descriptor in `text` (from `file`): every key present and known,
    /// every band with `low <= high` inside the range the generator can build, and the bands
    /// consistent with each other.
    pub fn parse(file: &str, text: &str) -> Result<Descriptor, SpecError> {
        let f: DescriptorFile = toml::from_str(text).map_err(|e| SpecError::Parse {
            file: file.to_string(),
            message: e.to_string(),
        })?;
        let c = Checker::new(file);
        let ce = c.sub("elevation");
        let clockwise = match f.direction.value.as_str() {
            "cw" => true,
            "ccw" => false,
            other => {
                return Err(c.error(
                    "direction.value",
                    format!("must be \"cw\" or \"ccw\", found \"{other}\""),
                ))
            }
        };
        check_source(&c, "direction", &f.direction.source)?;
        let r_max = TURN_RADIUS_MAX_M * (1.0 - 1e-9);
        let d = Descriptor {
            file: file.to_string(),
            name: f.name.trim().to_string(),
            source: f.source.trim().to_string(),
            clockwise,
            direction_source: f.direction.source.trim().to_string(),
            length_m: quantity(
                &c,
                "length_m",
                &f.length_m,
                1.0,
                MAX_DESCRIPTOR_LENGTH_M,
                false,
            )?,
            turns: quantity(&c, "turns", &f.turns, 3.0, MAX_TURNS, true)?,
            switchbacks: quantity(&c, "switchbacks", &f.switchbacks, 0.0, MAX_TURNS, true)?,
            counter_turns: quantity(&c, "counter_turns", &f.counter_turns, 0.0, MAX_TURNS, true)?,
            turn_radius_m: quantity(
                &c,
                "turn_radius_m",
                &f.turn_radius_m,
                MIN_DESIGN_RADIUS_M,
                r_max,
                false,
            )?,
            turn_angle_deg: quantity(
                &c,
                "turn_angle_deg",
                &f.turn_angle_deg,
                TURN_ANGLE_MIN_DEG,
                MAX_TURN_ANGLE_DEG,
                false,
            )?,
            switchback_radius_m: quantity(
                &c,
                "switchback_radius_m",
                &f.switchback_radius_m,
                MIN_DESIGN_RADIUS_M,
                r_max,
                false,
            )?,
            switchback_angle_deg: quantity(
                &c,
                "switchback_angle_deg",
                &f.switchback_angle_deg,
                TURN_ANGLE_MIN_DEG,
                MAX_TURN_ANGLE_DEG,
                false,
            )?,
            clothoid_m: quantity(&c, "clothoid_m", &f.clothoid_m, 0.0, 1000.0, false)?,
            straight_min_m: quantity(
                &c,
                "straight_min_m",
                &f.straight_min_m,
                TURN_MERGE_GAP_M,
                MAX_DESCRIPTOR_LENGTH_M,
                false,
            )?,
            clearance_m: quantity(&c, "clearance_m", &f.clearance_m, 0.0, 1000.0, false)?,
            harmonics: quantity(
                &ce,
                "harmonics",
                &f.elevation.harmonics,
                1.0,
                MAX_HARMONICS,
                true,
            )?,
            relief_m: quantity(&ce, "relief_m", &f.elevation.relief_m, 0.0, 1000.0, false)?,
            peak_grade_pct: quantity(
                &ce,
                "peak_grade_pct",
                &f.elevation.peak_grade_pct,
                0.0,
                crate::course::segments::MAX_GRADE_PCT,
                false,
            )?,
            grade_rms_pct: quantity(
                &ce,
                "grade_rms_pct",
                &f.elevation.grade_rms_pct,
                0.0,
                crate::course::segments::MAX_GRADE_PCT,
                false,
            )?,
        };
        d.check_consistent(&c)?;
        Ok(d)
    }

    /// The checks across keys.
    fn check_consistent(&self, c: &Checker) -> Result<(), SpecError> {
        for (k, q) in [
            ("straight_min_m", &self.straight_min_m),
            ("clearance_m", &self.clearance_m),
        ] {
            if !matches!(q.dist, Dist::Fixed(_)) {
                return Err(c.error(
                    k,
                    "is a constraint every course meets, not a distribution: give a `value`",
                ));
            }
        }
        let (turns_lo, _) = self.turns.support();
        for (k, q) in [
            ("switchbacks", &self.switchbacks),
            ("counter_turns", &self.counter_turns),
        ] {
            let (_, hi) = q.support();
            if hi > turns_lo {
                return Err(c.error(
                    k,
                    format!(
                        "can reach {hi}, more than the {turns_lo} turns `turns` can be; it counts \
                         some of the turns"
                    ),
                ));
            }
        }
        // A switchback must be told apart from the other turns in the course itself.
        let (_, sb_r_hi) = self.switchback_radius_m.support();
        let (sb_a_lo, _) = self.switchback_angle_deg.support();
        let (t_r_lo, _) = self.turn_radius_m.support();
        let (_, t_a_hi) = self.turn_angle_deg.support();
        if t_r_lo <= sb_r_hi && t_a_hi >= sb_a_lo {
            return Err(c.error(
                "switchback_radius_m",
                format!(
                    "a switchback (radius up to {sb_r_hi} m, at least {sb_a_lo} degrees) must not \
                     look like another turn: `turn_radius_m` must start above {sb_r_hi} m or \
                     `turn_angle_deg` end below {sb_a_lo} degrees"
                ),
            ));
        }
        let (_, clearance) = self.clearance_m.support();
        let (sb_r_lo, _) = self.switchback_radius_m.support();
        if self.switchbacks.support().1 > 0.0 && 2.0 * sb_r_lo < clearance {
            // Both legs of a hairpin are about two radii apart.
            return Err(c.error(
                "clearance_m",
                format!(
                    "{clearance} m is more than the {} m between the legs of the tightest \
                     switchback (twice `switchback_radius_m.low`)",
                    2.0 * sb_r_lo
                ),
            ));
        }
        let (_, peak_hi) = self.peak_grade_pct.support();
        let (rms_lo, _) = self.grade_rms_pct.support();
        if rms_lo > peak_hi {
            return Err(c.error(
                "elevation.grade_rms_pct",
                format!("starts at {rms_lo} %, above the peak grade's {peak_hi} %: the RMS of a grade cannot exceed its peak"),
            ));
        }
        Ok(())
    }
}
