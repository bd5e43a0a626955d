//! From cleaned track points to the 1 m samples: smooth x, y and z against chord length (see
//! [`super::smooth`]), take heading, curvature and grade from the derivatives of the smooth fit,
//! then resample at uniform arc length.
//!
//! On the smoother's grid (parameter `u`, chord length of the raw track), with `'` = d/du by
//! central differences of the smoothed values:
//!
//! ```text
//!   heading   theta = atan2(y', x')
//!   curvature kappa = (x' y'' - y' x'') / (x'^2 + y'^2)^(3/2)     (signed, + turning left)
//!   grade     g     = z' / sqrt(x'^2 + y'^2)                      (dz/ds, s = plan arc length)
//!   arc length s(u) = integral of sqrt(x'^2 + y'^2) du            (trapezoidal)
//! ```
//!
//! The output stations `k * L / n` are located in `s(u)`; x, y and z are interpolated by cubic
//! Hermite polynomials using the derivatives (error O(du^4)), heading, curvature and grade
//! linearly. Curvature is thus the curvature of the smooth fit, never a difference of noisy
//! positions. Stations are plan (horizontal) arc length; grade is rise over that run.

use super::error::PointRef;
use super::samples::{interval_count, Samples};
use super::smooth::{
    cutoff_for_noise, lambda_for_cutoff, smooth, Grid, IllPosed, CURVATURE_NOISE_TARGET_PER_M,
    GRADE_NOISE_TARGET, GRID_STEP_M, PAD_CUTOFF_WAVELENGTHS,
};
use super::track::CleanTrack;
use drivers::path::wrap_angle;

/// How much to smooth imported points.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Smoothing {
    /// Estimate the noise from the points and choose the cut-off from it (the default).
    #[default]
    Auto,
    /// Use this noise standard deviation, m, per horizontal axis and for the elevation.
    Noise {
        /// Per horizontal axis, m.
        horizontal_m: f64,
        /// Elevation, m.
        vertical_m: f64,
    },
    /// Use these cut-off wavelengths, m.
    Cutoff {
        /// For east and north, m.
        horizontal_m: f64,
        /// For the elevation, m.
        vertical_m: f64,
    },
}

/// What the smoother did to an imported track.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SmoothingReport {
    /// Noise sigma per horizontal axis used, m (estimated unless given).
    pub sigma_horizontal_m: f64,
    /// Elevation noise sigma used, m.
    pub sigma_vertical_m: f64,
    /// Median spacing of the input points, m.
    pub median_spacing_m: f64,
    /// Cut-off wavelength for east and north, m (half-power point of the smoother).
    pub cutoff_horizontal_m: f64,
    /// Cut-off wavelength for the elevation, m.
    pub cutoff_vertical_m: f64,
}

/// Speeds `|r'|` below this (in m per m of chord) mean the smooth fit stopped or turned back:
/// curvature there is reported as infinite, which the radius check then rejects.
const MIN_PARAM_SPEED: f64 = 1e-6;

/// Samples of a smoothed track plus, per raw point, its station (for naming error places).
pub(crate) struct Resampled {
    pub samples: Samples,
    pub report: SmoothingReport,
    pub ref_stations: Vec<(f64, PointRef)>,
}

