//! Building a designed course from its segment spec: integration of position along each piece,
//! the closure solve, the elevation model, and the 1 m samples.
//!
//! A piece has linearly varying curvature, so its heading is quadratic in the local station
//! sigma, `theta(sigma) = theta0 + k0 sigma + (k1 - k0) sigma^2 / (2 l)`, and its position is
//! `x(sigma) = x0 + integral cos(theta)`, `y(sigma) = y0 + integral sin(theta)` (the Fresnel
//! integrals for a clothoid). The integrals are taken by 5-point Gauss-Legendre quadrature on
//! sub-intervals of at most 1 m (`QUAD_STEP_M`): exact for polynomials of degree 9, and the heading
//! changes by at most 1/R rad per metre, so the error per metre is of order (1/R)^10 / 10!,
//! far below a micrometre. Heading and curvature of the samples are exact.

use super::elevation::Elevation;
use super::error::{CourseError, PointRef};
use super::piece::{advance, heading, Piece};
use super::samples::{interval_count, Samples};
use super::segments::{expand, seg_label, SpecFile};
use crate::validate::{parse_toml, Checker, SpecError};
use std::f64::consts::TAU;

/// A designed loop must close to within this, m (closure below 1 cm).
pub const CLOSURE_TOL_M: f64 = 0.01;

/// A designed loop's total heading change must be a whole number of turns to within this, rad.
pub const HEADING_CLOSURE_TOL_RAD: f64 = 1e-6;

/// A loop's elevation must return to its start value to within this, m.
pub const ELEVATION_CLOSURE_TOL_M: f64 = 0.01;

/// `length_m`, when given, must match the sum of the segment lengths to within this, m.
pub const LENGTH_TOL_M: f64 = 1e-3;

/// Corrects the lengths of the straights named in `[closure] solve` by the minimum-norm change
/// that closes the loop (end point = start point) and, if `length_m` is given, makes the total
/// length equal it. The end point is linear in the straights' lengths (their headings depend
/// only on the curved pieces), so with `A` the rows `cos theta_i`, `sin theta_i` (and `1`) of the
/// solved straights and `r` the residual, `delta = A^T (A A^T)^-1 r` is exact in one step.
fn solve_closure(c: &Checker, spec: &SpecFile, pieces: &mut [Piece]) -> Result<(), SpecError> {
    let Some(cl) = &spec.closure else {
        return Ok(());
    };
    let ck = c.sub("closure");
    if !spec.closed {
        return Err(ck.error("solve", "a closure solve needs `closed = true`"));
    }
    let mut idx = Vec::new();
    for name in &cl.solve {
        let seg = spec
            .segment
            .iter()
            .position(|s| s.name.as_deref() == Some(name.as_str()))
            .ok_or_else(|| ck.error("solve", format!("no segment is named `{name}`")))?;
        let p = pieces
            .iter()
            .position(|p| p.seg == seg && p.straight)
            .ok_or_else(|| {
                ck.error(
                    "solve",
                    format!("`{name}` is not a straight; only straights' lengths are solved"),
                )
            })?;
        if idx.contains(&p) {
            return Err(ck.error("solve", format!("`{name}` is listed twice")));
        }
        idx.push(p);
    }
    let mut th = 0.0;
    let mut dirs = vec![0.0; pieces.len()];
    let (mut ex, mut ey, mut len) = (0.0, 0.0, 0.0);
    for (i, p) in pieces.iter().enumerate() {
        dirs[i] = th;
        let (dx, dy) = advance(p, th, 0.0, p.length_m);
        ex += dx;
        ey += dy;
        len += p.length_m;
        th = heading(p, th, p.length_m);
    }
    let rows = if spec.length_m.is_some() { 3 } else { 2 };
    let mut a = nalgebra::DMatrix::<f64>::zeros(rows, idx.len());
    for (col, &p) in idx.iter().enumerate() {
        a[(0, col)] = dirs[p].cos();
        a[(1, col)] = dirs[p].sin();
        if rows == 3 {
            a[(2, col)] = 1.0;
        }
    }
    let mut r = nalgebra::DVector::<f64>::zeros(rows);
    r[0] = -ex;
    r[1] = -ey;
    if let Some(target) = spec.length_m {
        r[2] = target - len;
    }
    let aat = &a * a.transpose();
    let inv = aat
        .try_inverse()
        .filter(|m| m.iter().all(|v| v.is_finite()));
    let Some(inv) = inv else {
        return Err(ck.error(
            "solve",
            format!(
                "these straights cannot close the loop: {} of them, needing at least {rows} \
                 with two different directions",
                idx.len()
            ),
        ));
    };
    let delta = a.transpose() * inv * r;
    for (col, &p) in idx.iter().enumerate() {
        let new = pieces[p].length_m + delta[col];
        if new < 0.0 {
            return Err(ck.error(
                "solve",
                format!(
                    "closing the loop would make {} {new:.2} m long; change the turns or the \
                     straights listed",
                    seg_label(spec, pieces[p].seg)
                ),
            ));
        }
        pieces[p].length_m = new;
    }
    Ok(())
}

