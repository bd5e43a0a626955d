//! Which signals share one plot, and the Rerun component each plot's series are written to.
//!
//! Signals the signal table puts in one plot share it (left and right track speeds together);
//! where the table names no plot, signals of one subsystem that share a unit do. Each plot is
//! one component of the [`SIGNALS`](super::entities::SIGNALS) entity: a multi-instance
//! `Float64` list with one instance per signal, named by a `SeriesLines` legend entry each. All plots in one entity means each sample row carries its two time indexes and
//! its row id once, not once per plot or per signal. Those were most of a recording's bytes
//! (value 8 bytes; row id 16, two times 16, list offset 4 for each entity of a row), so most of
//! the writer's encoding and compression work: with one entity per plot (28 for a lap) a lap
//! recorded at 50 Hz was 17.4 MB.
//!
//! A plot is named by what it holds: the signal table names each plot of several signals
//! ([`Signal::in_plot`]: `tracks/torque` for the sprocket and brake torques of both tracks,
//! `transmission/state` for range, strokes, ratios and stroke limit). A plot of one signal is
//! named by the signal's own path (`vehicle/speed`, `fuel/rate`), and a profile keyed by that
//! path is the entity `vehicle/speed/quasi`, which the plot's view also shows. The legend names
//! each series by its signal's label and unit (`geometry::series_style`).

use crate::record::{Signal, SignalSet};

/// Signals drawn in a plot of their own even where another signal of their subsystem shares the
/// unit: the cross-track error (tenths of a metre) beside the look-ahead point's coordinates
/// (hundreds of metres) would be a flat line on the shared axis.
pub(crate) const OWN_PLOT: &[&str] = &["driver/cross_track"];

/// Longest plot name made by joining the signals' path tails (`driver/throttle_brake_steer`);
/// a longer join names the plot after its first signal (`transmission/range_and_6_more`), as a
/// name of 80 characters would be unreadable in the viewer's legend and component list.
const MAX_JOINED_NAME_CHARS: usize = 40;

/// One time-series plot: the signals of one subsystem that share a unit.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Plot {
    /// Subsystem (first entity segment).
    pub group: &'static str,
    /// The signals in the plot, in signal-set order.
    pub signals: Vec<Signal>,
    /// Row index (in the signal set) of each signal of `signals`.
    pub rows: Vec<usize>,
    /// The component of the `signals` entity the plot's series are written to (and its name in
    /// the viewer): the plot name of its signals ([`Signal::in_plot`]), else the signal's own
    /// path for a plot of one, else a path derived from the signals' paths (see [`plots`]).
    pub component: String,
}

impl Plot {
    /// Title: the labels and the shared unit, e.g. `"left track speed, right track speed [m/s]"`.
    pub fn title(&self) -> String {
        let labels: Vec<&str> = self.signals.iter().map(|s| s.label).collect();
        format!("{} [{}]", labels.join(", "), self.signals[0].unit)
    }
}

fn own_plot(s: &Signal) -> bool {
    OWN_PLOT.contains(&s.entity)
}

