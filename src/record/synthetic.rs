//! Synthetic run data for tests, the `record_demo` example and the recording benchmark: a
//! vehicle driving a circle on a sinusoidal hill with 40 sinusoidal signals. Not physics; it only
//! has the shape of a real run (same signal count and entity tree, smooth values, a look-ahead
//! point on the path ahead).

use std::f64::consts::{FRAC_PI_2, TAU};

use super::{Footprint, Pose2, Signal, SignalSet};

/// The demo signal table: 40 signals in the subsystem tree a real run uses, with plots named as
/// a real run's are (`transmission/state`), except the course's, whose name is derived.
pub const DEMO_SIGNALS: &[Signal] = &[
    Signal::new("vehicle/speed", "speed", "m/s"),
    Signal::new("vehicle/accel", "acceleration", "m/s^2"),
    Signal::new("vehicle/yaw_rate", "yaw rate", "rad/s"),
    Signal::new("vehicle/heading", "heading", "rad"),
    Signal::new("engine/speed", "engine speed", "rpm"),
    Signal::new("engine/torque", "engine torque", "N m"),
    Signal::new("engine/power", "engine power", "kW"),
    Signal::new("transmission/range", "range", "1").in_plot("transmission/state"),
    Signal::new("transmission/hsu_left_stroke", "left HSU stroke", "1")
        .in_plot("transmission/state"),
    Signal::new("transmission/hsu_right_stroke", "right HSU stroke", "1")
        .in_plot("transmission/state"),
    Signal::new("transmission/ratio_left", "left ratio", "1").in_plot("transmission/state"),
    Signal::new("transmission/ratio_right", "right ratio", "1").in_plot("transmission/state"),
    Signal::new("transmission/output_speed", "output speed", "rad/s"),
    Signal::new("tracks/left/speed", "left track speed", "m/s").in_plot("tracks/speed"),
    Signal::new("tracks/left/force", "left track force", "N").in_plot("tracks/force"),
    Signal::new("tracks/left/slip", "left track slip", "1").in_plot("tracks/slip"),
    Signal::new("tracks/right/speed", "right track speed", "m/s").in_plot("tracks/speed"),
    Signal::new("tracks/right/force", "right track force", "N").in_plot("tracks/force"),
    Signal::new("tracks/right/slip", "right track slip", "1").in_plot("tracks/slip"),
    Signal::new("steering/radius", "turn radius", "m"),
    Signal::new("steering/curvature", "path curvature", "1/m"),
    Signal::new("steering/yaw_moment", "resisting yaw moment", "N m"),
    Signal::new("driver/throttle", "throttle", "1").in_plot("driver/controls"),
    Signal::new("driver/brake", "brake", "1").in_plot("driver/controls"),
    Signal::new("driver/yoke", "yoke", "1").in_plot("driver/controls"),
    Signal::new("driver/target_speed", "target speed", "m/s"),
    Signal::new("driver/cross_track", "cross-track error", "m"),
    Signal::new("driver/heading_error", "heading error", "rad"),
    Signal::new("driver/lookahead_x", "look-ahead east", "m").in_plot("driver/lookahead"),
    Signal::new("driver/lookahead_y", "look-ahead north", "m").in_plot("driver/lookahead"),
    Signal::new("course/station", "station", "m"),
    Signal::new("course/grade", "grade", "%"),
    Signal::new("course/elevation", "elevation", "m"),
    Signal::new("course/curvature", "course curvature", "1/m"),
    Signal::new("resistance/rolling", "rolling resistance", "N").in_plot("resistance/forces"),
    Signal::new("resistance/aero", "aerodynamic drag", "N").in_plot("resistance/forces"),
    Signal::new("resistance/grade", "grade resistance", "N").in_plot("resistance/forces"),
    Signal::new("fuel/rate", "fuel rate", "g/s"),
    Signal::new("fuel/used", "fuel used", "kg"),
    Signal::new("fuel/rate_lph", "fuel rate", "L/h"),
];

