//! The segment spec (TOML) for designed courses: its serde form, validation with
//! [`crate::validate::Checker`], and expansion into primitive pieces of linearly varying
//! curvature (straights, arcs and clothoids are all that).
//!
//! ```toml
//! name = "example"
//! source = "where the geometry comes from"
//! closed = true                 # a loop: the segments must end where they start
//! drive_direction = "cw"        # loops only: "cw" or "ccw"; reversed after building if needed
//! allow_crossings = false       # true for a figure-eight
//! length_m = 2430.0             # with [closure]: the total length the solve must give
//! [start]                       # optional; defaults 0
//! x_m = 0.0
//! y_m = 0.0
//! z_m = 0.0
//! heading_deg = 0.0             # counter-clockwise from east
//! [closure]
//! solve = ["S1", "S2"]          # straights whose lengths are corrected (minimum norm) to close
//! [[segment]]
//! name = "S1"
//! type = "straight"             # straight: length_m
//! length_m = 450.0
//! grade_pct = 1.5               # optional per-segment grade (not with [elevation])
//! [[segment]]
//! type = "turn"                 # turn: radius_m, angle_deg (signed, + left), clothoid_m
//! radius_m = 45.0               #   clothoid in, arc, clothoid out; total turn = angle_deg
//! angle_deg = 90.0
//! clothoid_m = 10.0
//! [[segment]]
//! type = "arc"                  # arc: radius_m, angle_deg (signed)
//! [[segment]]
//! type = "clothoid"             # clothoid: length_m, start/end_curvature_per_m (signed)
//! [[segment]]
//! type = "lane_change"          # lane_change: length_m (advance), offset_m (+ left); four
//!                               #   equal clothoids 0 -> k -> 0 -> -k -> 0, k solved
//! [elevation]                   # optional: harmonics and hills, or a profile
//! harmonics = [{ amplitude_m = 4.0, cycles = 1.0, phase_rad = 0.0 }]
//! hills = [{ start_m = 30.0, length_m = 400.0, height_m = 6.0 }]
//! profile = [[0.0, 0.0], [100.0, 2.0]]   # (station_m, elevation_m), linear between
//! ```

use super::elevation::{Harmonic, Hill};
use super::piece::{solve_lane_change, Piece};
use crate::validate::{Checker, SpecError};
use serde::Deserialize;

/// The whole file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpecFile {
    pub name: String,
    pub source: String,
    pub closed: bool,
    #[serde(default)]
    pub allow_crossings: bool,
    pub drive_direction: Option<String>,
    pub length_m: Option<f64>,
    #[serde(default)]
    pub start: StartSpec,
    pub closure: Option<ClosureSpec>,
    pub segment: Vec<SegmentSpec>,
    pub elevation: Option<ElevationSpec>,
    pub calibration: Option<CalibrationSpec>,
}

/// `[calibration]`: scale factors fitted by `tracksim calibrate` (src/calib), applied to the
/// designed values at load so the design keeps its own provenance.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct CalibrationSpec {
    /// Multiplies every turn and arc radius (the straights re-solve for closure and length).
    #[serde(default = "one")]
    pub radius_scale: f64,
    /// Multiplies every elevation amplitude, hill height, profile elevation and segment grade.
    #[serde(default = "one")]
    pub grade_scale: f64,
}

fn one() -> f64 {
    1.0
}

/// Largest calibration scale accepted (a factor of ten is a different course, not a fit).
pub const MAX_CALIBRATION_SCALE: f64 = 10.0;

impl SpecFile {
    /// Applies `[calibration]` to the designed radii and elevations (checked first).
    pub fn apply_calibration(&mut self, c: &Checker) -> Result<(), SpecError> {
        let Some(cal) = self.calibration else {
            return Ok(());
        };
        let cc = c.sub("calibration");
        for (key, v) in [
            ("radius_scale", cal.radius_scale),
            ("grade_scale", cal.grade_scale),
        ] {
            if !(v.is_finite() && v > 0.0 && v <= MAX_CALIBRATION_SCALE) {
                return Err(cc.error(
                    key,
                    format!("must be a scale in (0, {MAX_CALIBRATION_SCALE}], found {v}"),
                ));
            }
        }
        for seg in &mut self.segment {
            if let Some(r) = seg.radius_m.as_mut() {
                *r *= cal.radius_scale;
            }
            if let Some(g) = seg.grade_pct.as_mut() {
                *g *= cal.grade_scale;
            }
        }
        if let Some(e) = self.elevation.as_mut() {
            for h in &mut e.harmonics {
                h.amplitude_m *= cal.grade_scale;
            }
            for h in &mut e.hills {
                h.height_m *= cal.grade_scale;
            }
            if let Some(p) = e.profile.as_mut() {
                let z0 = p.first().map(|q| q[1]).unwrap_or(0.0);
                for q in p.iter_mut() {
                    q[1] = z0 + (q[1] - z0) * cal.grade_scale;
                }
            }
        }
        Ok(())
    }
}