/// Groups the set into plots, in order of first appearance: one per plot name
/// ([`Signal::in_plot`]), which is also the plot's component name; then, of the signals without
/// one, one plot per (subsystem, unit), each signal in [`OWN_PLOT`] alone.
///
/// A plot of one unnamed signal is named by the signal's path. The component name of a plot of
/// several unnamed signals is the signals' common leading path segments followed by one name,
/// the first of these that is unused:
/// 1. the common word prefix or suffix of the remaining paths (`tracks/left/speed` and
///    `tracks/right/speed` give `tracks/speed`; `engine/torque_gross` and `engine/torque_net`
///    give `engine/torque`);
/// 2. the remaining paths joined with `_` (`driver/throttle_brake_steer`), when at most
///    [`MAX_JOINED_NAME_CHARS`] long, else the first one and a count
///    (`transmission/range_and_6_more`);
/// 3. that name with `_plot` appended, as often as needed.
///
/// "Unused" means neither equal to, nor a path prefix of, nor nested under any signal's path,
/// plot name or an earlier plot's derived name, so a name means one thing: a plot's, a
/// signal's, or (under a signal) a profile's. The recorded signal sets name every plot of
/// several signals, so these derived names are a fallback for tables that do not.
pub(crate) fn plots(set: &SignalSet) -> Vec<Plot> {
    let mut plots: Vec<Plot> = Vec::new();
    for (row, s) in set.signals().iter().enumerate() {
        let shared = plots.iter_mut().find(|p| {
            let first = &p.signals[0];
            match s.plot {
                Some(name) => first.plot == Some(name),
                None => {
                    first.plot.is_none()
                        && !own_plot(s)
                        && !own_plot(first)
                        && p.group == s.group()
                        && first.unit == s.unit
                }
            }
        });
        match shared {
            Some(p) => {
                p.signals.push(*s);
                p.rows.push(row);
            }
            None => plots.push(Plot {
                group: s.group(),
                signals: vec![*s],
                rows: vec![row],
                component: s.plot.unwrap_or_default().to_owned(),
            }),
        }
    }
    let mut taken: Vec<String> = set.signals().iter().map(|s| s.entity.to_owned()).collect();
    taken.extend(
        set.signals()
            .iter()
            .filter_map(|s| s.plot)
            .map(str::to_owned),
    );
    for p in plots.iter_mut().filter(|p| p.signals[0].plot.is_none()) {
        p.component = if p.signals.len() == 1 {
            p.signals[0].entity.to_owned()
        } else {
            let name = plot_name(&p.signals, &taken);
            taken.push(name.clone());
            name
        };
    }
    plots
}

/// True when `a` equals `b` or one is nested under the other.
fn overlaps(a: &str, b: &str) -> bool {
    let nested = |a: &str, b: &str| b.starts_with(a) && b.as_bytes().get(a.len()) == Some(&b'/');
    a == b || nested(a, b) || nested(b, a)
}

/// The component name of a plot of several signals; see [`plots`].
fn plot_name(signals: &[Signal], taken: &[String]) -> String {
    let paths: Vec<Vec<&str>> = signals
        .iter()
        .map(|s| s.entity.split('/').collect())
        .collect();
    let shortest = paths.iter().map(Vec::len).min().unwrap_or(0);
    // Keep at least one segment of each path as its tail.
    let mut common = 0;
    while common + 1 < shortest && paths.iter().all(|p| p[common] == paths[0][common]) {
        common += 1;
    }
    let prefix = paths[0][..common].join("/");
    let tails: Vec<String> = paths.iter().map(|p| p[common..].join("_")).collect();
    let words: Vec<Vec<&str>> = tails.iter().map(|t| t.split('_').collect()).collect();
    let common_words = |from_end: bool| -> String {
        fn at<'a>(w: &[&'a str], i: usize, from_end: bool) -> Option<&'a str> {
            if from_end {
                w.len().checked_sub(i + 1).map(|j| w[j])
            } else {
                w.get(i).copied()
            }
        }
        let mut out: Vec<&str> = Vec::new();
        for i in 0.. {
            match at(&words[0], i, from_end) {
                Some(word) if words.iter().all(|w| at(w, i, from_end) == Some(word)) => {
                    out.push(word)
                }
                _ => break,
            }
        }
        if from_end {
            out.reverse();
        }
        out.join("_")
    };
    let joined = tails.join("_");
    let joined = if joined.len() <= MAX_JOINED_NAME_CHARS {
        joined
    } else {
        format!("{}_and_{}_more", tails[0], tails.len() - 1)
    };
    let with_prefix = |name: &str| {
        if prefix.is_empty() {
            name.to_owned()
        } else {
            format!("{prefix}/{name}")
        }
    };
    let free = |path: &str| !taken.iter().any(|t| overlaps(t, path));
    let (start, end) = (common_words(false), common_words(true));
    let affix = if start.len() >= end.len() { start } else { end };
    if !affix.is_empty() {
        let candidate = with_prefix(&affix);
        if free(&candidate) {
            return candidate;
        }
    }
    let mut candidate = with_prefix(&joined);
    while !free(&candidate) {
        candidate.push_str("_plot");
    }
    candidate
}

