//! The PID path follower: steers the hull along the course centreline and holds a planned speed,
//! acting only through throttle, brake and yoke.
//!
//! **Lateral.** A yaw-rate command from path-curvature feed-forward plus a Stanley-type
//! correction of heading and cross-track error ([@stanley-law], in a skid-steer form: a yaw-rate
//! command instead of a steering angle):
//!
//! ```text
//! Omega_cmd = V kappa_path(s + V t_p) - (psi_e + atan(k_e e / (|V| + v_s))) / tau_h
//! ```
//!
//! then an inner yaw-rate loop to the yoke: `yoke = Omega_cmd / G_hat + PI(Omega_cmd - Omega)`,
//! where `G_hat` is the yaw rate per unit yoke the driver has seen (learned online, like a driver
//! getting the feel of the vehicle; the driver knows nothing of gears).
//!
//! On a straight path with the yaw rate following its command, `e' = V psi_e` and
//! `psi_e' = Omega_cmd` give, for small errors, the closed-loop cross-track dynamics
//!
//! ```text
//! e'' + e' / tau_h + (k / tau_h) e = 0,   k = k_e V / (V + v_s)
//! ```
//!
//! a damped oscillator with `wn = sqrt(k / tau_h)` and `zeta = 1 / (2 sqrt(k tau_h))`, nearly
//! independent of speed (the Stanley property, [@drv-stanley-dynamics]). The driver file chooses `k_e tau_h = 1`
//! (`zeta = 0.5`) and `wn = 2 rad/s`; the feed-forward preview time stands for the
//! yoke-to-yaw-rate lag (measured on Munson laps, see drivers/pid-follower.toml).
//!
//! **Longitudinal.** The allowed speed ahead is the least of the target and `sqrt(a_y,max / |kappa|)`
//! over the preview distance, brought back to now by the braking limit
//! (`v_now <= sqrt(v_allow^2 + 2 b d)`); the set point follows it through the jerk-limited
//! trajectory generator (`traj`, velocity interface); a PID turns the speed error into throttle
//! (output >= 0) or brake (output < 0).

use traj::{Input, Limits, Otg, State};

use crate::observation::{Controls, Observation};
use crate::path::wrap_angle;
use crate::pid::{Pid, PidGains};
use crate::{Driver, DriverTelemetry};

/// The follower's parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FollowerParams {
    /// Target (cruise) speed, m/s.
    pub target_speed_mps: f64,
    /// Largest lateral acceleration planned in turns, m/s².
    pub lateral_accel_max_mps2: f64,
    /// Planned acceleration limit, m/s².
    pub accel_max_mps2: f64,
    /// Planned braking limit (positive), m/s².
    pub decel_max_mps2: f64,
    /// Planned jerk limit, m/s³.
    pub jerk_max_mps3: f64,
    /// Curvature feed-forward preview time, s.
    pub feedforward_time_s: f64,
    /// Cross-track gain `k_e` of the Stanley term, 1/s... (dimensionless with `V`).
    pub cross_track_gain: f64,
    /// Softening speed `v_s` of the Stanley term, m/s.
    pub softening_speed_mps: f64,
    /// Heading-correction time constant `tau_h`, s.
    pub heading_time_constant_s: f64,
    /// Yaw-rate loop gains (yoke per rad/s).
    pub yaw_gains: PidGains,
    /// Initial guess of the yaw rate per unit yoke, rad/s (refined online).
    pub yaw_per_yoke_initial: f64,
    /// Speed-loop gains (throttle per m/s).
    pub speed_gains: PidGains,
}

/// Spacing of the allowed-speed profile, m (the course's own sample spacing).
const PROFILE_SPACING_M: f64 = 1.0;
/// Below this yoke magnitude the yaw-rate-per-yoke estimate is not updated (too little signal).
const GAIN_LEARN_MIN_YOKE: f64 = 0.05;
/// Low-pass factor of the yaw-per-yoke estimate per update.
const GAIN_LEARN_RATE: f64 = 0.02;

/// The path follower.
#[derive(Debug, Clone)]
pub struct PathFollower {
    p: FollowerParams,
    speed_pid: Pid,
    yaw_pid: Pid,
    otg: Option<Otg>,
    plan: State,
    yaw_per_yoke: f64,
    yoke: f64,
    hint: Option<f64>,
    telemetry: DriverTelemetry,
    /// Allowed speed at each metre of the path, built once per path (see `allowed_profile`).
    profile: Vec<f64>,
    profile_spacing_m: f64,
    /// Length and closedness of the path the profile was built for (read once, not per update).
    profile_length_m: f64,
    profile_closed: bool,
}

impl PathFollower {
    /// A follower with parameters `p`.
    pub fn new(p: FollowerParams) -> Self {
        Self {
            p,
            speed_pid: Pid::new(p.speed_gains, -1.0, 1.0),
            yaw_pid: Pid::new(p.yaw_gains, -1.0, 1.0),
            otg: None,
            plan: State::default(),
            yaw_per_yoke: p.yaw_per_yoke_initial,
            yoke: 0.0,
            hint: None,
            telemetry: DriverTelemetry::default(),
            profile: Vec::new(),
            profile_spacing_m: 1.0,
            profile_length_m: 0.0,
            profile_closed: false,
        }
    }

