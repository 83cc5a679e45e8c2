//! PyO3 bindings (feature `python`): the extension module `dem_shapes._core`.
//!
//! Conventions: every long call goes through [`detach`](errors::detach), which releases the GIL with
//! `Python::detach` and converts engine errors; engine errors become the exception classes of
//! `dem_shapes.errors` (a tree under `DemShapesError`, with `ValueError` subclasses for bad
//! input); arrays cross the boundary as numpy arrays (copies owned by numpy).

mod convert;
mod errors;
mod query;
mod scene_tools;
mod shapes;
mod walls;
mod world;

use pyo3::prelude::*;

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
