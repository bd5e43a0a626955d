//! Vehicles, courses and driver files as Python objects: loaded once, shared by every run, and
//! picklable (so they travel to Dask workers) by the text or name they were loaded from.

use std::path::PathBuf;
use std::sync::Arc;

use pyo3::prelude::*;
use tracksim::cli::VehicleSource;
use tracksim::course::Direction;
use tracksim::jobs::inputs;
use tracksim::sim::files::driver_file::DriverFile;

use crate::errors::{input, to_py};

/// A vehicle spec (TOML), validated. Load one with `tracksim.load_vehicle`.
#[pyclass(frozen, module = "tracksim")]
pub struct Vehicle {
    pub source: VehicleSource,
    pub vehicle: Arc<tracksim::vehicle::model::Vehicle>,
}

#[pymethods]
impl Vehicle {
    /// The file the vehicle was read from (`<embedded vehicles/bradley-m2a2.toml>` for the
    /// embedded default).
    #[getter]
    fn name(&self) -> &str {
        &self.source.name
    }

    /// The vehicle file's TOML text.
    #[getter]
    fn toml(&self) -> &str {
        &self.source.text
    }

    /// True for the embedded default vehicle (the M2A2 Bradley).
    #[getter]
    fn embedded(&self) -> bool {
        self.source.is_embedded()
    }

    fn __repr__(&self) -> String {
        format!("tracksim.Vehicle({:?})", self.source.name)
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<Reduced<(String, String)>> {
        let f = native(slf.py(), "vehicle_from_text")?;
        let me = slf.get();
        Ok((f, (me.source.name.clone(), me.source.text.clone())))
    }
}

/// What `__reduce__` returns: the function that rebuilds the object and its arguments.
type Reduced<A> = (Py<PyAny>, A);

/// A function of this native module, looked up by name (what pickling refers to).
fn native(py: Python<'_>, name: &str) -> PyResult<Py<PyAny>> {
    Ok(py.import("tracksim._tracksim")?.getattr(name)?.unbind())
}

fn vehicle(source: VehicleSource) -> PyResult<Vehicle> {
    let v = tracksim::vehicle::model::Vehicle::load(&source.name, &source.text)
        .map_err(|e| to_py(e.into()))?;
    Ok(Vehicle {
        source,
        vehicle: Arc::new(v),
    })
}

/// Loads a vehicle file (TOML); with no path, the embedded M2A2 Bradley.
#[pyfunction]
#[pyo3(signature = (path=None))]
pub fn load_vehicle(py: Python<'_>, path: Option<PathBuf>) -> PyResult<Vehicle> {
    py.detach(|| {
        let source = VehicleSource::from_arg(path.as_deref()).map_err(to_py)?;
        vehicle(source)
    })
}

/// A vehicle from its TOML text; `name` is used in error messages (unpickling uses this).
#[pyfunction]
pub fn vehicle_from_text(name: String, text: String) -> PyResult<Vehicle> {
    vehicle(VehicleSource { name, text })
}

/// A course centreline, resampled at 1 m. Load one with `tracksim.load_course`.
#[pyclass(frozen, module = "tracksim")]
pub struct Course {
    /// What it was loaded from: a built-in name or a file path.
    pub source: String,
    /// The direction it was turned to, if one was asked.
    pub direction: Option<Direction>,
    pub course: Arc<tracksim::course::Course>,
}

impl Course {
    /// The same course turned `direction` round (`None`: as loaded).
    pub fn turned(&self, direction: Option<&str>) -> PyResult<Arc<tracksim::course::Course>> {
        match parse_direction(direction)? {
            None => Ok(Arc::clone(&self.course)),
            Some(d) => {
                let c = inputs::load_course(&self.source, Some(d)).map_err(to_py)?;
                Ok(Arc::new(c))
            }
        }
    }
}

/// `"cw"`, `"ccw"` or nothing.
pub fn parse_direction(direction: Option<&str>) -> PyResult<Option<Direction>> {
    match direction {
        None => Ok(None),
        Some("cw") => Ok(Some(Direction::Cw)),
        Some("ccw") => Ok(Some(Direction::Ccw)),
        Some(other) => Err(input(format!(
            "direction must be \"cw\" or \"ccw\", found {other:?}"
        ))),
    }
}

#[pymethods]
impl Course {
    /// What the course was loaded from: a built-in name or a file path.
    #[getter]
    fn source(&self) -> &str {
        &self.source
    }