    /// Builds the allowed-speed profile of `path` once: at every metre the least of the target
    /// and `sqrt(a_y,max / |kappa|)`, then a backward pass `v_i <= sqrt(v_{i+1}^2 + 2 b ds)` (twice
    /// round a loop, so the braking before the start line sees the end of the lap). This is the
    /// preview `min over d of sqrt(v_allow(s + d)^2 + 2 b d)` with an unlimited horizon, evaluated
    /// once instead of every update.
    fn build_profile(&mut self, path: &dyn crate::PathPreview) {
        let p = self.p;
        let len = path.length_m();
        let n = (len / PROFILE_SPACING_M).ceil().max(1.0) as usize;
        let ds = len / n as f64;
        let mut v: Vec<f64> = (0..=n)
            .map(|i| {
                let k = path.point_at(i as f64 * ds).curvature_per_m.abs();
                if k > 0.0 {
                    (p.lateral_accel_max_mps2 / k)
                        .sqrt()
                        .min(p.target_speed_mps)
                } else {
                    p.target_speed_mps
                }
            })
            .collect();
        let passes = if path.is_closed() { 2 } else { 1 };
        for _ in 0..passes {
            if path.is_closed() {
                v[n] = v[n].min(v[0]);
            }
            for i in (0..n).rev() {
                let carry = (v[i + 1] * v[i + 1] + 2.0 * p.decel_max_mps2 * ds).sqrt();
                v[i] = v[i].min(carry);
            }
            if path.is_closed() {
                v[n] = v[0];
            }
        }
        self.profile = v;
        self.profile_spacing_m = ds;
        self.profile_length_m = len;
        self.profile_closed = path.is_closed();
    }

    /// The allowed speed at `station` (m/s), interpolated in the prebuilt profile.
    fn allowed_speed(&self, station: f64) -> f64 {
        let len = self.profile_length_m;
        let s = if self.profile_closed {
            // `rem_euclid` returns a station already on the loop unchanged (skip its `fmod`)
            if (0.0..len).contains(&station) {
                station
            } else {
                station.rem_euclid(len)
            }
        } else {
            station.clamp(0.0, len)
        };
        let x = s / self.profile_spacing_m;
        // `s >= 0`, so truncation is the floor (without libm's `floor` call)
        let i = (x as usize).min(self.profile.len().saturating_sub(2));
        let f = x - i as f64;
        self.profile[i] * (1.0 - f) + self.profile[i + 1] * f
    }
}

impl Driver for PathFollower {
    fn name(&self) -> &str {
        "pid-path-follower"
    }

    fn reset(&mut self) {
        *self = Self::new(self.p);
    }

    fn act(&mut self, obs: &Observation<'_>, dt: f64) -> Controls {
        let Some(path) = obs.path else {
            return Controls {
                throttle: 0.0,
                brake: 1.0,
                steer: 0.0,
            };
        };
        if self.profile.len() < 2 {
            self.build_profile(path);
        }
        let p = self.p;
        let pose = obs.pose;
        let proj = path.project(pose.x_m, pose.y_m, pose.heading_rad, self.hint);
        self.hint = Some(proj.station_m);
        let v = obs.speed_mps;
        // Lateral.
        // Only the curvature ahead and the look-ahead position are read: the path gives them
        // without interpolating whole points (two lookups per update).
        let curvature_ahead = path.curvature_at(proj.station_m + v.max(0.0) * p.feedforward_time_s);
        let psi_e = wrap_angle(proj.heading_error_rad);
        let e = proj.lateral_m;
        let correction = (psi_e
            + (p.cross_track_gain * e / (v.abs() + p.softening_speed_mps)).atan())
            / p.heading_time_constant_s;
        let yaw_cmd = v * curvature_ahead - correction;
        if self.yoke.abs() > GAIN_LEARN_MIN_YOKE && v.abs() > p.softening_speed_mps {
            let g = obs.yaw_rate_rps / self.yoke;
            if g > 0.0 {
                self.yaw_per_yoke += GAIN_LEARN_RATE * (g - self.yaw_per_yoke);
            }
        }
        let ff = yaw_cmd / self.yaw_per_yoke;
        let fb = self.yaw_pid.update(yaw_cmd, obs.yaw_rate_rps, dt);
        self.yoke = (ff + fb).clamp(-1.0, 1.0);
        // Longitudinal.
        let v_allow = self.allowed_speed(proj.station_m);
        let limits = Limits::new(p.target_speed_mps * 1.5, p.accel_max_mps2, p.jerk_max_mps3)
            .with_min_acceleration(-p.decel_max_mps2)
            .with_min_velocity(0.0);
        if self.otg.is_none() {
            self.otg = Otg::new(dt).ok();
        }
        if self.plan.velocity == 0.0 && self.plan.acceleration == 0.0 {
            self.plan.velocity = v.max(0.0);
        }
        let input = Input::velocity(self.plan, v_allow, 0.0, limits);
        match self.otg.as_mut().map(|o| o.update(&input)) {
            Some(Ok((_, next))) => self.plan = next,
            // without a plan (invalid period or limits) the set point is the allowed speed
            _ => self.plan = State::new(0.0, v_allow, 0.0),
        }
        let u = self.speed_pid.update(self.plan.velocity, v, dt);
        let (look_x, look_y) =
            path.position_at(proj.station_m + (v.max(0.0) * p.feedforward_time_s).max(1.0));
        self.telemetry = DriverTelemetry {
            target_speed_mps: self.plan.velocity,
            cross_track_m: e,
            heading_error_rad: psi_e,
            lookahead_x_m: look_x,
            lookahead_y_m: look_y,
            station_m: proj.station_m,
        };
        Controls::from_longitudinal(u, self.yoke)
    }