/// The elevation model from `[elevation]` or the segments' `grade_pct`.
fn elevation(
    c: &Checker,
    spec: &SpecFile,
    pieces: &[Piece],
    len: f64,
) -> Result<Elevation, SpecError> {
    let z0 = spec.start.z_m;
    let Some(e) = &spec.elevation else {
        let mut s = 0.0;
        let mut out = Vec::with_capacity(pieces.len());
        for p in pieces {
            out.push((s, s + p.length_m, p.grade.unwrap_or(0.0)));
            s += p.length_m;
        }
        return Ok(Elevation::Grades { z0, pieces: out });
    };
    if let Some(i) = spec.segment.iter().position(|s| s.grade_pct.is_some()) {
        return Err(c.sub(&format!("segment[{i}]")).error(
            "grade_pct",
            "give grades per segment or an [elevation] table, not both",
        ));
    }
    let ce = c.sub("elevation");
    if let Some(profile) = &e.profile {
        if !e.harmonics.is_empty() || !e.hills.is_empty() {
            return Err(ce.error(
                "profile",
                "give either a profile or harmonics and hills, not both",
            ));
        }
        let st: Vec<f64> = profile.iter().map(|p| p[0]).collect();
        ce.increasing("profile", &st, 2)?;
        if let Some(i) = profile.iter().position(|p| !p[1].is_finite()) {
            return Err(ce.error(&format!("profile[{i}]"), "elevation must be finite"));
        }
        if st[0].abs() > LENGTH_TOL_M || st[st.len() - 1] < len - LENGTH_TOL_M {
            return Err(ce.error(
                "profile",
                format!(
                    "must cover the course, stations 0 to {len:.3} m; it covers {} to {}",
                    st[0],
                    st[st.len() - 1]
                ),
            ));
        }
        return Ok(Elevation::Profile(profile.clone()));
    }
    for (i, h) in e.harmonics.iter().enumerate() {
        let ch = ce.sub(&format!("harmonics[{i}]"));
        ch.in_range("amplitude_m", h.amplitude_m, -1e4, 1e4)?;
        ch.positive("cycles", h.cycles)?;
        ch.in_range("phase_rad", h.phase_rad, -1e3, 1e3)?;
        if spec.closed && (h.cycles - h.cycles.round()).abs() > 1e-9 {
            return Err(ch.error(
                "cycles",
                format!("must be a whole number on a loop, found {}", h.cycles),
            ));
        }
    }
    for (i, h) in e.hills.iter().enumerate() {
        let ch = ce.sub(&format!("hills[{i}]"));
        ch.in_range("start_m", h.start_m, 0.0, len)?;
        ch.positive("length_m", h.length_m)?;
        ch.in_range("height_m", h.height_m, -1e4, 1e4)?;
        if h.start_m + h.length_m > len + LENGTH_TOL_M {
            return Err(ch.error(
                "length_m",
                format!(
                    "the hill ends at {} m, past the course end {len:.3} m",
                    h.start_m + h.length_m
                ),
            ));
        }
    }
    Ok(Elevation::Expression {
        z0,
        length_m: len,
        harmonics: e.harmonics.clone(),
        hills: e.hills.clone(),
    })
}

