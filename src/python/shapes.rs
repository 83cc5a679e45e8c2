//! Python classes for the shapes. They are immutable values; a world copies what it needs.

use super::convert::{rows3, vec3_arg, vec3_array};
use super::errors::to_py_err;
use crate::math::Vec3;
use crate::shape::{MultiSphere, Shape, Sphere, Superquadric};
use numpy::{PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;

#[pyclass(
    name = "Sphere",
    module = "dem_shapes._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PySphere(pub Sphere);

#[pymethods]
impl PySphere {
    #[new]
    fn new(radius: f64) -> PyResult<Self> {
        Ok(PySphere(Sphere::new(radius).map_err(to_py_err)?))
    }
    #[getter]
    fn radius(&self) -> f64 {
        self.0.radius
    }
    #[getter]
    fn volume(&self) -> f64 {
        self.0.volume()
    }
    #[getter]
    fn principal_inertia(&self) -> [f64; 3] {
        self.0.principal_inertia().into()
    }
    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.0.radius
    }
    #[getter]
    fn label(&self) -> String {
        "sphere".into()
    }
    fn __repr__(&self) -> String {
        format!("Sphere(radius={})", self.0.radius)
    }
}

#[pyclass(
    name = "Superquadric",
    module = "dem_shapes._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PySuperquadric(pub Superquadric);

#[pymethods]
impl PySuperquadric {
    #[new]
    #[pyo3(signature = (half_lengths, blockiness))]
    fn new(half_lengths: [f64; 3], blockiness: [f64; 2]) -> PyResult<Self> {
        let h = Vec3::new(half_lengths[0], half_lengths[1], half_lengths[2]);
        Ok(PySuperquadric(
            Superquadric::new(h, blockiness[0], blockiness[1]).map_err(to_py_err)?,
        ))
    }
    /// SQ(Nn) cube of half-edge `r`.
    #[staticmethod]
    fn cube(r: f64, n: f64) -> PyResult<Self> {
        Ok(PySuperquadric(Superquadric::cube(r, n).map_err(to_py_err)?))
    }
    #[getter]
    fn half_lengths(&self) -> [f64; 3] {
        self.0.half.into()
    }
    #[getter]
    fn blockiness(&self) -> [f64; 2] {
        [self.0.n1, self.0.n2]
    }
    #[getter]
    fn volume(&self) -> f64 {
        self.0.volume()
    }
    #[getter]
    fn principal_inertia(&self) -> [f64; 3] {
        self.0.principal_inertia().into()
    }
    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.0.bounding_radius()
    }
    #[getter]
    fn label(&self) -> String {
        self.0.label()
    }
    /// Half-extents of the body-frame oriented bounding box (= the half-lengths).
    #[getter]
    fn obb_half_extents(&self) -> [f64; 3] {
        self.0.half.into()
    }
    /// Classic shape function f at body-frame points (n, 3).
    fn shape_function<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let p = rows3("points", &points, None)?;
        let v: Vec<f64> = p.iter().map(|x| self.0.shape_function(x)).collect();
        Ok(v.to_pyarray(py))
    }
    /// Outward unit normals at body-frame points (n, 3).
    fn normal<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = rows3("points", &points, None)?;
        let v: Vec<Vec3> = p.iter().map(|x| self.0.normal(x)).collect();
        Ok(vec3_array(py, &v))
    }
    /// Principal curvatures (κ1 ≥ κ2) at body-frame surface points; returns (n, 2).
    fn principal_curvatures<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let p = rows3("points", &points, None)?;
        let v: Vec<Vec<f64>> = p
            .iter()
            .map(|x| {
                let (a, b) = self.0.principal_curvatures(x);
                vec![a, b]
            })
            .collect();
        PyArray2::from_vec2(py, &v)
            .map_err(|e| pyo3::exceptions::PyValueError::new_err(e.to_string()))
    }
    /// Surface points along body-frame directions (n, 3).
    fn radial_point<'py>(
        &self,
        py: Python<'py>,
        directions: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let d = rows3("directions", &directions, None)?;
        let v: Vec<Vec3> = d.iter().map(|x| self.0.radial_point(x)).collect();
        Ok(vec3_array(py, &v))
    }
    /// Support point in a body-frame direction.
    fn support_point(&self, direction: [f64; 3]) -> PyResult<[f64; 3]> {
        Ok(self
            .0
            .support_point(&vec3_arg("direction", direction)?)
            .into())
    }
    fn __repr__(&self) -> String {
        format!(
            "Superquadric(half_lengths={:?}, blockiness=({}, {}))",
            <[f64; 3]>::from(self.0.half),
            self.0.n1,
            self.0.n2
        )
    }
}

