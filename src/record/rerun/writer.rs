//! The writer thread: turns sample blocks into Rerun columns.
//!
//! Per block it builds the two time columns once (`sim_time`, `distance_cm`) and sends one
//! chunk for the [`SIGNALS`] entity with one component column per plot (`plots.rs`: a
//! multi-instance `Float64` list with one instance per signal of the plot), one for each pose
//! entity (`Transform3D` columns of translation and rotation about z), one for each look-ahead
//! point entity and one for each trail entity, each assembled in `chunks.rs` and sent whole,
//! bypassing the SDK's row batcher (~30x faster than row logging). Emptied blocks go back to the
//! simulation thread over the return channel.

use std::collections::VecDeque;

use crossbeam::channel::{Receiver, Sender};
use re_sdk::log::TimeColumn;
use re_sdk::{Component, ComponentDescriptor, ComponentIdentifier, RecordingStream};
use re_sdk_types::archetypes::{
    LineStrips2D, LineStrips3D, Points2D, Points3D, Scalars, TextLog, Transform3D,
};
use re_sdk_types::components::{
    LineStrip2D, LineStrip3D, Position2D, Position3D, RotationQuat, Scalar, Translation3D,
};

use super::block::Block;
use super::blueprint::layout;
use super::chunks::{scalar_column, send_in_time_order, strip_column, vector_column};
use super::entities::*;
use super::geometry::{
    heading_quaternion, log_driven_path, log_scene, log_temporal_styles, profile_style, rr_err,
};
use super::plots::Plot;
use super::OpenOn;
use crate::record::{EventLevel, Footprint, RecordError, RunMeta, SignalSet};

/// A message from the simulation thread to the writer.
pub(super) enum Msg {
    /// A block of samples (returned empty over the free channel).
    Block(Block),
    /// One event.
    Event {
        time_s: f64,
        distance_m: f64,
        level: EventLevel,
        text: String,
    },
    /// A per-metre profile on the distance timeline.
    Profile {
        name: String,
        distance_m: Vec<f64>,
        series: Vec<(String, Vec<f64>)>,
    },
}

/// What the writer needs to know about the run.
pub(super) struct WriterConfig {
    pub signals: SignalSet,
    /// The plots; each is one component of [`SIGNALS`] with one instance per signal.
    pub plots: Vec<Plot>,
    /// What the static parts are made of.
    pub statics: Statics,
    /// Row indices of the look-ahead point's x and y, when both signals exist.
    pub lookahead: Option<(usize, usize)>,
    /// Elevation scale of the 3-D scene.
    pub exaggeration: f64,
    /// Seconds of simulated time between trail points.
    pub trail_period_s: f64,
    /// Points kept in the trail.
    pub trail_points: usize,
}

/// The component a plot is written to: named by the plot, typed as Rerun's `Scalar` so the
/// viewer formats its values as numbers. No archetype: the blueprint's component mapping, not
/// an archetype, tells the plot view's `SeriesLines` visualizer to read it.
fn plot_descriptor(plot: &Plot) -> Result<ComponentDescriptor, RecordError> {
    let id = ComponentIdentifier::try_new(plot.component.as_str()).map_err(rr_err)?;
    Ok(ComponentDescriptor::partial(id).with_component_type(Scalar::name()))
}

/// An owned copy of what the static parts of a recording need (see [`RunMeta`]), so the writer
/// thread can write them while the simulation runs.
pub(super) struct Statics {
    pub run_name: String,
    pub course: Vec<[f64; 3]>,
    pub course_closed: bool,
    pub footprint: Footprint,
    pub open_on: OpenOn,
    /// True for a live viewer (the blueprint follows the newest data).
    pub live: bool,
    /// Send the blueprint ([`super::RerunOptions::blueprint`]).
    pub blueprint: bool,
}

/// Writes the recording name, the scene, the trail and look-ahead styles and the blueprint
/// (which carries the plots' series names and colours).
fn write_statics(rec: &RecordingStream, cfg: &WriterConfig) -> Result<(), RecordError> {
    let s = &cfg.statics;
    rec.send_recording_name(s.run_name.as_str())
        .map_err(rr_err)?;
    let meta = RunMeta {
        run_name: &s.run_name,
        signals: cfg.signals,
        course: &s.course,
        course_closed: s.course_closed,
        footprint: s.footprint,
    };
    log_scene(rec, &meta, cfg.exaggeration)?;
    log_temporal_styles(rec)?;
    if s.blueprint {
        layout(&cfg.signals, &cfg.plots, s.open_on, s.live).send(rec)?;
    }
    Ok(())
}

