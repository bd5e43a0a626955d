//! The writer thread: turns sample blocks into Rerun columns.
//!
//! Per block it builds the two time columns once (`sim_time`, `distance_cm`) and calls
//! `send_columns` once for the [`SIGNALS`] entity with one component column per plot
//! (`plots.rs`: a multi-instance `Float64` list with one instance per signal of the plot), once
//! for each pose entity
//! (`Transform3D` columns of translation and rotation about z), once for the look-ahead point
//! and once for the trail. `send_columns` bypasses the SDK's row batcher, which is what makes it
//! ~30x faster than row logging (`reference/rerun-build.md`). Emptied blocks go back to the
//! simulation thread over the return channel.

use std::collections::VecDeque;
use std::sync::Arc;

use crossbeam::channel::{Receiver, Sender};
use re_sdk::external::arrow::array::{
    Array, FixedSizeListArray, Float32Array, Float64Array, ListArray,
};
use re_sdk::external::arrow::buffer::OffsetBuffer;
use re_sdk::external::arrow::datatypes::{DataType, Field};
use re_sdk::log::{Chunk, ChunkComponents, ChunkId, RowId, TimeColumn};
use re_sdk::{
    Component, ComponentDescriptor, ComponentIdentifier, RecordingStream, SerializedComponentColumn,
};
use re_sdk_types::archetypes::{
    LineStrips2D, LineStrips3D, Points2D, Points3D, Scalars, TextLog, Transform3D,
};
use re_sdk_types::components::{
    LineStrip2D, LineStrip3D, Position2D, Position3D, RotationQuat, Scalar, Translation3D,
};

use super::block::Block;
use super::blueprint::layout;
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

/// The column of one plot for the rows of `b`: row `i` holds the values of the signals at
/// `rows` (one instance each), the Arrow list array `Scalars::columns` would build, but
/// gathered straight into one `Float64` buffer (no per-value `Scalar` wrapper, no second copy
/// when repartitioning).
fn scalar_column(
    b: &Block,
    n_signals: usize,
    rows: &[usize],
    descriptor: ComponentDescriptor,
) -> SerializedComponentColumn {
    let k = rows.len();
    let values = gather(&b.values, n_signals, rows);
    let field = Field::new_list_field(DataType::Float64, true);
    // Every row holds `k` values: the offsets are 0, k, 2k, ... (what `from_lengths` would
    // give, without its checked running sum; `OffsetBuffer::new` still checks them).
    let step = i32::try_from(k).expect("a plot has far fewer than 2^31 signals");
    let offsets: Vec<i32> = (0..=b.rows() as i32).map(|i| i * step).collect();
    let offsets = OffsetBuffer::new(offsets.into());
    let list = ListArray::new(
        Arc::new(field),
        offsets,
        Arc::new(Float64Array::from(values)),
        None,
    );
    SerializedComponentColumn::new(list, descriptor)
}

/// Row-major `values` of `n` signals per row, reduced to the signals at `picks`:
/// `out[i * k + m] = values[i * n + picks[m]]` with `k = picks.len()`. Gathered one signal at a
/// time, a strided copy each, so the cost is a few instructions per value rather than a loop
/// set up per row and plot.
fn gather(values: &[f64], n: usize, picks: &[usize]) -> Vec<f64> {
    let k = picks.len();
    if k == 0 || n == 0 {
        return Vec::new();
    }
    let rows = values.len() / n;
    let mut out = vec![0.0; rows * k];
    for (m, &j) in picks.iter().enumerate() {
        for (o, v) in out.chunks_exact_mut(k).zip(values.chunks_exact(n)) {
            o[m] = v[j];
        }
    }
    out
}