    /// The course's name (a built-in name or the file's).
    #[getter]
    fn name(&self) -> &str {
        self.course.name()
    }

    /// Centreline length, m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.course.length_m()
    }

    /// True for a closed loop.
    #[getter]
    fn closed(&self) -> bool {
        self.course.is_closed()
    }

    /// `"cw"` or `"ccw"` for a loop with net turning, else `None`.
    #[getter]
    fn direction(&self) -> Option<&'static str> {
        match self.course.direction() {
            Direction::Cw => Some("cw"),
            Direction::Ccw => Some("ccw"),
            Direction::Neither => None,
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "tracksim.Course({:?}, {:.0} m)",
            self.course.name(),
            self.course.length_m()
        )
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<Reduced<(String, Option<&'static str>)>> {
        let f = native(slf.py(), "load_course_turned")?;
        let me = slf.get();
        let d = me.direction.map(|d| match d {
            Direction::Cw => "cw",
            _ => "ccw",
        });
        Ok((f, (me.source.clone(), d)))
    }
}

/// Loads a built-in course (munson, straight-2km, circle-50m, figure-eight, grade-ramp,
/// double-lane-change) or a CSV / GPX / segment-TOML file.
#[pyfunction]
#[pyo3(signature = (name_or_path="munson".into()))]
pub fn load_course(py: Python<'_>, name_or_path: PathBuf) -> PyResult<Course> {
    let source = name_or_path.display().to_string();
    py.detach(|| course(source, None))
}

/// [`load_course`] turned `direction` round (unpickling uses this).
#[pyfunction]
#[pyo3(signature = (name_or_path, direction=None))]
pub fn load_course_turned(name_or_path: String, direction: Option<&str>) -> PyResult<Course> {
    course(name_or_path, parse_direction(direction)?)
}

fn course(source: String, direction: Option<Direction>) -> PyResult<Course> {
    let c = inputs::load_course(&source, direction).map_err(to_py)?;
    Ok(Course {
        source,
        direction,
        course: Arc::new(c),
    })
}

/// A driver file (TOML): the path follower's parameters and speed-loop gain schedule.
#[pyclass(frozen, module = "tracksim")]
pub struct Driver {
    pub path: Option<PathBuf>,
    pub driver: Arc<DriverFile>,
}

#[pymethods]
impl Driver {
    /// The file it was read from (`None`: the embedded drivers/pid-follower.toml).
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    fn __repr__(&self) -> String {
        match &self.path {
            Some(p) => format!("tracksim.Driver({:?})", p.display().to_string()),
            None => "tracksim.Driver(embedded pid-follower)".into(),
        }
    }

    fn __reduce__(slf: &Bound<'_, Self>) -> PyResult<Reduced<(Option<PathBuf>,)>> {
        let f = native(slf.py(), "load_driver")?;
        Ok((f, (slf.get().path.clone(),)))
    }
}

/// Loads a driver file (TOML); with no path, the embedded drivers/pid-follower.toml.
#[pyfunction]
#[pyo3(signature = (path=None))]
pub fn load_driver(py: Python<'_>, path: Option<PathBuf>) -> PyResult<Driver> {
    py.detach(|| {
        let d = inputs::load_driver(path.as_deref()).map_err(to_py)?;
        Ok(Driver {
            path,
            driver: Arc::new(d),
        })
    })
}

/// The driver file of a run: the given one or the embedded default.
pub fn driver_or_default(driver: Option<&Driver>) -> Arc<DriverFile> {
    match driver {
        Some(d) => Arc::clone(&d.driver),
        None => Arc::new(DriverFile::embedded().clone()),
    }
}
