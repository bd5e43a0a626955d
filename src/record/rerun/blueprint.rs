//! The viewer layout sent with every recording (so it is inside the `.rrd`).
//!
//! Left column: the 2-D top-view map (course, driven path, trail, vehicle, look-ahead), the
//! 3-D view (course with elevation, hull box) and the event log. Right: one tab per subsystem
//! (first path segment, in signal-set order); inside a tab one view per plot (`plots.rs`:
//! signals that share a unit, such as left and right track speeds), each on its own value axis.
//! A plot's series are a component of the one `signals` entity, so each view maps its
//! visualizer onto that component; without this blueprint the viewer would not know to plot
//! them (reset the layout and re-open the file to get it back).
//!
//! Every plot opens on the whole run. Left alone, Rerun 0.36's time-series view shows the whole
//! timeline only when the plotted data spans at most 60 s (or 2,000 steps of a sequence
//! timeline); beyond that it opens on the 60 s (2,000 steps) around the time cursor. Rerun's
//! `TimeAxis` view property (`view_range`) overrides that, but the Rust SDK's `TimeSeriesView`
//! has no setter for it (its `add_property` is crate-private). A blueprint is itself a store of
//! archetypes, and a view property is the archetype logged at `view/<view id>/<archetype>` in
//! it, which is what the Python SDK's `axis_x=` does. So [`Layout::send`] turns the SDK's
//! blueprint into its messages, appends one `TimeAxis` chunk per plot view (`view_range`
//! unbounded at both ends: the whole timeline of whichever recording is shown, on either
//! timeline; axis not linked to other plots) and sends them together, activation last.

use re_sdk::blueprint::components::{LinkAxis, PanelState, PlayState};
use re_sdk::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Grid, Horizontal,
    SelectionPanel, Spatial2DView, Spatial3DView, Tabs, TextLogView, TimePanel, TimeSeriesView,
    Vertical, VisualizableArchetype, VisualizerComponentMapping,
};
use re_sdk::external::re_log_types::BlueprintActivationCommand;
use re_sdk::log::{Chunk, LogMsg, RowId};
use re_sdk::{EntityPath, RecordingStream, RecordingStreamBuilder, TimePoint, Timeline};
use re_sdk_types::blueprint::archetypes::TimeAxis;
use re_sdk_types::datatypes::TimeRange;

use super::entities::{DISTANCE_CM, EVENTS, MAP, SIGNALS, SIM_TIME, WORLD};
use super::geometry::{rr_err, series_style};
use super::plots::Plot;
use super::{OpenOn, APP_ID};
use crate::record::{RecordError, SignalSet};

/// The timeline every blueprint row is logged on (the SDK's blueprint writer uses the same, at
/// step 0).
const BLUEPRINT_TIMELINE: &str = "blueprint";
/// The entity, below a view's blueprint path, of its `TimeAxis` property (the archetype's short
/// name, as the viewer looks it up).
const TIME_AXIS_PROPERTY: &str = "TimeAxis";

/// The viewer layout of a run and the blueprint paths (`view/<id>`) of its plot views.
pub(crate) struct Layout {
    blueprint: Blueprint,
    plot_views: Vec<EntityPath>,
}

/// The time axis every plot opens on: the whole timeline, this plot's own (not linked).
fn whole_run_time_axis() -> TimeAxis {
    TimeAxis::new()
        .with_link(LinkAxis::Independent)
        .with_view_range(TimeRange::EVERYTHING)
}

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
fn plot_view(plot: &Plot) -> TimeSeriesView {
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
}

/// The tab of one subsystem's plots; the blueprint path of each plot view goes to `paths`.
fn group_tab(group: &str, plots: &[&Plot], paths: &mut Vec<EntityPath>) -> ContainerLike {
    let views: Vec<ContainerLike> = plots
        .iter()
        .map(|p| {
            let view = ContainerLike::from(plot_view(p));
            if let ContainerLike::View(v) = &view {
                paths.push(v.blueprint_path());
            }
            view
        })
        .collect();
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
pub(crate) fn layout(set: &SignalSet, plots: &[Plot], open_on: OpenOn, live: bool) -> Layout {
    let mut plot_views = Vec::with_capacity(plots.len());
    let tabs: Vec<ContainerLike> = set
        .groups()
        .into_iter()
        .map(|g| {
            let in_group: Vec<&Plot> = plots.iter().filter(|p| p.group == g).collect();
            group_tab(g, &in_group, &mut plot_views)
        })
        .collect();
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
    let blueprint = Blueprint::new(root)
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
        );
    Layout {
        blueprint,
        plot_views,
    }
}

impl Layout {
    /// Sends the layout into `rec`'s stream, each plot view with its time axis
    /// ([`whole_run_time_axis`]), and makes it the active and default blueprint.
    ///
    /// The SDK builds a blueprint's messages only inside `Blueprint::send`, so they are taken
    /// from a send into an in-memory stream; the time-axis chunks join them in the same
    /// blueprint store, and the activation command goes last, so the viewer never shows the
    /// layout without them.
    pub(crate) fn send(&self, rec: &RecordingStream) -> Result<(), RecordError> {
        let (out, activation) = self.messages()?;
        rec.send_blueprint(out, activation);
        Ok(())
    }

    /// The messages of the blueprint store (the layout and the time axes) and the command that
    /// activates it, as [`Layout::send`] sends them.
    pub(crate) fn messages(
        &self,
    ) -> Result<(Vec<LogMsg>, BlueprintActivationCommand), RecordError> {
        let (capture, storage) = RecordingStreamBuilder::new(APP_ID)
            .memory()
            .map_err(rr_err)?;
        self.blueprint
            .send(&capture, BlueprintActivation::default())
            .map_err(rr_err)?;
        let msgs = storage.take();
        drop(capture);
        let activation = msgs
            .iter()
            .find_map(|m| match m {
                LogMsg::BlueprintActivationCommand(c) => Some(c.clone()),
                _ => None,
            })
            .ok_or_else(|| rr_err("the blueprint was sent without its activation"))?;
        let store = activation.blueprint_id.clone();
        let mut out: Vec<LogMsg> = msgs
            .into_iter()
            .filter(|m| {
                m.store_id() == &store && !matches!(m, LogMsg::BlueprintActivationCommand(_))
            })
            .collect();
        let at = TimePoint::default().with(Timeline::new_sequence(BLUEPRINT_TIMELINE), 0);
        let axis = whole_run_time_axis();
        for view in &self.plot_views {
            let chunk =
                Chunk::builder(view.join(&EntityPath::from_single_string(TIME_AXIS_PROPERTY)))
                    .with_archetype(RowId::new(), at.clone(), &axis)
                    .build()
                    .map_err(rr_err)?;
            out.push(LogMsg::ArrowMsg(
                store.clone(),
                chunk.to_arrow_msg().map_err(rr_err)?,
            ));
        }
        Ok((out, activation))
    }
}
