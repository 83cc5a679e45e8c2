//! numpy ⇄ nalgebra conversions with shape checks that name the parameter.

use super::errors::to_py_err;
use crate::error::DemError;
use crate::math::{Quat, Vec3};
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;

pub(crate) fn bad_shape(name: &str, got: &[usize], want: &str) -> PyErr {
    to_py_err(DemError::invalid(
        name,
        format!("an array of shape {got:?}"),
        &format!("must have shape {want}"),
    ))
}

pub(crate) fn rows3(
    name: &str,
    a: &PyReadonlyArray2<'_, f64>,
    n: Option<usize>,
) -> PyResult<Vec<Vec3>> {
    let v = a.as_array();
    let s = v.shape();
    if s[1] != 3 || n.is_some_and(|n| s[0] != n) {
        let want = match n {
            Some(n) => format!("({n}, 3)"),
            None => "(n, 3)".into(),
        };
        return Err(bad_shape(name, s, &want));
    }
    let out: Vec<Vec3> = v
        .rows()
        .into_iter()
        .map(|r| Vec3::new(r[0], r[1], r[2]))
        .collect();
    if let Some(k) = out.iter().position(|x| !x.iter().all(|c| c.is_finite())) {
        let r = out[k];
        return Err(to_py_err(DemError::invalid(
            name,
            format!("an array whose row {k} is [{}, {}, {}]", r.x, r.y, r.z),
            "every entry must be finite (no NaN or Inf)",
        )));
    }
    Ok(out)
}

/// Quaternions as rows [w, x, y, z] (scalar first); normalised, zero rows rejected.
pub(crate) fn quats(name: &str, a: &PyReadonlyArray2<'_, f64>, n: usize) -> PyResult<Vec<Quat>> {
    let v = a.as_array();
    let s = v.shape();
    if s[1] != 4 || s[0] != n {
        return Err(bad_shape(name, s, &format!("({n}, 4) as [w, x, y, z]")));
    }
    v.rows()
        .into_iter()
        .map(|r| {
            let q = nalgebra::Quaternion::new(r[0], r[1], r[2], r[3]);
            let nrm = q.norm();
            if !(nrm.is_finite() && nrm > 1e-12) {
                Err(to_py_err(DemError::invalid(
                    name,
                    format!("{:?}", [r[0], r[1], r[2], r[3]]),
                    "each quaternion must be finite and non-zero",
                )))
            } else {
                Ok(nalgebra::Unit::new_normalize(q))
            }
        })
        .collect()
}

pub(crate) fn vec3_array<'py>(py: Python<'py>, v: &[Vec3]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = v.iter().flat_map(|x| [x.x, x.y, x.z]).collect();
    Array2::from_shape_vec((v.len(), 3), flat)
        .expect("n x 3")
        .into_pyarray(py)
}

pub(crate) fn quat_array<'py>(py: Python<'py>, v: &[Quat]) -> Bound<'py, PyArray2<f64>> {
    let flat: Vec<f64> = v.iter().flat_map(|q| [q.w, q.i, q.j, q.k]).collect();
    Array2::from_shape_vec((v.len(), 4), flat)
        .expect("n x 4")
        .into_pyarray(py)
}

pub(crate) fn vec3_arg(name: &str, v: [f64; 3]) -> PyResult<Vec3> {
    crate::error::check_finite_vec(name, &v).map_err(to_py_err)?;
    Ok(Vec3::new(v[0], v[1], v[2]))
}