/// Course distance, m, to the `distance_cm` timeline's integer.
#[inline]
pub(super) fn to_cm(distance_m: f64) -> i64 {
    // `as` saturates (NaN -> 0); a sim distance is far inside i64 range.
    (distance_m * 100.0).round() as i64
}

struct Writer {
    rec: RecordingStream,
    cfg: WriterConfig,
    /// One descriptor per plot, in plot order.
    descriptors: Vec<ComponentDescriptor>,
    trail: VecDeque<[f32; 3]>,
    next_trail_s: f64,
    path: Vec<[f32; 2]>,
}

/// Runs the writer until the simulation side closes the channel; then writes the driven path.
pub(super) fn run(
    rec: RecordingStream,
    cfg: WriterConfig,
    rx: Receiver<Msg>,
    free_tx: Sender<Block>,
) -> Result<(), RecordError> {
    let descriptors = cfg
        .plots
        .iter()
        .map(plot_descriptor)
        .collect::<Result<_, _>>()?;
    write_statics(&rec, &cfg)?;
    let mut w = Writer {
        rec,
        trail: VecDeque::with_capacity(cfg.trail_points + 1),
        cfg,
        descriptors,
        next_trail_s: f64::NEG_INFINITY,
        path: Vec::new(),
    };
    for msg in rx {
        match msg {
            Msg::Block(mut block) => {
                let written = w.block(&block);
                block.clear();
                // Never block here: once the simulation side is closing it takes no more
                // blocks, and a full pool just means this one is not needed.
                let _ = free_tx.try_send(block);
                written?;
            }
            Msg::Event {
                time_s,
                distance_m,
                level,
                text,
            } => w.event(time_s, distance_m, level, &text)?,
            Msg::Profile {
                name,
                distance_m,
                series,
            } => w.profile(&name, &distance_m, &series)?,
        }
    }
    log_driven_path(&w.rec, &w.path)
}

impl Writer {
    fn block(&mut self, b: &Block) -> Result<(), RecordError> {
        let rows = b.rows();
        if rows == 0 {
            return Ok(());
        }
        let n = self.cfg.signals.len();
        let t = TimeColumn::new_duration_secs(SIM_TIME, b.time_s.iter().copied());
        let d = TimeColumn::new_sequence(DISTANCE_CM, b.distance_m.iter().map(|&m| to_cm(m)));
        let columns = self
            .cfg
            .plots
            .iter()
            .zip(&self.descriptors)
            .map(|(plot, descriptor)| scalar_column(b, n, &plot.rows, descriptor.clone()));
        send_in_time_order(&self.rec, SIGNALS, [t.clone(), d.clone()], columns)?;
        self.poses(b, &t, &d)?;
        self.lookahead(b)?;
        self.trail(b)
    }

    fn poses(&self, b: &Block, t: &TimeColumn, d: &TimeColumn) -> Result<(), RecordError> {
        let ex = self.cfg.exaggeration;
        let quats: Vec<[f32; 4]> = b
            .pose
            .iter()
            .map(|p| heading_quaternion(p.heading).0)
            .collect();
        let quaternion = || {
            vector_column::<RotationQuat, 4>(
                quats.iter().copied(),
                Transform3D::descriptor_quaternion(),
            )
        };
        let world = [
            vector_column::<Translation3D, 3>(
                b.pose
                    .iter()
                    .map(|p| [p.x as f32, p.y as f32, (p.z * ex) as f32]),
                Transform3D::descriptor_translation(),
            )?,
            quaternion()?,
        ];
        send_in_time_order(&self.rec, WORLD_VEHICLE, [t.clone(), d.clone()], world)?;
        let map = [
            vector_column::<Translation3D, 3>(
                b.pose.iter().map(|p| [p.x as f32, p.y as f32, 0.0]),
                Transform3D::descriptor_translation(),
            )?,
            quaternion()?,
        ];
        send_in_time_order(&self.rec, MAP_VEHICLE, [t.clone(), d.clone()], map)
    }