/// Smooths and resamples `t`.
pub(crate) fn resample(t: &CleanTrack, smoothing: Smoothing) -> Result<Resampled, IllPosed> {
    let closed = t.closure.is_closed();
    let h = t.median_spacing_m;
    let (sig_h, sig_z) = match smoothing {
        Smoothing::Noise {
            horizontal_m,
            vertical_m,
        } => (horizontal_m, vertical_m),
        _ => (t.sigma_h_m, t.sigma_z_m),
    };
    let (lc_h, lc_z) = match smoothing {
        Smoothing::Cutoff {
            horizontal_m,
            vertical_m,
        } => (horizontal_m, vertical_m),
        _ => (
            cutoff_for_noise(sig_h, h, 2, CURVATURE_NOISE_TARGET_PER_M),
            cutoff_for_noise(sig_z, h, 1, GRADE_NOISE_TARGET),
        ),
    };
    let report = SmoothingReport {
        sigma_horizontal_m: sig_h,
        sigma_vertical_m: sig_z,
        median_spacing_m: h,
        cutoff_horizontal_m: lc_h,
        cutoff_vertical_m: lc_z,
    };

    // Chord-length parameter of the raw points; on a loop `total` includes the closing chord.
    let m = t.points.len();
    let mut u = Vec::with_capacity(m);
    let mut acc = 0.0;
    for i in 0..m {
        if i > 0 {
            let (a, b) = (&t.points[i - 1], &t.points[i]);
            acc += (b[0] - a[0]).hypot(b[1] - a[1]);
        }
        u.push(acc);
    }
    let total = if closed {
        let (a, b) = (&t.points[m - 1], &t.points[0]);
        acc + (b[0] - a[0]).hypot(b[1] - a[1])
    } else {
        acc
    };
    // Weight: each point's share of chord length.
    let w: Vec<f64> = (0..m)
        .map(|i| {
            let before = if i > 0 {
                u[i] - u[i - 1]
            } else if closed {
                total - u[m - 1]
            } else {
                0.0
            };
            let after = if i + 1 < m {
                u[i + 1] - u[i]
            } else if closed {
                total - u[m - 1]
            } else {
                0.0
            };
            0.5 * (before + after)
        })
        .collect();

    let cells = ((total / GRID_STEP_M).ceil() as usize).max(2);
    let du = total / cells as f64;
    // Padding (loops): nodes before 0 and after `total`, observations repeated by whole laps.
    let pad = if closed {
        (PAD_CUTOFF_WAVELENGTHS * lc_h.max(lc_z) / du).ceil() as usize
    } else {
        0
    };
    let grid = Grid {
        u0: -(pad as f64) * du,
        du,
        nodes: cells + 1 + 2 * pad,
    };
    let (mut ou, mut ow, mut ox, mut oy, mut oz) = (vec![], vec![], vec![], vec![], vec![]);
    let laps = if closed {
        (pad as f64 * du / total).ceil() as i64 + 1
    } else {
        0
    };
    let (lo, hi) = (grid.u0, grid.u0 + (grid.nodes - 1) as f64 * du);
    for lap in -laps..=laps {
        for i in 0..m {
            let ui = u[i] + lap as f64 * total;
            if ui < lo || ui > hi {
                continue;
            }
            ou.push(ui);
            ow.push(w[i]);
            ox.push(t.points[i][0]);
            oy.push(t.points[i][1]);
            oz.push(t.points[i][2]);
        }
    }
    let xy = smooth(&grid, &ou, &ow, &[&ox, &oy], lambda_for_cutoff(lc_h))?;
    let zz = smooth(&grid, &ou, &ow, &[&oz], lambda_for_cutoff(lc_z))?;
    let (fx, fy, fz) = (&xy[0], &xy[1], &zz[0]);

    // Derivatives on nodes pad..=pad+cells (u from 0 to total).
    let nn = grid.nodes;
    let d1 = |f: &[f64], j: usize| -> f64 {
        if j == 0 {
            (-3.0 * f[0] + 4.0 * f[1] - f[2]) / (2.0 * du)
        } else if j == nn - 1 {
            (3.0 * f[j] - 4.0 * f[j - 1] + f[j - 2]) / (2.0 * du)
        } else {
            (f[j + 1] - f[j - 1]) / (2.0 * du)
        }
    };
    let d2 = |f: &[f64], j: usize| -> f64 {
        let j = j.clamp(1, nn - 2);
        (f[j + 1] - 2.0 * f[j] + f[j - 1]) / (du * du)
    };
    let k_nodes = cells + 1;
    let mut xs = Vec::with_capacity(k_nodes);
    let mut ys = Vec::with_capacity(k_nodes);
    let mut zs = Vec::with_capacity(k_nodes);
    let mut dx = Vec::with_capacity(k_nodes);
    let mut dy = Vec::with_capacity(k_nodes);
    let mut dz = Vec::with_capacity(k_nodes);
    let mut th = Vec::with_capacity(k_nodes);
    let mut ka = Vec::with_capacity(k_nodes);
    let mut gr = Vec::with_capacity(k_nodes);
    let mut sp = Vec::with_capacity(k_nodes);
    for j in pad..pad + k_nodes {
        let (x1, y1, z1) = (d1(fx, j), d1(fy, j), d1(fz, j));
        let (x2, y2) = (d2(fx, j), d2(fy, j));
        let v = x1.hypot(y1);
        xs.push(fx[j]);
        ys.push(fy[j]);
        zs.push(fz[j]);
        dx.push(x1);
        dy.push(y1);
        dz.push(z1);
        th.push(y1.atan2(x1));
        if v > MIN_PARAM_SPEED {
            ka.push((x1 * y2 - y1 * x2) / (v * v * v));
            gr.push(z1 / v);
        } else {
            ka.push(f64::INFINITY);
            gr.push(0.0);
        }
        sp.push(v.max(MIN_PARAM_SPEED));
    }
    // Arc length at the nodes.
    let mut s = Vec::with_capacity(k_nodes);
    s.push(0.0);
    for j in 1..k_nodes {
        let prev = s[j - 1];
        s.push(prev + 0.5 * (sp[j - 1] + sp[j]) * du);
    }
    let length = s[k_nodes - 1];
    let n = interval_count(length);
    let ds = length / n as f64;
    let mut out = Samples::with_intervals(closed, n, ds);
    let mut j = 0;
    for k in 0..=n {
        let st = k as f64 * ds;
        while j + 2 < k_nodes && s[j + 1] < st {
            j += 1;
        }
        let tau = ((st - s[j]) / (s[j + 1] - s[j])).clamp(0.0, 1.0);
        let (h00, h10, h01, h11) = hermite(tau);
        let herm = |f: &[f64], d: &[f64]| {
            h00 * f[j] + h10 * du * d[j] + h01 * f[j + 1] + h11 * du * d[j + 1]
        };
        let lerp = |f: &[f64]| f[j] + tau * (f[j + 1] - f[j]);
        out.push(
            herm(&xs, &dx),
            herm(&ys, &dy),
            herm(&zs, &dz),
            th[j] + tau * wrap_angle(th[j + 1] - th[j]),
            lerp(&ka),
            lerp(&gr),
        );
    }
    if closed {
        out.close_seam();
    }
    // Station of each raw point: its chord parameter mapped through s(u).
    let ref_stations = u
        .iter()
        .zip(&t.refs)
        .map(|(&ui, r)| {
            let f = (ui / du).clamp(0.0, (k_nodes - 1) as f64);
            let jj = (f.floor() as usize).min(k_nodes - 2);
            let st = s[jj] + (f - jj as f64) * (s[jj + 1] - s[jj]);
            (st, r.clone())
        })
        .collect();
    Ok(Resampled {
        samples: out,
        report,
        ref_stations,
    })
}

