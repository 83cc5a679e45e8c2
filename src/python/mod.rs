//! PyO3 bindings (feature `python`): the extension module `dem_shapes._core`.
//!
//! Conventions: every long call goes through [`detach`], which releases the GIL with
//! `Python::detach` and converts engine errors; engine errors become the exception classes of
//! `dem_shapes.errors` (a tree under `DemShapesError`, with `ValueError` subclasses for bad
//! input); arrays cross the boundary as numpy arrays (copies owned by numpy).

mod convert;
mod query;
mod scene_tools;
mod shapes;
mod walls;
mod world;

use crate::error::DemError;
use pyo3::prelude::*;

/// Convert an engine error into the matching `dem_shapes.errors` exception.
pub(crate) fn to_py_err(e: DemError) -> PyErr {
    Python::attach(|py| {
        let class = match &e {
            DemError::InvalidParameter { .. } => "InvalidParameterError",
            DemError::UnknownIndex { .. } => "UnknownIndexError",
            DemError::Numerical(_) => "NumericalError",
            DemError::Checkpoint { .. } => "CheckpointError",
        };
        let msg = e.to_string();
        match py
            .import("dem_shapes.errors")
            .and_then(|m| m.getattr(class))
        {
            Ok(cls) => match cls.call1((msg.clone(),)) {
                Ok(inst) => PyErr::from_value(inst),
                Err(err) => err,
            },
            Err(_) => pyo3::exceptions::PyValueError::new_err(msg),
        }
    })
}

/// Run a long engine call with the GIL released, converting its error.
pub(crate) fn detach<T, F>(py: Python<'_>, f: F) -> PyResult<T>
where
    T: Send,
    F: FnOnce() -> Result<T, DemError> + Send,
{
    py.detach(f).map_err(to_py_err)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<shapes::PySphere>()?;
    m.add_class::<shapes::PySuperquadric>()?;
    m.add_class::<shapes::PyMultiSphere>()?;
    m.add_class::<world::PyWorld>()?;
    m.add_class::<scene_tools::PyRegion>()?;
    m.add_function(wrap_pyfunction!(query::sq_contact, m)?)?;
    m.add_function(wrap_pyfunction!(query::sq_plane_contact, m)?)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