#[cfg(test)]
mod tests {
    use super::*;

    const SET: &[Signal] = &[
        Signal::new("vehicle/speed", "speed", "m/s"),
        Signal::new("tracks/left/speed", "left track speed", "m/s"),
        Signal::new("tracks/left/force", "left track force", "N"),
        Signal::new("tracks/right/speed", "right track speed", "m/s"),
        Signal::new("tracks/right/force", "right track force", "N"),
    ];

    #[test]
    fn plots_group_by_subsystem_and_unit() {
        let p = plots(&SignalSet::new(SET));
        let shape: Vec<(&str, &[usize], &str)> = p
            .iter()
            .map(|p| (p.group, p.rows.as_slice(), p.component.as_str()))
            .collect();
        // vehicle speed stays apart from the track speeds despite the shared unit, and keeps
        // its own name (its profiles are entities under that path).
        assert_eq!(
            shape,
            vec![
                ("vehicle", &[0][..], "vehicle/speed"),
                ("tracks", &[1, 3][..], "tracks/speed"),
                ("tracks", &[2, 4][..], "tracks/force"),
            ]
        );
        assert_eq!(p[1].title(), "left track speed, right track speed [m/s]");
    }

    #[test]
    fn cross_track_error_has_its_own_plot() {
        const DRIVER: &[Signal] = &[
            Signal::new("driver/cross_track", "cross-track error", "m"),
            Signal::new("driver/lookahead_x", "look-ahead east", "m"),
            Signal::new("driver/lookahead_y", "look-ahead north", "m"),
        ];
        let p = plots(&SignalSet::new(DRIVER));
        let titles: Vec<String> = p.iter().map(|p| p.title()).collect();
        assert_eq!(
            titles,
            [
                "cross-track error [m]",
                "look-ahead east, look-ahead north [m]"
            ]
        );
        assert_eq!(p[1].component, "driver/lookahead");
    }

    #[test]
    fn plot_names_avoid_signal_paths_and_stay_short() {
        const S: &[Signal] = &[
            // A shared suffix that is itself a signal of another unit: not reused.
            Signal::new("vehicle/accel", "acceleration", "m/s²"),
            Signal::new("vehicle/yaw_accel", "yaw acceleration", "rad/s²"),
            Signal::new("vehicle/engine_accel", "engine acceleration", "rad/s²"),
            // Nothing in common: joined.
            Signal::new("driver/throttle", "throttle", "1"),
            Signal::new("driver/brake", "brake", "1"),
            // Too long to join: first one and a count.
            Signal::new("transmission/range", "range", "1"),
            Signal::new("transmission/stroke_left", "stroke left", "1"),
            Signal::new("transmission/ratio_left", "ratio left", "1"),
            Signal::new("transmission/stroke_limit", "stroke limit", "1"),
            Signal::new("transmission/ratio_right", "ratio right", "1"),
        ];
        let set = SignalSet::new(S);
        let p = plots(&set);
        let names: Vec<&str> = p.iter().map(|p| p.component.as_str()).collect();
        assert_eq!(
            names,
            [
                "vehicle/accel",
                "vehicle/yaw_accel_engine_accel",
                "driver/throttle_brake",
                "transmission/range_and_4_more",
            ]
        );
        for (i, a) in names.iter().enumerate() {
            for b in &names[i + 1..] {
                assert!(!overlaps(a, b), "{a} vs {b}");
            }
            if p[i].signals.len() > 1 {
                assert!(set.signals().iter().all(|s| !overlaps(a, s.entity)), "{a}");
            }
        }
    }
}