    fn lookahead(&self, b: &Block) -> Result<(), RecordError> {
        let Some((ix, iy)) = self.cfg.lookahead else {
            return Ok(());
        };
        let n = self.cfg.signals.len();
        let xy = |i: usize| (b.values[i * n + ix], b.values[i * n + iy]);
        // A driver without a look-ahead reports NaN: leave those rows out.
        let rows: Vec<usize> = (0..b.rows())
            .filter(|&i| {
                let (x, y) = xy(i);
                x.is_finite() && y.is_finite()
            })
            .collect();
        if rows.is_empty() {
            return Ok(());
        }
        let t = TimeColumn::new_duration_secs(SIM_TIME, rows.iter().map(|&i| b.time_s[i]));
        let d = TimeColumn::new_sequence(DISTANCE_CM, rows.iter().map(|&i| to_cm(b.distance_m[i])));
        let ex = self.cfg.exaggeration;
        let p3 = vector_column::<Position3D, 3>(
            rows.iter().map(|&i| {
                let (x, y) = xy(i);
                [x as f32, y as f32, (b.pose[i].z * ex) as f32]
            }),
            Points3D::descriptor_positions(),
        )?;
        send_in_time_order(&self.rec, WORLD_LOOKAHEAD, [t.clone(), d.clone()], [p3])?;
        let p2 = vector_column::<Position2D, 2>(
            rows.iter().map(|&i| {
                let (x, y) = xy(i);
                [x as f32, y as f32]
            }),
            Points2D::descriptor_positions(),
        )?;
        send_in_time_order(&self.rec, MAP_LOOKAHEAD, [t, d], [p2])
    }

    fn trail(&mut self, b: &Block) -> Result<(), RecordError> {
        let ex = self.cfg.exaggeration;
        let mut strips: Vec<Vec<[f32; 3]>> = Vec::new();
        let mut times = Vec::new();
        let mut dists = Vec::new();
        for i in 0..b.rows() {
            let ts = b.time_s[i];
            if ts < self.next_trail_s {
                continue;
            }
            self.next_trail_s = ts + self.cfg.trail_period_s;
            let p = &b.pose[i];
            self.trail
                .push_back([p.x as f32, p.y as f32, (p.z * ex) as f32]);
            if self.trail.len() > self.cfg.trail_points {
                self.trail.pop_front();
            }
            self.path.push([p.x as f32, p.y as f32]);
            strips.push(self.trail.iter().copied().collect());
            times.push(ts);
            dists.push(to_cm(b.distance_m[i]));
        }
        if strips.is_empty() {
            return Ok(());
        }
        let t = TimeColumn::new_duration_secs(SIM_TIME, times);
        let d = TimeColumn::new_sequence(DISTANCE_CM, dists);
        let s3 = strip_column::<LineStrip3D, 3>(&strips, |p| p, LineStrips3D::descriptor_strips())?;
        send_in_time_order(&self.rec, WORLD_TRAIL, [t.clone(), d.clone()], [s3])?;
        let s2 = strip_column::<LineStrip2D, 2>(
            &strips,
            |p| [p[0], p[1]],
            LineStrips2D::descriptor_strips(),
        )?;
        send_in_time_order(&self.rec, MAP_TRAIL, [t, d], [s2])
    }

    fn event(
        &self,
        time_s: f64,
        distance_m: f64,
        level: EventLevel,
        text: &str,
    ) -> Result<(), RecordError> {
        let t = TimeColumn::new_duration_secs(SIM_TIME, [time_s]);
        let d = TimeColumn::new_sequence(DISTANCE_CM, [to_cm(distance_m)]);
        let cols = TextLog::new(text)
            .with_level(level.as_str())
            .columns_of_unit_batches()
            .map_err(rr_err)?;
        send_in_time_order(&self.rec, EVENTS, [t, d], cols)
    }

    fn profile(
        &self,
        name: &str,
        distance_m: &[f64],
        series: &[(String, Vec<f64>)],
    ) -> Result<(), RecordError> {
        let Some(&first_m) = distance_m.first() else {
            return Ok(());
        };
        let d = TimeColumn::new_sequence(DISTANCE_CM, distance_m.iter().map(|&m| to_cm(m)));
        let d0 = TimeColumn::new_sequence(DISTANCE_CM, [to_cm(first_m)]);
        for (key, values) in series {
            let entity = format!("{key}/{name}");
            let signal = self
                .cfg
                .signals
                .index_of(key)
                .map(|i| &self.cfg.signals.signals()[i]);
            let style = profile_style(name, key, signal)
                .columns_of_unit_batches()
                .map_err(rr_err)?;
            send_in_time_order(&self.rec, entity.as_str(), [d0.clone()], style)?;
            let cols = Scalars::new(values.iter().copied())
                .columns_of_unit_batches()
                .map_err(rr_err)?;
            send_in_time_order(&self.rec, entity.as_str(), [d.clone()], cols)?;
        }
        Ok(())
    }
}