/// Cubic Hermite basis at `t` in [0, 1]: `(h00, h10, h01, h11)`.
fn hermite(t: f64) -> (f64, f64, f64, f64) {
    let t2 = t * t;
    let t3 = t2 * t;
    (
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        -2.0 * t3 + 3.0 * t2,
        t3 - t2,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::course::track::Track;
    use std::f64::consts::PI;

    fn circle_track(r: f64, spacing: f64, closed: Option<bool>) -> CleanTrack {
        let n = (2.0 * PI * r / spacing).round() as usize;
        let pts: Vec<[f64; 3]> = (0..n)
            .map(|k| {
                let a = k as f64 / n as f64 * 2.0 * PI;
                [r * a.sin(), r - r * a.cos(), 0.0]
            })
            .collect();
        let refs = (0..n).map(|i| PointRef::Line(i as u64)).collect();
        Track {
            file: "c".into(),
            name: "c".into(),
            source: String::new(),
            closed,
            points: pts,
            refs,
        }
        .clean()
        .expect("clean")
    }

    #[test]
    fn clean_circle_points_give_its_curvature_and_length() {
        // 5 m spacing, exact points: the fit is near-interpolating.
        let t = circle_track(50.0, 5.0, Some(true));
        let r = resample(&t, Smoothing::Auto).expect("posed").samples;
        let len = 2.0 * PI * 50.0;
        assert!(
            (r.length_m() - len).abs() < 0.05,
            "{} vs {len}",
            r.length_m()
        );
        for &k in &r.curvature_per_m {
            assert!((k - 0.02).abs() < 2e-4, "{k}");
        }
        // Every sample lies on the circle.
        for (x, y) in r.x_m.iter().zip(&r.y_m) {
            assert!((x.hypot(y - 50.0) - 50.0).abs() < 0.01);
        }
    }

    #[test]
    fn sparse_circle_points_still_give_its_curvature() {
        // 25 m spacing on a 50 m circle: the chords cut 1.6 m inside; the spline does not.
        let t = circle_track(50.0, 25.0, Some(true));
        let r = resample(&t, Smoothing::Auto).expect("posed").samples;
        let worst = r
            .curvature_per_m
            .iter()
            .fold(0.0_f64, |m, k| m.max((k - 0.02).abs()));
        assert!(worst < 0.002, "worst curvature error {worst}");
    }
}
