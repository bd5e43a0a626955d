//! The heads-up panel of `tracksim drive`: what a person at the controls needs at a glance.
//!
//! Pure text, so it is tested without a terminal; [`super::terminal`] draws it.

use drivers::interactive::KEY_HELP;
use drivers::Controls;

/// What the panel shows.
#[derive(Debug, Clone, Default)]
pub struct HudState {
    /// Course name.
    pub course: String,
    /// Attempt number (1 + resets).
    pub attempt: usize,
    /// Simulated time, s.
    pub time_s: f64,
    /// Forward speed, km/h.
    pub speed_kph: f64,
    /// Target speed, km/h, if the driver has one.
    pub target_kph: Option<f64>,
    /// Engine speed, rpm.
    pub engine_rpm: f64,
    /// Transmission range name.
    pub range: String,
    /// Fuel since the start, L.
    pub fuel_l: f64,
    /// Signed cross-track error, m (positive: left of the centreline).
    pub cross_track_m: f64,
    /// Progress along the course, m.
    pub progress_m: f64,
    /// Distance to cover, m.
    pub lap_m: f64,
    /// The controls given to the plant.
    pub controls: Controls,
    /// Where the controls are heading.
    pub target: Controls,
    /// Lateness of the last driver update against the wall clock, ms.
    pub late_ms: f64,
    /// Paused.
    pub paused: bool,
    /// A message for the person (a stall, say).
    pub message: Option<String>,
}

/// Width of the pedal and yoke bars, characters.
const BAR: usize = 20;

/// A bar of `v` in [0, 1] (pedals) drawn with `#`.
fn pedal_bar(v: f64) -> String {
    let n = ((v.clamp(0.0, 1.0) * BAR as f64).round()) as usize;
    format!("[{}{}]", "#".repeat(n), ".".repeat(BAR - n))
}

/// A yoke bar: centre mark, `<` to the left, `>` to the right.
fn yoke_bar(v: f64) -> String {
    let half = BAR / 2;
    let n = ((v.clamp(-1.0, 1.0).abs() * half as f64).round()) as usize;
    let (l, r) = if v > 0.0 {
        (
            format!("{}{}", ".".repeat(half - n), "<".repeat(n)),
            ".".repeat(half),
        )
    } else {
        (
            ".".repeat(half),
            format!("{}{}", ">".repeat(n), ".".repeat(half - n)),
        )
    };
    format!("[{l}|{r}]")
}

/// The panel's lines.
pub fn hud_lines(s: &HudState) -> Vec<String> {
    let target = s
        .target_kph
        .map_or_else(|| "-".to_string(), |t| format!("{t:.1}"));
    let pct = if s.lap_m > 0.0 {
        100.0 * s.progress_m / s.lap_m
    } else {
        0.0
    };
    let state = if s.paused { "PAUSED" } else { "driving" };
    let mut lines = vec![
        format!(
            "tracksim drive  {}  attempt {}  t {:8.2} s  {state}",
            s.course, s.attempt, s.time_s
        ),
        format!(
            "speed {:6.1} km/h  target {target:>6} km/h  engine {:5.0} rpm  range {}",
            s.speed_kph, s.engine_rpm, s.range
        ),
        format!(
            "fuel {:7.3} L  cross-track {:+7.2} m  lap {:7.0} / {:.0} m ({:5.1} %)",
            s.fuel_l, s.cross_track_m, s.progress_m, s.lap_m, pct
        ),
        format!(
            "throttle {} {:4.2} (to {:4.2})",
            pedal_bar(s.controls.throttle),
            s.controls.throttle,
            s.target.throttle
        ),
        format!(
            "brake    {} {:4.2} (to {:4.2})",
            pedal_bar(s.controls.brake),
            s.controls.brake,
            s.target.brake
        ),
        format!(
            "yoke     {} {:+5.2} (to {:+5.2})",
            yoke_bar(s.controls.steer),
            s.controls.steer,
            s.target.steer
        ),
        format!("pacing {:+6.2} ms against the wall clock", s.late_ms),
        String::new(),
    ];
    if let Some(m) = &s.message {
        lines.push(m.clone());
        lines.push(String::new());
    }
    lines.extend(KEY_HELP.iter().map(|(k, what)| format!("  {k:<20} {what}")));
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_panel_shows_what_a_driver_needs() {
        let s = HudState {
            course: "munson".into(),
            attempt: 2,
            time_s: 12.5,
            speed_kph: 23.4,
            engine_rpm: 2150.0,
            range: "2".into(),
            fuel_l: 0.123,
            cross_track_m: -1.5,
            progress_m: 250.0,
            lap_m: 1000.0,
            controls: Controls {
                throttle: 0.5,
                brake: 0.0,
                steer: 0.25,
            },
            paused: true,
            ..HudState::default()
        };
        let text = hud_lines(&s).join("\n");
        for needle in [
            "speed   23.4 km/h",
            "target      - km/h",
            "engine  2150 rpm",
            "range 2",
            "fuel   0.123 L",
            "cross-track   -1.50 m",
            "( 25.0 %)",
            "PAUSED",
            "attempt 2",
            "[##########..........] 0.50",
            "[.......<<<|..........] +0.25",
            "reset to the start",
        ] {
            assert!(text.contains(needle), "missing `{needle}` in\n{text}");
        }
        assert_eq!(yoke_bar(-1.0), "[..........|>>>>>>>>>>]");
    }
}
