//! The PID path follower's driver file (`drivers/pid-follower.toml`, `tracksim lap --driver FILE`):
//! lateral and speed-planning parameters and the speed-loop gain schedule, every value with its
//! provenance in a TOML comment.
//!
//! The schedule is a table of target speed -> ultimate gain `Ku`, ultimate period `Tu` and bias
//! throttle, measured by relay feedback (`tracksim tune`, [`crate::sim::relay::relay_speed_loop`]), plus
//! the name of the Ziegler-Nichols-family rule that turns them into PID gains
//! ([@pessen-rule], [@zn-overshoot-rules]). A lap linearly interpolates the schedule at its target
//! speed; outside the table's range the lap measures the loop by relay itself.

use std::path::Path;

use drivers::{FollowerParams, PidGains, TuningRule};
use serde::Deserialize;

use crate::sim::relay::UltimateGain;
use crate::units::G;
use crate::validate::{parse_toml, Checker, SpecError};

/// File name of the embedded default driver file in errors.
pub const PID_FOLLOWER_NAME: &str = "<embedded drivers/pid-follower.toml>";
/// The embedded default driver file (written by `tracksim tune`).
pub const PID_FOLLOWER_TOML: &str = include_str!("../../../drivers/pid-follower.toml");

/// The `[lateral]` table: the skid-steer Stanley law and its inner yaw-rate loop
/// (see [`drivers::follower`]).
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LateralSpec {
    /// Curvature feed-forward preview time, s.
    pub feedforward_time_s: f64,
    /// Cross-track gain `k_e` of the Stanley term (dimensionless with the speed).
    pub cross_track_gain: f64,
    /// Softening speed `v_s` of the Stanley term, m/s.
    pub softening_speed_mps: f64,
    /// Heading-correction time constant `tau_h`, s.
    pub heading_time_constant_s: f64,
    /// Initial guess of the yaw rate per unit yoke, rad/s (refined online).
    pub yaw_per_yoke_initial: f64,
    /// Yaw-rate loop proportional gain, yoke per rad/s.
    pub yaw_kp: f64,
    /// Yaw-rate loop integral gain, yoke per rad.
    pub yaw_ki: f64,
    /// Yaw-rate loop derivative gain, yoke per rad/s².
    pub yaw_kd: f64,
}

/// The `[speed_planning]` table: limits of the planned speed profile.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanningSpec {
    /// Largest lateral acceleration planned in turns, in g.
    pub lateral_accel_max_g: f64,
    /// Planned acceleration limit, m/s².
    pub accel_max_mps2: f64,
    /// Planned braking limit (positive), m/s².
    pub decel_max_mps2: f64,
    /// Planned jerk limit, m/s³.
    pub jerk_max_mps3: f64,
}

/// One `[[speed_loop.schedule]]` entry: a relay measurement at one target speed.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchedulePoint {
    /// Target speed of the relay test, km/h.
    pub speed_kph: f64,
    /// Ultimate gain, throttle per m/s.
    pub ku: f64,
    /// Ultimate period, s (of the test that gave `ku`; sets the derivative time).
    pub tu: f64,
    /// Longest ultimate period of the relay tests at this speed, s (sets the integral time).
    /// Absent in older files: then `tu`.
    #[serde(default)]
    pub tu_slowest: Option<f64>,
    /// Throttle that held the speed (relay bias).
    pub bias_throttle: f64,
}

