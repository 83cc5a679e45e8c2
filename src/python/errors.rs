//! Engine errors as Python exceptions, and long calls with the GIL released.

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
