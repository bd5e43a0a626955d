//! Static parts of a recording: series styles, course geometry, hull shapes, coordinate frames;
//! and the pose conversion shared by the writer.

use re_sdk::RecordingStream;
use re_sdk_types::archetypes::{
    Boxes2D, Boxes3D, LineStrips2D, LineStrips3D, Points2D, Points3D, SeriesLines, Transform3D,
    ViewCoordinates,
};
use re_sdk_types::components::{Color, FillMode, LineStrip2D, LineStrip3D, Radius};
use re_sdk_types::datatypes::Quaternion;

use super::entities::*;
use super::plots::Plot;
use crate::record::{Footprint, RecordError, RunMeta, Signal};

/// Series colours within one plot, in order (Okabe-Ito palette: distinct for colour-blind
/// readers and on both light and dark backgrounds).
const PALETTE: [[u8; 3]; 8] = [
    [0, 114, 178],
    [230, 159, 0],
    [0, 158, 115],
    [204, 121, 167],
    [86, 180, 233],
    [213, 94, 0],
    [240, 228, 66],
    [150, 150, 150],
];
/// Colour of a quasi-dynamic (or any other) profile overlaid on a signal's plot.
const PROFILE_COLOR: [u8; 3] = [220, 50, 50];
/// Course centreline colour.
const COURSE_COLOR: [u8; 3] = [160, 160, 160];
/// Driven path, trail and vehicle colours.
const PATH_COLOR: [u8; 3] = [0, 114, 178];
const TRAIL_COLOR: [u8; 3] = [230, 159, 0];
const VEHICLE_COLOR: [u8; 3] = [213, 94, 0];
const LOOKAHEAD_COLOR: [u8; 3] = [0, 158, 115];
/// Line half-widths and marker radii in UI points (screen size, independent of zoom).
pub(super) const COURSE_RADIUS_UI: f32 = 1.5;
pub(super) const PATH_RADIUS_UI: f32 = 0.75;
pub(super) const TRAIL_RADIUS_UI: f32 = 2.0;
pub(super) const MARKER_RADIUS_UI: f32 = 6.0;
pub(super) const LOOKAHEAD_RADIUS_UI: f32 = 4.0;
/// Series line width in UI points.
const SERIES_WIDTH_UI: f32 = 1.5;

pub(super) fn rr_err(e: impl std::fmt::Display) -> RecordError {
    RecordError::Rerun(e.to_string())
}

fn color(c: [u8; 3]) -> Color {
    Color::from_rgb(c[0], c[1], c[2])
}

/// Series colour of the `i`-th signal of a plot.
fn series_color(i: usize) -> Color {
    color(PALETTE[i % PALETTE.len()])
}

/// Rotation about +z by `heading` rad as a unit quaternion `[x, y, z, w]`.
pub(super) fn heading_quaternion(heading: f64) -> Quaternion {
    let half = 0.5 * heading;
    Quaternion::from_xyzw([0.0, 0.0, half.sin() as f32, half.cos() as f32])
}

/// The names and colours of a plot's series: one `SeriesLines` entry per instance of the
/// plot's multi-instance column, in the plot's signal order. The blueprint sets it as the
/// plot view's visualizer override (`blueprint.rs`), since the column is a component of the
/// shared [`SIGNALS`] entity rather than an entity of its own.
pub(super) fn series_style(plot: &Plot) -> SeriesLines {
    SeriesLines::new()
        .with_names(plot.signals.iter().map(Signal::display_name))
        .with_colors((0..plot.signals.len()).map(series_color))
        .with_widths(vec![SERIES_WIDTH_UI; plot.signals.len()])
}

/// The style of a profile series (`signal` when it overlays one). The writer logs it on the
/// distance timeline only, at the profile's first point: a static style would make the entity
/// exist on `sim_time` too, where it has no data, and the plot would flag it.
pub(super) fn profile_style(profile: &str, series: &str, signal: Option<&Signal>) -> SeriesLines {
    let name = match signal {
        Some(s) => format!("{} ({profile}) [{}]", s.label, s.unit),
        None => format!("{series} ({profile})"),
    };
    SeriesLines::new()
        .with_names([name])
        .with_colors([color(PROFILE_COLOR)])
        .with_widths([SERIES_WIDTH_UI])
}