impl SchedulePoint {
    /// The period that sets the integral time, s.
    pub fn tu_integral(&self) -> f64 {
        self.tu_slowest.unwrap_or(self.tu)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSpeedLoop {
    rule: String,
    #[serde(default)]
    schedule: Vec<SchedulePoint>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct RawDriverFile {
    lateral: LateralSpec,
    speed_planning: PlanningSpec,
    speed_loop: RawSpeedLoop,
}

/// A validated driver file.
#[derive(Debug, Clone, PartialEq)]
pub struct DriverFile {
    /// File name (for errors and reports).
    pub name: String,
    /// Lateral parameters.
    pub lateral: LateralSpec,
    /// Speed-planning parameters.
    pub planning: PlanningSpec,
    /// Rule turning `Ku`, `Tu` into speed-loop PID gains.
    pub rule: TuningRule,
    /// Relay measurements by increasing target speed.
    pub schedule: Vec<SchedulePoint>,
}

impl DriverFile {
    /// Parses and validates driver-file `text`; `file` names it in errors.
    pub fn parse(file: &str, text: &str) -> Result<Self, SpecError> {
        let raw: RawDriverFile = parse_toml(file, text)?;
        let c = Checker::new(file);
        let l = c.sub("lateral");
        let lat = raw.lateral;
        l.non_negative("feedforward_time_s", lat.feedforward_time_s)?;
        l.non_negative("cross_track_gain", lat.cross_track_gain)?;
        l.positive("softening_speed_mps", lat.softening_speed_mps)?;
        l.positive("heading_time_constant_s", lat.heading_time_constant_s)?;
        l.positive("yaw_per_yoke_initial", lat.yaw_per_yoke_initial)?;
        l.non_negative("yaw_kp", lat.yaw_kp)?;
        l.non_negative("yaw_ki", lat.yaw_ki)?;
        l.non_negative("yaw_kd", lat.yaw_kd)?;
        let p = c.sub("speed_planning");
        let pl = raw.speed_planning;
        // Above 1 g no track holds on any surface the model knows.
        p.in_range("lateral_accel_max_g", pl.lateral_accel_max_g, 0.01, 1.0)?;
        p.positive("accel_max_mps2", pl.accel_max_mps2)?;
        p.positive("decel_max_mps2", pl.decel_max_mps2)?;
        p.positive("jerk_max_mps3", pl.jerk_max_mps3)?;
        let s = c.sub("speed_loop");
        let rule = TuningRule::from_name(&raw.speed_loop.rule).ok_or_else(|| {
            let names: Vec<&str> = TuningRule::ALL.iter().map(|r| r.name()).collect();
            s.error(
                "rule",
                format!(
                    "unknown tuning rule `{}`; expected one of {}",
                    raw.speed_loop.rule,
                    names.join(", ")
                ),
            )
        })?;
        let schedule = raw.speed_loop.schedule;
        for (i, pt) in schedule.iter().enumerate() {
            let e = s.sub(&format!("schedule[{i}]"));
            e.positive("speed_kph", pt.speed_kph)?;
            e.positive("ku", pt.ku)?;
            e.positive("tu", pt.tu)?;
            if let Some(t) = pt.tu_slowest {
                e.in_range("tu_slowest", t, pt.tu, f64::INFINITY)?;
            }
            e.in_range("bias_throttle", pt.bias_throttle, 0.0, 1.0)?;
        }
        let speeds: Vec<f64> = schedule.iter().map(|p| p.speed_kph).collect();
        if !speeds.is_empty() {
            s.increasing("schedule.speed_kph", &speeds, 1)?;
        }
        Ok(Self {
            name: file.to_string(),
            lateral: lat,
            planning: pl,
            rule,
            schedule,
        })
    }

    /// Reads and validates the driver file at `path`.
    pub fn load(path: impl AsRef<Path>) -> Result<Self, SpecError> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SpecError::Parse {
            file: name.clone(),
            message: format!("cannot read driver file: {e}"),
        })?;
        Self::parse(&name, &text)
    }

    /// The embedded default, parsed once.
    pub fn embedded() -> &'static DriverFile {
        static PARSED: std::sync::OnceLock<DriverFile> = std::sync::OnceLock::new();
        PARSED.get_or_init(|| {
            Self::parse(PID_FOLLOWER_NAME, PID_FOLLOWER_TOML)
                .expect("the embedded driver file is valid (checked by a unit test)")
        })
    }

