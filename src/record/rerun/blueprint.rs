//! The viewer layout sent with every recording (so it is inside the `.rrd`).
//!
//! Left column: the 2-D top-view map (course, driven path, trail, vehicle, look-ahead), the
//! 3-D view (course with elevation, hull box) and the event log. Right: one tab per subsystem
//! (first path segment, in signal-set order); inside a tab one view per plot (`plots.rs`:
//! signals that share a unit, such as left and right track speeds), each on its own value axis.
//! A plot's series are a component of the one `signals` entity, so each view maps its
//! visualizer onto that component; without this blueprint the viewer would not know to plot
//! them (reset the layout and re-open the file to get it back).

use ::rerun::blueprint::components::{PanelState, PlayState};
use ::rerun::blueprint::{
    Blueprint, BlueprintPanel, ContainerLike, Grid, Horizontal, SelectionPanel, Spatial2DView,
    Spatial3DView, Tabs, TextLogView, TimePanel, TimeSeriesView, Vertical, VisualizableArchetype,
    VisualizerComponentMapping,
};

use super::entities::{DISTANCE_CM, EVENTS, MAP, SIGNALS, SIM_TIME, WORLD};
use super::geometry::series_style;
use super::plots::Plot;
use super::OpenOn;
use crate::record::SignalSet;

/// Plots per tab up to which a tab stacks its plots in one column; more go in a 2-column grid.
const MAX_PLOTS_IN_ONE_COLUMN: usize = 3;
/// Column shares of the left (map, 3-D, log) and right (plots) halves of the window.
const COLUMN_SHARES: [f32; 2] = [2.0, 3.0];
/// Row shares of map, 3-D view and event log in the left column.
const LEFT_ROW_SHARES: [f32; 3] = [3.0, 2.0, 1.0];

/// The `SeriesLines` visualizer's scalar input, which a plot view maps onto the plot's
/// component of [`SIGNALS`].
const SCALARS_INPUT: &str = "Scalars:scalars";

/// A plot's view: the plot's component of [`SIGNALS`] (its visualizer reads that component and
/// carries the series names and colours) and any profile logged under one of its signals
/// (`vehicle/speed/quasi`, a `Scalars` entity drawn with its own style).
fn plot_view(plot: &Plot) -> ContainerLike {
    let mut contents = vec![format!("+ /{SIGNALS}")];
    contents.extend(plot.signals.iter().map(|s| format!("+ /{}/**", s.entity)));
    let visualizer = series_style(plot).visualizer().with_mappings([
        VisualizerComponentMapping::new_source_component(SCALARS_INPUT, plot.component.as_str())
            .into(),
    ]);
    TimeSeriesView::new(plot.title())
        .with_origin("/")
        .with_contents(contents)
        .with_override(SIGNALS, visualizer)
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

/// The layout for a run with this signal set and its `plots` (`plots::plots`), opening on the
/// `open_on` timeline. A file opens paused (a finished run is for reading; a playing cursor
/// would drag the plots along); a live stream follows the newest data.
pub(crate) fn blueprint(set: &SignalSet, plots: &[Plot], open_on: OpenOn, live: bool) -> Blueprint {
    let tabs = set.groups().into_iter().map(|g| {
        let in_group: Vec<&Plot> = plots.iter().filter(|p| p.group == g).collect();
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