/// Samples the pieces at uniform spacing; returns the samples and the end pose `(x, y, theta)`.
fn trace(
    pieces: &[Piece],
    spec: &SpecFile,
    elev: &Elevation,
    len: f64,
) -> (Samples, (f64, f64, f64)) {
    let n = interval_count(len);
    let ds = len / n as f64;
    let mut out = Samples::with_intervals(spec.closed, n, ds);
    let last = pieces.len() - 1;
    let mut p = 0;
    let mut p_start = 0.0;
    let mut th0 = spec.start.heading_deg.to_radians();
    let (mut cx, mut cy, mut sc) = (spec.start.x_m, spec.start.y_m, 0.0);
    for k in 0..=n {
        let s = if k == n { len } else { k as f64 * ds };
        while p < last && s >= p_start + pieces[p].length_m {
            let pc = &pieces[p];
            let (dx, dy) = advance(pc, th0, sc, pc.length_m);
            cx += dx;
            cy += dy;
            th0 = heading(pc, th0, pc.length_m);
            p_start += pc.length_m;
            p += 1;
            sc = 0.0;
        }
        let pc = &pieces[p];
        let sigma = (s - p_start).clamp(0.0, pc.length_m);
        let (dx, dy) = advance(pc, th0, sc, sigma);
        cx += dx;
        cy += dy;
        sc = sigma;
        let kappa = if pc.length_m > 0.0 {
            pc.k0 + (pc.k1 - pc.k0) * sigma / pc.length_m
        } else {
            pc.k1
        };
        let (z, g) = elev.at(s);
        out.push(cx, cy, z, heading(pc, th0, sigma), kappa, g);
    }
    // Finish the last piece for the exact end pose.
    let pc = &pieces[p];
    let (dx, dy) = advance(pc, th0, sc, pc.length_m);
    let mut th = heading(pc, th0, pc.length_m);
    let (mut ex, mut ey) = (cx + dx, cy + dy);
    for pc in &pieces[p + 1..] {
        let (dx, dy) = advance(pc, th, 0.0, pc.length_m);
        ex += dx;
        ey += dy;
        th = heading(pc, th, pc.length_m);
    }
    (out, (ex, ey, th))
}

/// What the closure solve and the sampling of a segment spec gave, for checking a design and
/// for writing the solved straight lengths back into its file.
#[derive(Debug, Clone, PartialEq)]
pub struct DesignReport {
    /// `(label, solved length m)` of every straight, in order.
    pub straights: Vec<(String, f64)>,
    /// Distance from where the segments end to where they start, m (loops; before the seam is
    /// closed). For an open course, the distance from start to finish.
    pub closure_gap_m: f64,
    /// Total length, m.
    pub length_m: f64,
    /// Heading change over all segments, rad (design direction).
    pub total_turning_rad: f64,
}

/// Builds the spec in `text` far enough to report its solved straights and closure.
pub fn report(file: &str, text: &str) -> Result<DesignReport, CourseError> {
    let spec: SpecFile = parse_toml(file, text)?;
    let mut pieces = expand(file, &spec)?;
    solve_closure(&Checker::new(file), &spec, &mut pieces)?;
    let (ex, ey) = {
        let (mut x, mut y, mut th) = (0.0, 0.0, spec.start.heading_deg.to_radians());
        for p in &pieces {
            let (dx, dy) = advance(p, th, 0.0, p.length_m);
            x += dx;
            y += dy;
            th = heading(p, th, p.length_m);
        }
        (x, y)
    };
    Ok(DesignReport {
        straights: pieces
            .iter()
            .filter(|p| p.straight)
            .map(|p| (seg_label(&spec, p.seg), p.length_m))
            .collect(),
        closure_gap_m: ex.hypot(ey),
        length_m: pieces.iter().map(|p| p.length_m).sum(),
        total_turning_rad: pieces.iter().map(Piece::turn_rad).sum(),
    })
}

/// A designed course, built.
pub(crate) struct Designed {
    pub spec: SpecFile,
    pub samples: Samples,
    pub ref_stations: Vec<(f64, PointRef)>,
}

