//! The centreline sampled at uniform arc-length spacing, as a struct of arrays.

use crate::grid::count_f64;
use drivers::path::wrap_angle;
use std::f64::consts::PI;

/// Target spacing of the stored samples, m. The paper evaluates curvature and grade "at a 1M
/// increment along the course" ([@paper-munson]); the actual spacing is
/// `length / ceil(length / 1 m)`, the nearest value not above 1 m that divides the length
/// evenly, so both ends (and a loop's seam) fall on a sample.
pub const SAMPLE_SPACING_M: f64 = 1.0;

/// Relative slack when rounding `length / spacing` up to a whole count, so a length that is a
/// whole number of metres up to float error (2430.0000000001) gets exactly that many intervals.
const COUNT_ROUNDING_SLACK: f64 = 1e-9;

/// Number of intervals for a course of `length_m` at [`SAMPLE_SPACING_M`] (at least 1).
pub(crate) fn interval_count(length_m: f64) -> usize {
    ((length_m / SAMPLE_SPACING_M) * (1.0 - COUNT_ROUNDING_SLACK))
        .ceil()
        .max(1.0) as usize
}

/// Samples `0..=n` of a centreline at stations `k * spacing_m`. On a closed loop the last sample
/// repeats the first (same place, same heading), so interpolation never needs to wrap indices.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Samples {
    /// Closed loop?
    pub closed: bool,
    /// Spacing between samples, m.
    pub spacing_m: f64,
    /// Station of each sample, m.
    pub station_m: Vec<f64>,
    /// East, m.
    pub x_m: Vec<f64>,
    /// North, m.
    pub y_m: Vec<f64>,
    /// Elevation, m.
    pub z_m: Vec<f64>,
    /// Heading, rad, counter-clockwise from east, wrapped to (-pi, pi].
    pub heading_rad: Vec<f64>,
    /// Signed curvature, 1/m, positive turning left.
    pub curvature_per_m: Vec<f64>,
    /// Grade dz/ds (rise over horizontal run), positive uphill in the driving direction.
    pub grade: Vec<f64>,
}

impl Samples {
    /// Empty arrays for `n + 1` samples at `spacing_m`, stations filled in.
    pub fn with_intervals(closed: bool, n: usize, spacing_m: f64) -> Self {
        let m = n + 1;
        Self {
            closed,
            spacing_m,
            station_m: (0..m).map(|k| k as f64 * spacing_m).collect(),
            x_m: Vec::with_capacity(m),
            y_m: Vec::with_capacity(m),
            z_m: Vec::with_capacity(m),
            heading_rad: Vec::with_capacity(m),
            curvature_per_m: Vec::with_capacity(m),
            grade: Vec::with_capacity(m),
        }
    }

    /// Appends one sample.
    pub fn push(&mut self, x: f64, y: f64, z: f64, heading: f64, curvature: f64, grade: f64) {
        self.x_m.push(x);
        self.y_m.push(y);
        self.z_m.push(z);
        self.heading_rad.push(wrap_angle(heading));
        self.curvature_per_m.push(curvature);
        self.grade.push(grade);
    }

    /// Number of intervals `n` (samples are `0..=n`).
    pub fn intervals(&self) -> usize {
        self.x_m.len() - 1
    }

    /// Length, m.
    pub fn length_m(&self) -> f64 {
        count_f64(self.intervals()) * self.spacing_m
    }

    /// On a loop, makes the last sample an exact copy of the first (the seam).
    pub fn close_seam(&mut self) {
        let n = self.intervals();
        self.x_m[n] = self.x_m[0];
        self.y_m[n] = self.y_m[0];
        self.z_m[n] = self.z_m[0];
        self.heading_rad[n] = self.heading_rad[0];
        self.curvature_per_m[n] = self.curvature_per_m[0];
        self.grade[n] = self.grade[0];
    }

    /// The same centreline driven the other way: sample `k` of the result is sample `n - k` of
    /// this one; the heading turns by pi, and curvature and grade change sign (a left bend
    /// becomes a right bend, a climb a descent). A loop keeps its start point.
    pub fn reversed(&self) -> Samples {
        let n = self.intervals();
        let mut out = Samples::with_intervals(self.closed, n, self.spacing_m);
        for k in 0..=n {
            let j = n - k;
            out.push(
                self.x_m[j],
                self.y_m[j],
                self.z_m[j],
                self.heading_rad[j] + PI,
                -self.curvature_per_m[j],
                -self.grade[j],
            );
        }
        out
    }

    /// Heading change summed over the samples, rad (the unwrapped heading at the end minus at
    /// the start): +2 pi for a counter-clockwise loop, -2 pi clockwise, 0 for a figure-eight.
    pub fn total_turning_rad(&self) -> f64 {
        self.heading_rad
            .windows(2)
            .map(|w| wrap_angle(w[1] - w[0]))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn arc() -> Samples {
        // Quarter circle of radius 10 m turning left, climbing 1 %.
        let r = 10.0;
        let n = 15;
        let len = r * PI / 2.0;
        let ds = len / n as f64;
        let mut s = Samples::with_intervals(false, n, ds);
        for k in 0..=n {
            let a = k as f64 * ds / r;
            s.push(
                r * a.sin(),
                r * (1.0 - a.cos()),
                0.01 * k as f64 * ds,
                a,
                1.0 / r,
                0.01,
            );
        }
        s
    }

    #[test]
    fn interval_count_rounds_up_but_not_on_float_noise() {
        assert_eq!(interval_count(2430.0), 2430);
        assert_eq!(interval_count(2430.0 + 1e-9), 2430);
        assert_eq!(interval_count(2430.2), 2431);
        assert_eq!(interval_count(0.3), 1);
    }

    #[test]
    fn reversal_flips_curvature_grade_and_heading() {
        let s = arc();
        let r = s.reversed();
        let n = s.intervals();
        assert_eq!(r.x_m[0], s.x_m[n]);
        assert!((r.curvature_per_m[3] + 0.1).abs() < 1e-12);
        assert!((r.grade[3] + 0.01).abs() < 1e-12);
        assert!((wrap_angle(r.heading_rad[0] - s.heading_rad[n] - PI)).abs() < 1e-12);
        assert!((s.total_turning_rad() - PI / 2.0).abs() < 1e-12);
        assert!((r.total_turning_rad() + PI / 2.0).abs() < 1e-12);
        let rr = r.reversed();
        for k in 0..=n {
            assert_eq!(
                (rr.x_m[k], rr.curvature_per_m[k]),
                (s.x_m[k], s.curvature_per_m[k])
            );
            assert!(wrap_angle(rr.heading_rad[k] - s.heading_rad[k]).abs() < 1e-12);
        }
    }
}