/// A column of one fixed-size `f32` vector per row (`N` = 2 or 3 for positions and
/// translations, 4 for quaternions) typed as component `C`: the list array of unit batches the
/// archetype builders make (`columns_of_unit_batches`), assembled straight from the values. The
/// builders serialize value by value through the generic path, several hundred instructions
/// per row.
fn vector_column<C: Component, const N: usize>(
    vectors: impl ExactSizeIterator<Item = [f32; N]>,
    descriptor: ComponentDescriptor,
) -> Result<SerializedComponentColumn, RecordError> {
    let DataType::FixedSizeList(item, size) = C::arrow_datatype() else {
        return Err(rr_err(format!("{} is not a fixed-size list", C::name())));
    };
    if usize::try_from(size).ok() != Some(N) {
        return Err(rr_err(format!("{} has {size} values, not {N}", C::name())));
    }
    let rows = vectors.len();
    let mut values = Vec::with_capacity(rows * N);
    for v in vectors {
        values.extend_from_slice(&v);
    }
    let inner = FixedSizeListArray::new(item, size, Arc::new(Float32Array::from(values)), None);
    let field = Field::new_list_field(inner.data_type().clone(), true);
    let offsets = OffsetBuffer::from_lengths(std::iter::repeat_n(1, rows));
    let list = ListArray::new(Arc::new(field), offsets, Arc::new(inner), None);
    Ok(SerializedComponentColumn::new(list, descriptor))
}

/// A column of one line strip per row typed as component `C` (a list of fixed-size `f32`
/// vectors, `N` = 2 or 3), each point made from a trail point by `point`: the list array of
/// unit batches `LineStrips3D::columns_of_unit_batches` makes, assembled straight from the
/// points (the builder serializes point by point through the generic path).
fn strip_column<C: Component, const N: usize>(
    strips: &[Vec<[f32; 3]>],
    point: impl Fn([f32; 3]) -> [f32; N],
    descriptor: ComponentDescriptor,
) -> Result<SerializedComponentColumn, RecordError> {
    let DataType::List(point_field) = C::arrow_datatype() else {
        return Err(rr_err(format!("{} is not a list", C::name())));
    };
    let DataType::FixedSizeList(item, size) = point_field.data_type().clone() else {
        return Err(rr_err(format!("{} is not a list of vectors", C::name())));
    };
    if usize::try_from(size).ok() != Some(N) {
        return Err(rr_err(format!(
            "{} has {size} values per point, not {N}",
            C::name()
        )));
    }
    let mut values = Vec::with_capacity(strips.iter().map(Vec::len).sum::<usize>() * N);
    for p in strips.iter().flatten() {
        values.extend_from_slice(&point(*p));
    }
    let points = FixedSizeListArray::new(item, size, Arc::new(Float32Array::from(values)), None);
    let strip_offsets = OffsetBuffer::from_lengths(strips.iter().map(Vec::len));
    let strip_list = ListArray::new(point_field, strip_offsets, Arc::new(points), None);
    let field = Field::new_list_field(strip_list.data_type().clone(), true);
    let offsets = OffsetBuffer::from_lengths(std::iter::repeat_n(1, strips.len()));
    let list = ListArray::new(Arc::new(field), offsets, Arc::new(strip_list), None);
    Ok(SerializedComponentColumn::new(list, descriptor))
}