#[pyclass(
    name = "MultiSphere",
    module = "dem_shapes._core",
    frozen,
    skip_from_py_object
)]
#[derive(Clone)]
pub struct PyMultiSphere(pub MultiSphere);

#[pymethods]
impl PyMultiSphere {
    #[new]
    fn new(centres: PyReadonlyArray2<'_, f64>, radii: PyReadonlyArray1<'_, f64>) -> PyResult<Self> {
        let c = rows3("centres", &centres, None)?;
        let r = radii
            .as_slice()
            .map(|s| s.to_vec())
            .unwrap_or_else(|_| radii.as_array().to_vec());
        Ok(PyMultiSphere(MultiSphere::new(&c, &r).map_err(to_py_err)?))
    }
    /// MS(k³) cube of edge `edge`; `hollow` keeps only the outer layer of spheres.
    #[staticmethod]
    #[pyo3(signature = (k, edge, hollow = false))]
    fn cube(k: usize, edge: f64, hollow: bool) -> PyResult<Self> {
        Ok(PyMultiSphere(
            MultiSphere::cube(k, edge, hollow).map_err(to_py_err)?,
        ))
    }
    /// Body-frame sphere centres (principal axes, centre of mass at the origin).
    #[getter]
    fn centres<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.0.centres)
    }
    #[getter]
    fn radii<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.0.radii.to_pyarray(py)
    }
    #[getter]
    fn n_spheres(&self) -> usize {
        self.0.radii.len()
    }
    /// Volume of the union of the spheres.
    #[getter]
    fn volume(&self) -> f64 {
        self.0.volume()
    }
    /// Union volume plus the void enclosed inside the centres' hull (MS(8)'s central cavity).
    #[getter]
    fn volume_with_void(&self) -> f64 {
        self.0.volume_with_void()
    }
    #[getter]
    fn void_volume(&self) -> f64 {
        self.0.void_volume()
    }
    #[getter]
    fn mass_rel_error(&self) -> f64 {
        self.0.mass_rel_error
    }
    #[getter]
    fn principal_inertia(&self) -> [f64; 3] {
        self.0.principal_inertia().into()
    }
    #[getter]
    fn bounding_radius(&self) -> f64 {
        self.0.bounding_radius()
    }
    #[getter]
    fn obb_half_extents(&self) -> [f64; 3] {
        self.0.obb_half_extents().into()
    }
    #[getter]
    fn label(&self) -> String {
        Shape::MultiSphere(self.0.clone()).label()
    }
    fn __repr__(&self) -> String {
        format!("MultiSphere(n_spheres={})", self.0.radii.len())
    }
}

/// Extract an engine shape from any of the Python shape classes.
pub(crate) fn extract_shape(obj: &Bound<'_, PyAny>) -> PyResult<Shape> {
    if let Ok(s) = obj.cast::<PySphere>() {
        return Ok(Shape::Sphere(s.get().0.clone()));
    }
    if let Ok(s) = obj.cast::<PySuperquadric>() {
        return Ok(Shape::Superquadric(s.get().0.clone()));
    }
    if let Ok(s) = obj.cast::<PyMultiSphere>() {
        return Ok(Shape::MultiSphere(s.get().0.clone()));
    }
    Err(to_py_err(crate::error::DemError::invalid(
        "shape",
        obj.get_type()
            .name()
            .map(|n| n.to_string())
            .unwrap_or_default(),
        "must be a Sphere, Superquadric or MultiSphere",
    )))
}
