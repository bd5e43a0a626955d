//! Rerun columns and chunks assembled straight from tracksim's buffers: a plot's `Float64`
//! list column, fixed-size vector columns (positions, translations, quaternions), line-strip
//! columns (the trail), and chunks sent with their rows in the order they were written. Each
//! builds what the SDK's archetype builders or `send_columns` would, without their per-value
//! generic path or their sort (the tests compare the columns with the builders').

use std::sync::Arc;

use re_sdk::external::arrow::array::{
    Array, FixedSizeListArray, Float32Array, Float64Array, ListArray,
};
use re_sdk::external::arrow::buffer::OffsetBuffer;
use re_sdk::external::arrow::datatypes::{DataType, Field};
use re_sdk::log::{Chunk, ChunkComponents, ChunkId, RowId, TimeColumn};
use re_sdk::{Component, ComponentDescriptor, RecordingStream, SerializedComponentColumn};

use super::block::Block;
use super::geometry::rr_err;
use crate::record::RecordError;

/// The column of one plot for the rows of `b`: row `i` holds the values of the signals at
/// `rows` (one instance each), the Arrow list array `Scalars::columns` would build, but
/// gathered straight into one `Float64` buffer (no per-value `Scalar` wrapper, no second copy
/// when repartitioning).
pub(super) fn scalar_column(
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
/// time, a strided copy each: about half the instructions per value of a loop set up per row
/// and plot.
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
pub(super) fn vector_column<C: Component, const N: usize>(
    vectors: impl ExactSizeIterator<Item = [f32; N]>,
    descriptor: ComponentDescriptor,
) -> Result<SerializedComponentColumn, RecordError> {
    let mut values = Vec::with_capacity(vectors.len() * N);
    for v in vectors {
        values.extend_from_slice(&v);
    }
    let vectors = vector_array::<N>(C::arrow_datatype(), C::name().as_str(), values)?;
    Ok(unit_batches(vectors, descriptor))
}

/// A column of one line strip per row typed as component `C` (a list of fixed-size `f32`
/// vectors, `N` = 2 or 3), each point made from a trail point by `point`: the list array of
/// unit batches `LineStrips3D::columns_of_unit_batches` makes, assembled straight from the
/// points (the builder serializes point by point through the generic path).
pub(super) fn strip_column<C: Component, const N: usize>(
    strips: &[Vec<[f32; 3]>],
    point: impl Fn([f32; 3]) -> [f32; N],
    descriptor: ComponentDescriptor,
) -> Result<SerializedComponentColumn, RecordError> {
    let DataType::List(point_field) = C::arrow_datatype() else {
        return Err(rr_err(format!("{} is not a list", C::name())));
    };
    let mut values = Vec::with_capacity(strips.iter().map(Vec::len).sum::<usize>() * N);
    for p in strips.iter().flatten() {
        values.extend_from_slice(&point(*p));
    }
    let points = vector_array::<N>(point_field.data_type().clone(), C::name().as_str(), values)?;
    let strip_offsets = OffsetBuffer::from_lengths(strips.iter().map(Vec::len));
    let strips = ListArray::new(point_field, strip_offsets, Arc::new(points), None);
    Ok(unit_batches(strips, descriptor))
}

/// `values`, `N` at a time, as an array of `datatype`, which must be a fixed-size list of `N`
/// (the vector type of component `name`).
fn vector_array<const N: usize>(
    datatype: DataType,
    name: &str,
    values: Vec<f32>,
) -> Result<FixedSizeListArray, RecordError> {
    let DataType::FixedSizeList(item, size) = datatype else {
        return Err(rr_err(format!("{name} is not a list of vectors")));
    };
    if usize::try_from(size).ok() != Some(N) {
        return Err(rr_err(format!(
            "{name} has {size} values per vector, not {N}"
        )));
    }
    Ok(FixedSizeListArray::new(
        item,
        size,
        Arc::new(Float32Array::from(values)),
        None,
    ))
}

/// One element of `elements` per row, each row a batch of one instance: the column the
/// archetype builders' `columns_of_unit_batches` make.
fn unit_batches(
    elements: impl Array + 'static,
    descriptor: ComponentDescriptor,
) -> SerializedComponentColumn {
    let rows = elements.len();
    let field = Field::new_list_field(elements.data_type().clone(), true);
    let offsets = OffsetBuffer::from_lengths(std::iter::repeat_n(1, rows));
    let list = ListArray::new(Arc::new(field), offsets, Arc::new(elements), None);
    SerializedComponentColumn::new(list, descriptor)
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
pub(super) fn send_in_time_order(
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

#[cfg(test)]
mod tests {
    use super::super::entities::{DISTANCE_CM, SIGNALS, SIM_TIME};
    use super::*;
    use re_sdk::log::LogMsg;
    use re_sdk::RecordingStreamBuilder;
    use re_sdk_types::archetypes::{LineStrips2D, LineStrips3D, Points3D};
    use re_sdk_types::components::{LineStrip2D, LineStrip3D, Position3D};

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
    fn vector_columns_are_the_columns_the_sdk_builder_makes() {
        let points = [[1.0, 2.0, 3.0], [4.0, 5.0, 6.5]];
        let ours = vector_column::<Position3D, 3>(
            points.iter().copied(),
            Points3D::descriptor_positions(),
        )
        .unwrap();
        let sdk: Vec<_> = Points3D::update_fields()
            .with_positions(points)
            .columns_of_unit_batches()
            .unwrap()
            .collect();
        assert_eq!(sdk.len(), 1);
        assert_eq!(ours.descriptor, sdk[0].descriptor);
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