/// Sends columns whose rows are already in time order as one chunk, numbered in that order.
///
/// `RecordingStream::send_columns` builds the same chunk but first sorts its rows by the
/// timelines in name order, `distance_cm` before `sim_time`, and renumbers them: for rows
/// written in simulated-time order that sort finds nothing to do and cost more than building
/// the chunk (a comparison closure per row pair), and where the course distance does step back
/// (a vehicle rolling back on a grade) it would put the rows out of time order. Here the row
/// ids follow the chunk id (as the SDK numbers them), the chunk is marked sorted by row id, and
/// each time column keeps the sortedness `TimeColumn` computed for it.
fn send_in_time_order(
    rec: &RecordingStream,
    entity: &str,
    indexes: impl IntoIterator<Item = TimeColumn>,
    columns: impl IntoIterator<Item = SerializedComponentColumn>,
) -> Result<(), RecordError> {
    let id = ChunkId::new();
    let timelines = indexes
        .into_iter()
        .map(|col| (*col.timeline().name(), col))
        .collect();
    let components: ChunkComponents = columns
        .into_iter()
        .map(|column| (column.descriptor, column.list_array))
        .collect();
    let rows = components.list_arrays().next().map_or(0, |a| a.len());
    let row_ids: Vec<RowId> =
        std::iter::successors(Some(RowId::from_tuid((*id).next())), |r| Some(r.next()))
            .take(rows)
            .collect();
    let chunk = Chunk::new(
        id,
        entity.into(),
        Some(true),
        RowId::arrow_from_slice(&row_ids),
        timelines,
        components,
    )
    .map_err(rr_err)?;
    rec.send_chunk(chunk);
    Ok(())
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

#[cfg(test)]
mod tests {
    use super::*;
    use re_sdk::log::LogMsg;
    use re_sdk::RecordingStreamBuilder;

    #[test]
    fn gather_picks_the_signals_of_a_plot_row_by_row() {
        // 3 rows of 4 signals, value = 10 * row + signal.
        let values: Vec<f64> = (0..3)
            .flat_map(|r| (0..4).map(move |s| f64::from(10 * r + s)))
            .collect();
        assert_eq!(
            gather(&values, 4, &[3, 1]),
            [3.0, 1.0, 13.0, 11.0, 23.0, 21.0]
        );
        assert_eq!(gather(&values, 4, &[2]), [2.0, 12.0, 22.0]);
        assert!(gather(&values, 4, &[]).is_empty());
    }

    #[test]
    fn strip_columns_are_the_columns_the_sdk_builder_makes() {
        let strips = vec![
            vec![[0.0, 0.0, 1.0], [1.0, 2.0, 3.0]],
            vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [7.0, 8.0, 9.0]],
        ];
        let ours =
            strip_column::<LineStrip3D, 3>(&strips, |p| p, LineStrips3D::descriptor_strips())
                .unwrap();
        let sdk: Vec<_> = LineStrips3D::update_fields()
            .with_strips(
                strips
                    .iter()
                    .map(|s| LineStrip3D::from_iter(s.iter().copied())),
            )
            .columns_of_unit_batches()
            .unwrap()
            .collect();
        assert_eq!(sdk.len(), 1);
        assert_eq!(ours.descriptor, sdk[0].descriptor);
        assert_eq!(ours.list_array, sdk[0].list_array);

        let ours = strip_column::<LineStrip2D, 2>(
            &strips,
            |p| [p[0], p[1]],
            LineStrips2D::descriptor_strips(),
        )
        .unwrap();
        let sdk: Vec<_> = LineStrips2D::update_fields()
            .with_strips(
                strips
                    .iter()
                    .map(|s| LineStrip2D::from_iter(s.iter().map(|p| [p[0], p[1]]))),
            )
            .columns_of_unit_batches()
            .unwrap()
            .collect();
        assert_eq!(ours.list_array, sdk[0].list_array);
    }

    #[test]
    fn rows_sent_in_time_order_keep_it_where_the_distance_steps_back() {
        let (rec, storage) = RecordingStreamBuilder::new("writer-test").memory().unwrap();
        let times = [0.0, 0.02, 0.04, 0.06];
        // The vehicle rolls back 1 cm between the second and third sample.
        let cm = [100, 101, 100, 102];
        let t = TimeColumn::new_duration_secs(SIM_TIME, times);
        let d = TimeColumn::new_sequence(DISTANCE_CM, cm);
        let column = scalar_column(
            &{
                let mut b = Block::new(4, 1);
                for (i, &ts) in times.iter().enumerate() {
                    b.push(ts, cm[i] as f64 / 100.0, Default::default(), &[i as f64]);
                }
                b
            },
            1,
            &[0],
            ComponentDescriptor::partial("test/value"),
        );
        send_in_time_order(&rec, SIGNALS, [t, d], [column]).unwrap();
        let chunk = storage
            .take()
            .iter()
            .find_map(|m| match m {
                LogMsg::ArrowMsg(_, msg) => {
                    let c = Chunk::from_arrow_msg(msg).unwrap();
                    (c.entity_path().to_string() == format!("/{SIGNALS}")).then_some(c)
                }
                _ => None,
            })
            .expect("the chunk reached the sink");
        assert_eq!(chunk.num_rows(), 4);
        assert!(chunk.is_row_ids_sorted(), "row ids in row order");
        let ids: Vec<RowId> = chunk.row_ids().collect();
        assert!(ids.windows(2).all(|w| w[0] < w[1]), "{ids:?}");
        let sim = chunk.timelines()[&SIM_TIME.into()].times_raw().to_vec();
        let expected: Vec<i64> = times.iter().map(|s| (s * 1e9f64).round() as i64).collect();
        assert_eq!(sim, expected, "rows stay in simulated-time order");
        let dist = chunk.timelines()[&DISTANCE_CM.into()].times_raw().to_vec();
        assert_eq!(dist, cm);
    }
}