    /// The schedule's `Ku`, `Tu` and bias at `speed_kph`, linearly interpolated between the two
    /// nearest entries; `None` outside the table's speed range (the caller measures by relay).
    pub fn ultimate_gain_at(&self, speed_kph: f64) -> Option<UltimateGain> {
        let s = &self.schedule;
        let first = s.first()?;
        let last = s.last()?;
        if !(speed_kph >= first.speed_kph && speed_kph <= last.speed_kph) {
            return None;
        }
        let j = s
            .iter()
            .position(|p| p.speed_kph >= speed_kph)
            .unwrap_or(s.len() - 1);
        let b = s[j];
        if j == 0 || b.speed_kph == speed_kph {
            return Some(UltimateGain {
                ku: b.ku,
                tu: b.tu,
                tu_slowest: b.tu_integral(),
                bias_throttle: b.bias_throttle,
            });
        }
        let a = s[j - 1];
        let f = (speed_kph - a.speed_kph) / (b.speed_kph - a.speed_kph);
        let lerp = |x: f64, y: f64| x + f * (y - x);
        Some(UltimateGain {
            ku: lerp(a.ku, b.ku),
            tu: lerp(a.tu, b.tu),
            tu_slowest: lerp(a.tu_integral(), b.tu_integral()),
            bias_throttle: lerp(a.bias_throttle, b.bias_throttle),
        })
    }

    /// The speed-loop PID gains for a measured or interpolated `ug`, by this file's rule.
    pub fn speed_gains(&self, ug: UltimateGain) -> PidGains {
        self.rule.gains_with_periods(ug.ku, ug.tu_slowest, ug.tu)
    }