/// Start pose.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct StartSpec {
    #[serde(default)]
    pub x_m: f64,
    #[serde(default)]
    pub y_m: f64,
    #[serde(default)]
    pub z_m: f64,
    #[serde(default)]
    pub heading_deg: f64,
}

/// Which straights the closure solve may lengthen or shorten.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ClosureSpec {
    pub solve: Vec<String>,
}

/// One `[[segment]]`; which keys apply depends on `type`.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SegmentSpec {
    pub name: Option<String>,
    #[serde(rename = "type")]
    pub kind: String,
    pub length_m: Option<f64>,
    pub radius_m: Option<f64>,
    pub angle_deg: Option<f64>,
    pub clothoid_m: Option<f64>,
    pub start_curvature_per_m: Option<f64>,
    pub end_curvature_per_m: Option<f64>,
    pub offset_m: Option<f64>,
    pub grade_pct: Option<f64>,
}

/// `[elevation]`.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ElevationSpec {
    #[serde(default)]
    pub harmonics: Vec<Harmonic>,
    #[serde(default)]
    pub hills: Vec<Hill>,
    pub profile: Option<Vec<[f64; 2]>>,
}

/// Largest |grade| a segment may declare, percent: far past any vehicle course (the Yuma hill
/// courses reach 35 % [@yuma-course-grades]), so only typing errors trip it.
pub const MAX_GRADE_PCT: f64 = 100.0;

/// Smallest radius a designed arc may have, m: the course-wide limit (a pivot turn is a
/// maneuver, not a course).
pub const MIN_DESIGN_RADIUS_M: f64 = super::MIN_COURSE_RADIUS_M;

/// The display name of segment `i` for messages: `segment[i]` plus its name if it has one.
pub(crate) fn seg_label(spec: &SpecFile, i: usize) -> String {
    match &spec.segment[i].name {
        Some(n) => format!("segment[{i}] ({n})"),
        None => format!("segment[{i}]"),
    }
}

fn need(c: &Checker, key: &str, v: Option<f64>, kind: &str) -> Result<f64, SpecError> {
    v.ok_or_else(|| c.error(key, format!("a `{kind}` segment needs `{key}`")))
}

/// Refuses keys that do not belong to this segment type.
fn only(c: &Checker, s: &SegmentSpec, allowed: &[&str]) -> Result<(), SpecError> {
    let present = [
        ("length_m", s.length_m.is_some()),
        ("radius_m", s.radius_m.is_some()),
        ("angle_deg", s.angle_deg.is_some()),
        ("clothoid_m", s.clothoid_m.is_some()),
        ("start_curvature_per_m", s.start_curvature_per_m.is_some()),
        ("end_curvature_per_m", s.end_curvature_per_m.is_some()),
        ("offset_m", s.offset_m.is_some()),
    ];
    for (k, there) in present {
        if there && !allowed.contains(&k) {
            return Err(c.error(
                k,
                format!(
                    "does not apply to a `{}` segment (it takes {})",
                    s.kind,
                    allowed.join(", ")
                ),
            ));
        }
    }
    Ok(())
}