/// Parses, validates and builds the segment spec in `text` (from `file`).
pub(crate) fn build(file: &str, text: &str) -> Result<Designed, CourseError> {
    let mut spec: SpecFile = parse_toml(file, text)?;
    let c = Checker::new(file);
    spec.apply_calibration(&c)?;
    for (k, v) in [
        ("start.x_m", spec.start.x_m),
        ("start.y_m", spec.start.y_m),
        ("start.z_m", spec.start.z_m),
        ("start.heading_deg", spec.start.heading_deg),
    ] {
        if !v.is_finite() {
            return Err(c.error(k, format!("must be finite, found {v}")).into());
        }
    }
    if let Some(l) = spec.length_m {
        c.positive("length_m", l)?;
    }
    let mut pieces = expand(file, &spec)?;
    solve_closure(&c, &spec, &mut pieces)?;
    let len: f64 = pieces.iter().map(|p| p.length_m).sum();
    if len.is_nan() || len <= 0.0 {
        return Err(c.error("segment", "the segments have no length").into());
    }
    if len > super::MAX_COURSE_LENGTH_M {
        return Err(CourseError::TooLong {
            file: file.to_string(),
            length_m: len,
            max_m: super::MAX_COURSE_LENGTH_M,
        });
    }
    if let Some(target) = spec.length_m {
        if (len - target).abs() > LENGTH_TOL_M {
            return Err(c
                .error(
                    "length_m",
                    format!("says {target} m but the segments add up to {len:.3} m"),
                )
                .into());
        }
    }
    let elev = elevation(&c, &spec, &pieces, len)?;
    let (mut samples, (ex, ey, _)) = trace(&pieces, &spec, &elev, len);
    let turning: f64 = pieces.iter().map(Piece::turn_rad).sum();
    if spec.closed {
        let gap = (ex - spec.start.x_m).hypot(ey - spec.start.y_m);
        if gap > CLOSURE_TOL_M {
            return Err(c
                .error(
                    "closed",
                    format!(
                        "the segments end {gap:.3} m from the start (east {:.3} m, north {:.3} m \
                         off); fix the lengths or list straights under [closure] solve",
                        ex - spec.start.x_m,
                        ey - spec.start.y_m
                    ),
                )
                .into());
        }
        let turns = turning / TAU;
        if (turns - turns.round()).abs() * TAU > HEADING_CLOSURE_TOL_RAD {
            return Err(c
                .error(
                    "closed",
                    format!(
                        "the turns add up to {:.4} degrees; a loop must turn a whole number of \
                         times (360, 0 for a figure-eight)",
                        turning.to_degrees()
                    ),
                )
                .into());
        }
        let (z_end, _) = elev.at(len);
        let (z_start, _) = elev.at(0.0);
        if (z_end - z_start).abs() > ELEVATION_CLOSURE_TOL_M {
            return Err(c
                .error(
                    "elevation",
                    format!(
                        "the loop ends {:.3} m above its start; its grades or profile must \
                         return to the start elevation",
                        z_end - z_start
                    ),
                )
                .into());
        }
        samples.close_seam();
    }
    // Stations where each segment starts, for naming places in errors.
    let mut ref_stations = Vec::new();
    let mut s = 0.0;
    let mut last_seg = usize::MAX;
    for p in &pieces {
        if p.seg != last_seg {
            ref_stations.push((s, PointRef::Key(seg_label(&spec, p.seg))));
            last_seg = p.seg;
        }
        s += p.length_m;
    }
    if let Some(dir) = &spec.drive_direction {
        let want_ccw = match dir.as_str() {
            "ccw" => true,
            "cw" => false,
            other => {
                return Err(c
                    .error(
                        "drive_direction",
                        format!("must be \"cw\" or \"ccw\", found \"{other}\""),
                    )
                    .into())
            }
        };
        if !spec.closed {
            return Err(c
                .error(
                    "drive_direction",
                    "applies to loops only; an open course is driven from its first segment",
                )
                .into());
        }
        if turning.abs() < std::f64::consts::PI {
            return Err(c
                .error(
                    "drive_direction",
                    "this loop turns 0 degrees in all (a figure-eight) and has no cw/ccw sense",
                )
                .into());
        }
        if want_ccw != (turning > 0.0) {
            samples = samples.reversed();
            ref_stations = ref_stations
                .into_iter()
                .map(|(st, r)| ((len - st).rem_euclid(len), r))
                .collect();
            ref_stations.sort_by(|a, b| a.0.total_cmp(&b.0));
        }
    }
    Ok(Designed {
        spec,
        samples,
        ref_stations,
    })
}