#[cfg(test)]
mod named_tests {
    use super::*;

    #[test]
    fn named_plots_take_their_signals_whatever_the_order() {
        const S: &[Signal] = &[
            Signal::new("tracks/left/torque", "left torque", "kN·m").in_plot("tracks/torque"),
            Signal::new("tracks/moment", "moment", "kN·m"),
            Signal::new("tracks/left/brake", "left brake", "kN·m").in_plot("tracks/torque"),
            Signal::new("tracks/right/brake", "right brake", "kN·m").in_plot("tracks/torque"),
            Signal::new("tracks/yaw", "yaw moment", "kN·m"),
        ];
        let p = plots(&SignalSet::new(S));
        let shape: Vec<(&[usize], &str)> = p
            .iter()
            .map(|p| (p.rows.as_slice(), p.component.as_str()))
            .collect();
        // The unnamed torques of the same unit share a plot of their own, with a derived name.
        assert_eq!(
            shape,
            vec![
                (&[0, 2, 3][..], "tracks/torque"),
                (&[1, 4][..], "tracks/moment_yaw"),
            ]
        );
    }
}

#[cfg(test)]
mod plant_tests {
    use super::*;
    use crate::record::synthetic::CircleRun;
    use crate::sim::signals::plant_signal_set;

    /// The plant's plots, named by what they hold; a plot of one signal by the signal's path.
    #[test]
    fn plant_plots_are_named_by_what_they_hold() {
        let set = plant_signal_set();
        set.validate().unwrap();
        let p = plots(&set);
        let several: Vec<(&str, usize)> = p
            .iter()
            .filter(|p| p.signals.len() > 1)
            .map(|p| (p.component.as_str(), p.signals.len()))
            .collect();
        assert_eq!(
            several,
            [
                ("driver/controls", 3),
                ("driver/lookahead", 2),
                ("engine/speeds", 2),
                ("engine/torque", 4),
                ("transmission/state", 6),
                ("transmission/pressure", 2),
                ("tracks/speed", 2),
                ("tracks/torque", 4),
                ("tracks/force", 2),
                ("resistance/forces", 4),
                ("steering/turn_geometry", 2),
                ("vehicle/angular_accel", 2),
                ("vehicle/position", 2),
            ]
        );
        for plot in &p {
            if plot.signals.len() == 1 {
                assert_eq!(plot.component, plot.signals[0].entity);
            } else {
                assert!(
                    plot.signals
                        .iter()
                        .all(|s| s.plot == Some(plot.component.as_str())),
                    "{} is named in the signal table",
                    plot.component
                );
            }
        }
        assert_eq!(
            p.len(),
            28,
            "the same 28 plots as before the plots were named"
        );
    }

    /// The recorded signal sets: every signal in exactly one plot, and every plot name a
    /// distinct path that no other plot name or foreign signal nests with.
    #[test]
    fn every_signal_lands_in_one_plot_with_a_distinct_name() {
        for set in [plant_signal_set(), CircleRun::signals()] {
            let p = plots(&set);
            let mut rows: Vec<usize> = p.iter().flat_map(|p| p.rows.clone()).collect();
            rows.sort_unstable();
            assert_eq!(rows, (0..set.len()).collect::<Vec<_>>());
            for (i, a) in p.iter().enumerate() {
                for b in &p[i + 1..] {
                    assert!(
                        !overlaps(&a.component, &b.component),
                        "{} vs {}",
                        a.component,
                        b.component
                    );
                }
                for s in set.signals() {
                    if !a.signals.contains(s) {
                        assert!(
                            !overlaps(&a.component, s.entity),
                            "{} vs {}",
                            a.component,
                            s.entity
                        );
                    }
                }
            }
        }
    }
}