/// A synthetic run around a circle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CircleRun {
    /// Circle radius, m.
    pub radius_m: f64,
    /// Mean speed, m/s.
    pub speed_mps: f64,
    /// Hill amplitude: elevation is `amp * sin(2 theta)`, m.
    pub elevation_amp_m: f64,
    /// Time between samples, s.
    pub dt_s: f64,
    /// Look-ahead distance of the synthetic driver, m.
    pub lookahead_m: f64,
}

impl Default for CircleRun {
    fn default() -> Self {
        Self {
            radius_m: 200.0,
            speed_mps: 10.0,
            elevation_amp_m: 8.0,
            dt_s: 0.02,
            lookahead_m: 20.0,
        }
    }
}

impl CircleRun {
    /// The signal set of the demo run.
    pub fn signals() -> SignalSet {
        SignalSet::new(DEMO_SIGNALS)
    }

    /// A Bradley-sized footprint: 6.55 m x 3.60 m x 2.98 m (M2A2, Wikipedia figures,
    /// [@m2a2-height]).
    pub fn footprint() -> Footprint {
        Footprint {
            length_m: 6.55,
            width_m: 3.60,
            height_m: 2.98,
        }
    }

    fn elevation(&self, theta: f64) -> f64 {
        self.elevation_amp_m * (2.0 * theta).sin()
    }

    /// The course: `n` points around the circle, `[east, north, elevation]` (closed loop).
    pub fn course(&self, n: usize) -> Vec<[f64; 3]> {
        (0..n)
            .map(|i| {
                let th = TAU * i as f64 / n as f64;
                [
                    self.radius_m * th.cos(),
                    self.radius_m * th.sin(),
                    self.elevation(th),
                ]
            })
            .collect()
    }

    /// Sample `k`: writes one value per [`DEMO_SIGNALS`] entry into `values` and returns
    /// `(time_s, distance_m, pose)`. Allocation-free.
    pub fn sample(&self, k: u64, values: &mut [f64]) -> (f64, f64, Pose2) {
        let t = k as f64 * self.dt_s;
        let dist = self.speed_mps * t;
        let th = dist / self.radius_m;
        let pose = Pose2 {
            x: self.radius_m * th.cos(),
            y: self.radius_m * th.sin(),
            z: self.elevation(th),
            heading: th + FRAC_PI_2,
        };
        let la = th + self.lookahead_m / self.radius_m;
        for (i, v) in values.iter_mut().enumerate() {
            // A distinct slow sinusoid per signal, offset so the plots do not overlap.
            let f = 0.05 + 0.013 * i as f64;
            *v = 10.0 * i as f64 + (TAU * f * t + i as f64).sin();
        }
        if let Some(v) = values.get_mut(28) {
            *v = self.radius_m * la.cos();
        }
        if let Some(v) = values.get_mut(29) {
            *v = self.radius_m * la.sin();
        }
        (t, dist, pose)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::record::{LOOKAHEAD_X_ENTITY, LOOKAHEAD_Y_ENTITY};

    #[test]
    fn demo_set_is_valid_with_forty_signals_and_lookahead() {
        let s = CircleRun::signals();
        assert!(s.validate().is_ok());
        assert_eq!(s.len(), 40);
        assert_eq!(s.index_of(LOOKAHEAD_X_ENTITY), Some(28));
        assert_eq!(s.index_of(LOOKAHEAD_Y_ENTITY), Some(29));
    }

    #[test]
    fn pose_stays_on_the_circle_and_lookahead_is_ahead() {
        let run = CircleRun::default();
        let mut v = vec![0.0; 40];
        for k in [0, 100, 12_345] {
            let (_, _, p) = run.sample(k, &mut v);
            assert!(((p.x * p.x + p.y * p.y).sqrt() - run.radius_m).abs() < 1e-9);
            let (dx, dy) = (v[28] - p.x, v[29] - p.y);
            // The look-ahead point lies in front: positive along the heading.
            assert!(dx * p.heading.cos() + dy * p.heading.sin() > 0.0);
        }
    }
}
