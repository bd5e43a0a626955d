//! The viewer layout sent with every recording (so it is inside the `.rrd`).
//!
//! Left column: the 2-D top-view map (course, driven path, trail, vehicle, look-ahead), the
//! 3-D view (course with elevation, hull box) and the event log. Right: one tab per subsystem
//! (first entity segment, in signal-set order); inside a tab, signals that share a unit share
//! one plot (left and right track speeds together), each plot on its own value axis.

use ::rerun::blueprint::components::{PanelState, PlayState};
use ::rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial2DView,
    Spatial3DView, Tabs, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

use super::entities::{DISTANCE_CM, EVENTS, MAP, SIM_TIME, WORLD};
use super::OpenOn;
use crate::record::{Signal, SignalSet};

/// Plots per tab up to which a tab stacks its plots in one column; more go in a 2-column grid.
const MAX_PLOTS_IN_ONE_COLUMN: usize = 3;
/// Column shares of the left (map, 3-D, log) and right (plots) halves of the window.
const COLUMN_SHARES: [f32; 2] = [2.0, 3.0];
/// Row shares of map, 3-D view and event log in the left column.
const LEFT_ROW_SHARES: [f32; 3] = [3.0, 2.0, 1.0];

/// One time-series plot: the signals of one subsystem that share a unit.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Plot {
    /// Subsystem (first entity segment).
    pub group: &'static str,
    /// The signals in the plot, in signal-set order.
    pub signals: Vec<Signal>,
}

impl Plot {
    /// Title: the labels and the shared unit, e.g. `"left track speed, right track speed [m/s]"`.
    pub fn title(&self) -> String {
        let labels: Vec<&str> = self.signals.iter().map(|s| s.label).collect();
        format!("{} [{}]", labels.join(", "), self.signals[0].unit)
    }
}

/// Signals drawn in a plot of their own even where another signal of their subsystem shares the
/// unit: the cross-track error (tenths of a metre) beside the look-ahead point's coordinates
/// (hundreds of metres) would be a flat line on the shared axis.
pub(crate) const OWN_PLOT: &[&str] = &["driver/cross_track"];

fn own_plot(s: &Signal) -> bool {
    OWN_PLOT.contains(&s.entity)
}

/// Groups the set into plots: one per (subsystem, unit), in order of first appearance; each
/// signal in [`OWN_PLOT`] alone.
pub(crate) fn plots(set: &SignalSet) -> Vec<Plot> {
    let mut plots: Vec<Plot> = Vec::new();
    for s in set.signals() {
        let shared = if own_plot(s) {
            None
        } else {
            plots.iter_mut().find(|p| {
                p.group == s.group() && p.signals[0].unit == s.unit && !own_plot(&p.signals[0])
            })
        };
        match shared {
            Some(p) => p.signals.push(*s),
            None => plots.push(Plot {
                group: s.group(),
                signals: vec![*s],
            }),
        }
    }
    plots
}

fn plot_view(plot: &Plot) -> ContainerLike {
    let contents: Vec<String> = plot
        .signals
        .iter()
        // `/**` also takes a profile logged under the signal (`vehicle/speed/quasi`).
        .map(|s| format!("+ /{}/**", s.entity))
        .collect();
    TimeSeriesView::new(plot.title())
        .with_origin("/")
        .with_contents(contents)
        .into()
}

fn group_tab(group: &str, plots: &[&Plot]) -> ContainerLike {
    let views = plots.iter().map(|p| plot_view(p));
    if plots.len() <= MAX_PLOTS_IN_ONE_COLUMN {
        Vertical::new(views).with_name(group).into()
    } else {
        Grid::new(views)
            .with_name(group)
            .with_grid_columns(2)
            .into()
    }
}

/// The layout for a run with this signal set, opening on the `open_on` timeline. A file opens
/// paused (a finished run is for reading; a playing cursor would drag the plots along); a live
/// stream follows the newest data.
pub(crate) fn blueprint(set: &SignalSet, open_on: OpenOn, live: bool) -> Blueprint {
    let all = plots(set);
    let tabs = set.groups().into_iter().map(|g| {
        let in_group: Vec<&Plot> = all.iter().filter(|p| p.group == g).collect();
        group_tab(g, &in_group)
    });
    let map = Spatial2DView::new("Map (top view)")
        .with_origin("/")
        .with_contents([format!("+ /{MAP}/**")]);
    let world = Spatial3DView::new("3-D")
        .with_origin(format!("/{WORLD}"))
        .with_contents([format!("+ /{WORLD}/**")]);
    let log = TextLogView::new("Events").with_origin(format!("/{EVENTS}"));
    let left = Vertical::new([map.into(), world.into(), log.into()])
        .with_row_shares(LEFT_ROW_SHARES.to_vec());
    let root = Horizontal::new([left.into(), Tabs::new(tabs).into()])
        .with_column_shares(COLUMN_SHARES.to_vec());
    Blueprint::new(root)
        .with_auto_views(false)
        .with_auto_layout(false)
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed))
        .with_time_panel(
            TimePanel::new()
                .with_timeline(match open_on {
                    OpenOn::SimTime => SIM_TIME,
                    OpenOn::Distance => DISTANCE_CM,
                })
                .with_play_state(if live {
                    PlayState::Following
                } else {
                    PlayState::Paused
                })
                .with_state(PanelState::Collapsed),
        )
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
        let shape: Vec<(&str, usize)> = p.iter().map(|p| (p.group, p.signals.len())).collect();
        // vehicle speed stays apart from the track speeds despite the shared unit.
        assert_eq!(shape, vec![("vehicle", 1), ("tracks", 2), ("tracks", 2)]);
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
    }
}