    /// The follower's parameters at `target_mps` with speed-loop gains `speed_gains`.
    pub fn follower_params(&self, target_mps: f64, speed_gains: PidGains) -> FollowerParams {
        let l = self.lateral;
        let p = self.planning;
        FollowerParams {
            target_speed_mps: target_mps,
            lateral_accel_max_mps2: p.lateral_accel_max_g * G,
            accel_max_mps2: p.accel_max_mps2,
            decel_max_mps2: p.decel_max_mps2,
            jerk_max_mps3: p.jerk_max_mps3,
            feedforward_time_s: l.feedforward_time_s,
            cross_track_gain: l.cross_track_gain,
            softening_speed_mps: l.softening_speed_mps,
            heading_time_constant_s: l.heading_time_constant_s,
            yaw_gains: PidGains {
                kp: l.yaw_kp,
                ki: l.yaw_ki,
                kd: l.yaw_kd,
            },
            yaw_per_yoke_initial: l.yaw_per_yoke_initial,
            speed_gains,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_embedded_file_is_valid_and_covers_15_to_50_kph() {
        let d = DriverFile::parse(PID_FOLLOWER_NAME, PID_FOLLOWER_TOML).unwrap();
        assert!(d.ultimate_gain_at(15.0).is_some());
        assert!(d.ultimate_gain_at(50.0).is_some());
        assert!(d.ultimate_gain_at(14.0).is_none());
        assert!(d.ultimate_gain_at(f64::NAN).is_none());
    }

    #[test]
    fn interpolation_hits_the_entries_and_lies_between_them() {
        let d = DriverFile::embedded();
        let (a, b) = (d.schedule[0], d.schedule[1]);
        let ga = d.ultimate_gain_at(a.speed_kph).unwrap();
        assert_eq!(
            (ga.ku, ga.tu, ga.bias_throttle),
            (a.ku, a.tu, a.bias_throttle)
        );
        let mid = d
            .ultimate_gain_at(0.5 * (a.speed_kph + b.speed_kph))
            .unwrap();
        assert!((mid.ku - 0.5 * (a.ku + b.ku)).abs() < 1e-12);
        assert!((mid.tu - 0.5 * (a.tu + b.tu)).abs() < 1e-12);
    }

    #[test]
    fn the_integral_time_comes_from_the_slowest_period_and_old_files_fall_back_to_tu() {
        let d = DriverFile::embedded();
        // a target where the relay tests on different grades found different periods
        let p = *d
            .schedule
            .iter()
            .find(|p| p.tu_slowest.expect("tune writes tu_slowest") > p.tu)
            .expect("some target's relay tests disagree on the period");
        let ug = d.ultimate_gain_at(p.speed_kph).unwrap();
        let g = d.speed_gains(ug);
        let one = d.rule.gains(p.ku, p.tu);
        assert_eq!((g.kp, g.kd), (one.kp, one.kd));
        assert!(g.ki < one.ki, "longer integral time, smaller Ki");
        // a file without tu_slowest (written before it existed) uses tu for both
        let old: String = PID_FOLLOWER_TOML
            .lines()
            .filter(|l| !l.starts_with("tu_slowest"))
            .collect::<Vec<_>>()
            .join("\n");
        let o = DriverFile::parse("old.toml", &old).unwrap();
        let g = o.speed_gains(o.ultimate_gain_at(p.speed_kph).unwrap());
        assert_eq!((g.kp, g.ki, g.kd), (one.kp, one.ki, one.kd));
    }

    fn with(from: &str, to: &str) -> String {
        assert!(PID_FOLLOWER_TOML.contains(from), "{from}");
        PID_FOLLOWER_TOML.replacen(from, to, 1)
    }

    /// The embedded file with the first schedule point's `tu_slowest` set to `value`.
    fn first_tu_slowest_set_to(value: &str) -> String {
        let mut done = false;
        PID_FOLLOWER_TOML
            .lines()
            .map(|l| {
                if !done && l.starts_with("tu_slowest = ") {
                    done = true;
                    format!("tu_slowest = {value}")
                } else {
                    l.to_string()
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    }

    #[test]
    fn bad_driver_files_name_the_file_and_key() {
        let cases = [
            (with("rule = \"", "rule = \"ziegler"), "speed_loop.rule"),
            (
                with("heading_time_constant_s = ", "heading_time_constant_s = -"),
                "lateral.heading_time_constant_s",
            ),
            (
                with("bias_throttle = ", "bias_throttle = 1"),
                "speed_loop.schedule[0].bias_throttle",
            ),
            (
                with("lateral_accel_max_g = ", "lateral_accel_max_g = 3"),
                "speed_planning.lateral_accel_max_g",
            ),
            // the slowest period cannot be shorter than the least-Ku test's own
            (
                first_tu_slowest_set_to("0.01"),
                "speed_loop.schedule[0].tu_slowest",
            ),
        ];
        for (text, key) in cases {
            let e = DriverFile::parse("d.toml", &text).unwrap_err().to_string();
            assert!(e.starts_with("d.toml") && e.contains(key), "{key}: {e}");
        }
        // a typo in a key and a missing table are parse errors with the file and line
        let e = DriverFile::parse("d.toml", &with("yaw_kp", "yaw_kpp"))
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("d.toml") && e.contains("yaw_kpp"), "{e}");
        let e = DriverFile::parse("d.toml", "[lateral]\n")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("d.toml"), "{e}");
        // speeds out of order
        let mut d = DriverFile::embedded().clone();
        d.schedule.swap(0, 1);
        let text = super::super::tune_file::write_driver_file(
            PID_FOLLOWER_TOML,
            &d.schedule,
            d.rule,
            "test",
        );
        let e = DriverFile::parse("d.toml", &text).unwrap_err().to_string();
        assert!(e.contains("speed_loop.schedule.speed_kph"), "{e}");
        let e = DriverFile::load("/nonexistent/driver.toml")
            .unwrap_err()
            .to_string();
        assert!(e.contains("/nonexistent/driver.toml"), "{e}");
    }
}