/// Logs the coordinate frames, the course in 3-D and on the map, and the hull shapes.
pub(super) fn log_scene(
    rec: &RecordingStream,
    meta: &RunMeta<'_>,
    exaggeration: f64,
) -> Result<(), RecordError> {
    rec.log_static(WORLD, &ViewCoordinates::RIGHT_HAND_Z_UP())
        .map_err(rr_err)?;
    // 2-D views draw +y down; flip the whole map so north is up.
    rec.log_static(MAP, &Transform3D::from_scale([1.0, -1.0, 1.0]))
        .map_err(rr_err)?;

    if !meta.course.is_empty() {
        let mut pts3: Vec<[f32; 3]> = meta
            .course
            .iter()
            .map(|p| [p[0] as f32, p[1] as f32, (p[2] * exaggeration) as f32])
            .collect();
        if meta.course_closed {
            pts3.push(pts3[0]);
        }
        let pts2: Vec<[f32; 2]> = pts3.iter().map(|p| [p[0], p[1]]).collect();
        rec.log_static(
            WORLD_COURSE,
            &LineStrips3D::new([LineStrip3D::from_iter(pts3)])
                .with_colors([color(COURSE_COLOR)])
                .with_radii([Radius::new_ui_points(COURSE_RADIUS_UI)]),
        )
        .map_err(rr_err)?;
        rec.log_static(
            MAP_COURSE,
            &LineStrips2D::new([LineStrip2D::from_iter(pts2)])
                .with_colors([color(COURSE_COLOR)])
                .with_radii([Radius::new_ui_points(COURSE_RADIUS_UI)]),
        )
        .map_err(rr_err)?;
    }
    log_hull(rec, &meta.footprint)
}

fn log_hull(rec: &RecordingStream, f: &Footprint) -> Result<(), RecordError> {
    let (hl, hw, hh) = (
        (0.5 * f.length_m) as f32,
        (0.5 * f.width_m) as f32,
        (0.5 * f.height_m) as f32,
    );
    // The box sits on the ground: its centre is half a height above the pose.
    rec.log_static(
        WORLD_HULL,
        &Boxes3D::from_centers_and_half_sizes([[0.0, 0.0, hh]], [[hl, hw, hh]])
            .with_colors([color(VEHICLE_COLOR)])
            .with_fill_mode(FillMode::Solid),
    )
    .map_err(rr_err)?;
    rec.log_static(
        WORLD_MARKER,
        &Points3D::new([[0.0f32, 0.0, 0.0]])
            .with_colors([color(VEHICLE_COLOR)])
            .with_radii([Radius::new_ui_points(MARKER_RADIUS_UI)]),
    )
    .map_err(rr_err)?;
    rec.log_static(
        MAP_FOOTPRINT,
        &Boxes2D::from_half_sizes([[hl, hw]]).with_colors([color(VEHICLE_COLOR)]),
    )
    .map_err(rr_err)?;
    rec.log_static(
        MAP_MARKER,
        &Points2D::new([[0.0f32, 0.0]])
            .with_colors([color(VEHICLE_COLOR)])
            .with_radii([Radius::new_ui_points(MARKER_RADIUS_UI)]),
    )
    .map_err(rr_err)
}

/// Styles of the temporal trail and look-ahead entities (static, so the columns carry data only).
pub(super) fn log_temporal_styles(rec: &RecordingStream) -> Result<(), RecordError> {
    let trail_radius = [Radius::new_ui_points(TRAIL_RADIUS_UI)];
    rec.log_static(
        WORLD_TRAIL,
        &LineStrips3D::update_fields()
            .with_colors([color(TRAIL_COLOR)])
            .with_radii(trail_radius),
    )
    .map_err(rr_err)?;
    rec.log_static(
        MAP_TRAIL,
        &LineStrips2D::update_fields()
            .with_colors([color(TRAIL_COLOR)])
            .with_radii(trail_radius),
    )
    .map_err(rr_err)?;
    let la_radius = [Radius::new_ui_points(LOOKAHEAD_RADIUS_UI)];
    rec.log_static(
        WORLD_LOOKAHEAD,
        &Points3D::update_fields()
            .with_colors([color(LOOKAHEAD_COLOR)])
            .with_radii(la_radius),
    )
    .map_err(rr_err)?;
    rec.log_static(
        MAP_LOOKAHEAD,
        &Points2D::update_fields()
            .with_colors([color(LOOKAHEAD_COLOR)])
            .with_radii(la_radius),
    )
    .map_err(rr_err)
}

/// The whole driven path on the map, logged once when the run ends.
pub(super) fn log_driven_path(rec: &RecordingStream, path: &[[f32; 2]]) -> Result<(), RecordError> {
    if path.len() < 2 {
        return Ok(());
    }
    rec.log_static(
        MAP_PATH,
        &LineStrips2D::new([LineStrip2D::from_iter(path.iter().copied())])
            .with_colors([color(PATH_COLOR)])
            .with_radii([Radius::new_ui_points(PATH_RADIUS_UI)]),
    )
    .map_err(rr_err)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heading_quaternion_rotates_east_to_north() {
        // q = (0, 0, sin(h/2), cos(h/2)); rotating +x by pi/2 about z gives +y.
        let q = heading_quaternion(std::f64::consts::FRAC_PI_2);
        let [x, y, z, w] = q.0;
        assert_eq!((x, y), (0.0, 0.0));
        assert!((z * z + w * w - 1.0).abs() < 1e-6, "unit norm");
        // Rotated x axis: (1 - 2z^2, 2zw, 0).
        let rx = (1.0 - 2.0 * z * z, 2.0 * z * w);
        assert!(rx.0.abs() < 1e-6 && (rx.1 - 1.0).abs() < 1e-6, "{rx:?}");
    }
}
