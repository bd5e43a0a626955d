//! Entity paths and timeline names of a tracksim recording.
//!
//! Every time-series signal is written to one entity, [`SIGNALS`], one component per plot
//! (`plots.rs`), so each sample row carries its row id and two time indexes once, not once per
//! plot. Profiles (`vehicle/speed/quasi`) are entities of their own, under the overlaid signal's
//! name. Geometry lives under two roots of its own, because the 2-D map and the 3-D scene are
//! different spaces: `world/` is east-north-up in metres with elevation (times the
//! exaggeration), `map/` is the flat top view.

/// Timeline of simulated time (a duration timeline, seconds).
pub const SIM_TIME: &str = "sim_time";
/// Timeline of course distance. Rerun timelines are integers, so distance is kept in whole
/// centimetres (a sequence timeline): 1 cm resolution separates 50 Hz samples down to 0.5 m/s.
/// The dynamic run and the quasi-dynamic per-metre profile overlay on it.
pub const DISTANCE_CM: &str = "distance_cm";

/// The entity that holds every plot's series: one component per plot, named by the plot
/// (`tracks/speed`), each a multi-instance `Float64` list with one instance per signal. The
/// blueprint maps each plot view's `SeriesLines` visualizer onto its component (Rerun's
/// "plot any scalar" component mapping, 0.30 and later).
pub const SIGNALS: &str = "signals";

/// Root of the 3-D scene (carries the Z-up view coordinates).
pub const WORLD: &str = "world";
/// Course centreline with elevation (static `LineStrips3D`).
pub const WORLD_COURSE: &str = "world/course";
/// Hull pose (`Transform3D` columns: translation and rotation about z).
pub const WORLD_VEHICLE: &str = "world/vehicle";
/// Hull box, static, below the pose.
pub const WORLD_HULL: &str = "world/vehicle/hull";
/// A marker of fixed screen size at the vehicle in 3-D.
pub const WORLD_MARKER: &str = "world/vehicle/marker";
/// Recent trail (`LineStrips3D`, a few hertz).
pub const WORLD_TRAIL: &str = "world/trail";
/// Look-ahead point (`Points3D`).
pub const WORLD_LOOKAHEAD: &str = "world/lookahead";

/// Root of the 2-D top view. Carries a static y-flip so north is up on screen (2-D views draw
/// y downwards).
pub const MAP: &str = "map";
/// Course centreline seen from above (static `LineStrips2D`).
pub const MAP_COURSE: &str = "map/course";
/// The whole driven path, written once at the end (static `LineStrips2D`).
pub const MAP_PATH: &str = "map/path";
/// Hull pose on the map (`Transform3D` columns, z = 0).
pub const MAP_VEHICLE: &str = "map/vehicle";
/// Hull footprint rectangle, static, below the map pose.
pub const MAP_FOOTPRINT: &str = "map/vehicle/footprint";
/// A marker of fixed screen size at the vehicle, visible at any zoom.
pub const MAP_MARKER: &str = "map/vehicle/marker";
/// Recent trail on the map.
pub const MAP_TRAIL: &str = "map/trail";
/// Look-ahead point on the map.
pub const MAP_LOOKAHEAD: &str = "map/lookahead";

/// Text log of events.
pub const EVENTS: &str = "events";