/// Expands the segments into pieces, validating every key. `file` names the file in errors.
pub(crate) fn expand(file: &str, spec: &SpecFile) -> Result<Vec<Piece>, SpecError> {
    let top = Checker::new(file);
    if spec.segment.is_empty() {
        return Err(top.error("segment", "needs at least one [[segment]]"));
    }
    let mut out = Vec::new();
    for (i, s) in spec.segment.iter().enumerate() {
        let c = top.sub(&format!("segment[{i}]"));
        let grade = match s.grade_pct {
            Some(g) => {
                c.in_range("grade_pct", g, -MAX_GRADE_PCT, MAX_GRADE_PCT)?;
                Some(g / 100.0)
            }
            None => None,
        };
        let piece = |length_m: f64, k0: f64, k1: f64, straight: bool| Piece {
            seg: i,
            length_m,
            k0,
            k1,
            grade,
            straight,
        };
        match s.kind.as_str() {
            "straight" => {
                only(&c, s, &["length_m"])?;
                let l = need(&c, "length_m", s.length_m, "straight")?;
                c.non_negative("length_m", l)?;
                out.push(piece(l, 0.0, 0.0, true));
            }
            "arc" | "turn" => {
                let allowed: &[&str] = if s.kind == "arc" {
                    &["radius_m", "angle_deg"]
                } else {
                    &["radius_m", "angle_deg", "clothoid_m"]
                };
                only(&c, s, allowed)?;
                let r = need(&c, "radius_m", s.radius_m, &s.kind)?;
                c.positive("radius_m", r)?;
                if r < MIN_DESIGN_RADIUS_M {
                    return Err(c.error(
                        "radius_m",
                        format!("must be at least {MIN_DESIGN_RADIUS_M} m, found {r}"),
                    ));
                }
                let a = need(&c, "angle_deg", s.angle_deg, &s.kind)?;
                c.in_range("angle_deg", a, -720.0, 720.0)?;
                if a == 0.0 {
                    return Err(c.error("angle_deg", "must not be 0 (use a straight)"));
                }
                let k = a.signum() / r;
                let arc_len = r * a.to_radians().abs();
                let cl = s.clothoid_m.unwrap_or(0.0);
                c.non_negative("clothoid_m", cl)?;
                if cl > arc_len {
                    return Err(c.error(
                        "clothoid_m",
                        format!(
                            "{cl} m of clothoid at each end turns more than the {a} degrees of \
                             the whole turn; it must be at most radius x angle = {arc_len:.2} m"
                        ),
                    ));
                }
                // Two clothoids of length cl turn cl * k in all; the arc turns the rest.
                if cl > 0.0 {
                    out.push(piece(cl, 0.0, k, false));
                }
                if arc_len - cl > 0.0 {
                    out.push(piece(arc_len - cl, k, k, false));
                }
                if cl > 0.0 {
                    out.push(piece(cl, k, 0.0, false));
                }
            }
            "clothoid" => {
                only(
                    &c,
                    s,
                    &["length_m", "start_curvature_per_m", "end_curvature_per_m"],
                )?;
                let l = need(&c, "length_m", s.length_m, "clothoid")?;
                c.positive("length_m", l)?;
                let kmax = 1.0 / MIN_DESIGN_RADIUS_M;
                let k0 = need(
                    &c,
                    "start_curvature_per_m",
                    s.start_curvature_per_m,
                    "clothoid",
                )?;
                c.in_range("start_curvature_per_m", k0, -kmax, kmax)?;
                let k1 = need(&c, "end_curvature_per_m", s.end_curvature_per_m, "clothoid")?;
                c.in_range("end_curvature_per_m", k1, -kmax, kmax)?;
                out.push(piece(l, k0, k1, false));
            }
            "lane_change" => {
                only(&c, s, &["length_m", "offset_m"])?;
                let l = need(&c, "length_m", s.length_m, "lane_change")?;
                c.positive("length_m", l)?;
                let d = need(&c, "offset_m", s.offset_m, "lane_change")?;
                c.in_range("offset_m", d, -0.5 * l, 0.5 * l)?;
                if d == 0.0 {
                    return Err(c.error("offset_m", "must not be 0 (use a straight)"));
                }
                let (a, k) = solve_lane_change(l, d).ok_or_else(|| {
                    c.error(
                        "offset_m",
                        format!("no four-clothoid lane change moves {d} m across in {l} m"),
                    )
                })?;
                for (k0, k1) in [(0.0, k), (k, 0.0), (0.0, -k), (-k, 0.0)] {
                    out.push(piece(a, k0, k1, false));
                }
            }
            other => {
                return Err(c.error(
                    "type",
                    format!(
                        "unknown segment type `{other}`: expected straight, arc, turn, \
                         clothoid or lane_change"
                    ),
                ))
            }
        }
    }
    Ok(out)
}
