//! A run's recorded signals, one `float64` column each, handed to Arrow without copying: the
//! Python side wraps each column's memory with `pyarrow.foreign_buffer`, which keeps this
//! object alive for as long as any Arrow array uses the memory.

use pyo3::prelude::*;
use tracksim::record::Columns;

/// Recorded signals: column `i` has a name, a label, a unit and one value per recorded row.
/// The first three columns are the simulated time (s), the course distance (m) and the ground
/// elevation under the hull (m); then one column per signal of the recording.
#[pyclass(frozen, module = "tracksim")]
pub struct SignalColumns {
    names: Vec<String>,
    labels: Vec<String>,
    units: Vec<String>,
    data: Vec<Vec<f64>>,
    events: Vec<(f64, &'static str, String)>,
}

impl SignalColumns {
    /// Takes the columns of a finished in-memory recording.
    pub fn new(c: Columns) -> Self {
        let mut names = vec!["time".to_string(), "distance".into(), "elevation".into()];
        let mut labels = vec![
            "simulated time".to_string(),
            "course distance driven".into(),
            "ground elevation under the hull".into(),
        ];
        let mut units = vec!["s".to_string(), "m".into(), "m".into()];
        for s in c.signals {
            names.push(s.entity.to_string());
            labels.push(s.label.to_string());
            units.push(s.unit.to_string());
        }
        let mut data = vec![c.time_s, c.distance_m, c.elevation_m];
        data.extend(c.values);
        let events = c
            .events
            .into_iter()
            .map(|e| (e.time_s, e.level.as_str(), e.text))
            .collect();
        Self {
            names,
            labels,
            units,
            data,
            events,
        }
    }
}

#[pymethods]
impl SignalColumns {
    /// Number of columns.
    fn __len__(&self) -> usize {
        self.data.len()
    }

    /// Number of recorded rows.
    #[getter]
    fn rows(&self) -> usize {
        self.data.first().map_or(0, Vec::len)
    }

    /// Column names: `time`, `distance`, `elevation`, then the signals' entity paths.
    #[getter]
    fn names(&self) -> Vec<String> {
        self.names.clone()
    }

    /// Human labels, one per column.
    #[getter]
    fn labels(&self) -> Vec<String> {
        self.labels.clone()
    }

    /// Units, one per column (`1` for a ratio).
    #[getter]
    fn units(&self) -> Vec<String> {
        self.units.clone()
    }

    /// `(address, bytes)` of column `i`'s little-endian `float64` values. Valid while this
    /// object lives; it is never changed.
    fn buffer(&self, i: usize) -> PyResult<(usize, usize)> {
        let col = self
            .data
            .get(i)
            .ok_or_else(|| pyo3::exceptions::PyIndexError::new_err(format!("no column {i}")))?;
        Ok((col.as_ptr() as usize, std::mem::size_of_val(col.as_slice())))
    }

    /// The run's events as `(time_s, level, text)`: range shifts, adhesion warnings, a
    /// diagnosis (time NaN for an event of the run as a whole).
    #[getter]
    fn events(&self) -> Vec<(f64, &'static str, String)> {
        self.events.clone()
    }
}