    fn telemetry(&self) -> DriverTelemetry {
        self.telemetry
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::observation::Pose;
    use crate::path::{PathPoint, Projection};
    use crate::PathPreview;

    /// The x axis, 10 km long.
    struct XAxis;

    impl PathPreview for XAxis {
        fn length_m(&self) -> f64 {
            1e4
        }
        fn is_closed(&self) -> bool {
            false
        }
        fn point_at(&self, s: f64) -> PathPoint {
            PathPoint {
                station_m: s,
                x_m: s,
                y_m: 0.0,
                z_m: 0.0,
                heading_rad: 0.0,
                curvature_per_m: 0.0,
                grade: 0.0,
            }
        }
        fn project(&self, x: f64, y: f64, h: f64, _hint: Option<f64>) -> Projection {
            Projection {
                station_m: x,
                lateral_m: y,
                heading_error_rad: h,
                point: self.point_at(x),
            }
        }
    }

    /// On a straight path, with a yaw rate that follows the command (a kinematic hull whose yaw
    /// rate per yoke is the follower's initial guess), the small-offset cross-track error obeys
    /// `e'' + e'/tau_h + k_e V/(V + v_s)/tau_h e = 0` (from `e' = V psi_e`,
    /// `psi_e' = Omega_cmd`): a damped oscillator with `wn = sqrt(k/tau_h)`,
    /// `zeta = 1/(2 sqrt(k tau_h))` for `k = k_e V/(V + v_s)`.
    #[test]
    fn cross_track_offset_decays_as_the_closed_form_second_order_system() {
        let p = FollowerParams {
            target_speed_mps: 10.0,
            lateral_accel_max_mps2: 3.0,
            accel_max_mps2: 1.0,
            decel_max_mps2: 1.5,
            jerk_max_mps3: 1.0,
            feedforward_time_s: 0.1,
            cross_track_gain: 2.0,
            softening_speed_mps: 1.0,
            heading_time_constant_s: 0.5,
            yaw_gains: PidGains {
                kp: 0.5,
                ki: 0.5,
                kd: 0.0,
            },
            yaw_per_yoke_initial: 0.5,
            speed_gains: PidGains {
                kp: 0.1,
                ki: 0.0,
                kd: 0.0,
            },
        };
        let mut f = PathFollower::new(p);
        let (v, dt, e0) = (10.0, 1e-3, 0.05);
        let (mut x, mut y, mut h, mut yaw_rate) = (0.0, e0, 0.0, 0.0);
        let k = p.cross_track_gain * v / (v + p.softening_speed_mps);
        let tau = p.heading_time_constant_s;
        let wn = (k / tau).sqrt();
        let zeta = 1.0 / (2.0 * (k * tau).sqrt());
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        let mut worst: f64 = 0.0;
        for i in 0..5000 {
            let t = i as f64 * dt;
            let closed = e0
                * (-zeta * wn * t).exp()
                * ((wd * t).cos() + zeta / (1.0 - zeta * zeta).sqrt() * (wd * t).sin());
            worst = worst.max((y - closed).abs());
            let obs = Observation {
                time_s: t,
                pose: Pose {
                    x_m: x,
                    y_m: y,
                    heading_rad: h,
                },
                speed_mps: v,
                yaw_rate_rps: yaw_rate,
                accel_mps2: 0.0,
                path: Some(&XAxis),
            };
            let c = f.act(&obs, dt);
            yaw_rate = p.yaw_per_yoke_initial * c.steer;
            x += v * h.cos() * dt;
            y += v * h.sin() * dt;
            h += yaw_rate * dt;
        }
        // 3 % of the initial offset: the Euler steps, the one-step yoke delay and atan/sin
        // nonlinearity at a 5 cm offset are well below it.
        assert!(
            worst < 0.03 * e0,
            "largest deviation from the closed form {worst} m"
        );
        assert!(y.abs() < 0.01 * e0, "settled: {y}");
    }
}
