//! Single-contact queries for tests and benchmarks: the engine's SQ–SQ and SQ–plane contact
//! geometry for given poses, as the world's narrow phase computes it (same settings types).

use super::convert::vec3_arg;
use super::errors::to_py_err;
use super::shapes::PySuperquadric;
use crate::contact::{
    contact_convex_convex, contact_sq_plane, ContactMethod, CurvatureRule, MidwaySettings, SqPose,
    WarmStart,
};
use crate::error::{check_positive, DemError};
use crate::math::{Mat3, Vec3};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::Instant;

fn rotation(name: &str, q: [f64; 4]) -> PyResult<Mat3> {
    crate::error::check_finite_vec(name, &q).map_err(to_py_err)?;
    let quat = nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]);
    let n = quat.norm();
    if n <= 1e-12 {
        return Err(to_py_err(DemError::invalid(
            name,
            format!("{q:?}"),
            "must be a non-zero quaternion [w, x, y, z]",
        )));
    }
    Ok(*nalgebra::Unit::new_normalize(quat)
        .to_rotation_matrix()
        .matrix())
}

fn r_eq(sq: &crate::shape::Superquadric) -> f64 {
    (3.0 * sq.volume() / (4.0 * std::f64::consts::PI)).cbrt()
}

/// The engine's contact between two superquadrics (A = first) at the given poses.
///
/// Returns None when apart, else a dict: point, normal (A → B), overlap, radius_a, radius_b,
/// iterations (Newton and chord steps, in every solve that ran), converged, fallback,
/// short_path (the tracked correction was accepted alone), midway (the solved X0), seconds (mean time of one contact
/// query over `repeat` repetitions). `warm_point`/`warm_lambda` give a warm start (X0 in A's body
/// frame, as the world stores it). `method` ("tracked" or "midway") and `tracked_tolerance` are
/// the world's contact method (`World.set_contact_method`); it only acts with a warm start.
#[pyfunction]
#[pyo3(signature = (shape_a, pos_a, quat_a, shape_b, pos_b, quat_b, tolerance=1e-10,
    max_iterations=60, repeat=1, warm_point=None, warm_lambda=1.0, method="tracked",
    tracked_tolerance=crate::contact::TRACKED_TOLERANCE))]
#[allow(clippy::too_many_arguments)]
pub fn sq_contact<'py>(
    py: Python<'py>,
    shape_a: &PySuperquadric,
    pos_a: [f64; 3],
    quat_a: [f64; 4],
    shape_b: &PySuperquadric,
    pos_b: [f64; 3],
    quat_b: [f64; 4],
    tolerance: f64,
    max_iterations: u32,
    repeat: u32,
    warm_point: Option<[f64; 3]>,
    warm_lambda: f64,
    method: &str,
    tracked_tolerance: f64,
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let method = ContactMethod::from_name(method, tracked_tolerance).map_err(to_py_err)?;
    check_positive("tolerance", tolerance).map_err(to_py_err)?;
    if max_iterations == 0 || max_iterations > 10_000 {
        return Err(to_py_err(DemError::invalid(
            "max_iterations",
            max_iterations,
            "must be in [1, 10000]",
        )));
    }
    if repeat == 0 {
        return Err(to_py_err(DemError::invalid("repeat", 0, "must be >= 1")));
    }
    let a = SqPose {
        shape: &shape_a.0,
        pos: vec3_arg("pos_a", pos_a)?,
        rot: rotation("quat_a", quat_a)?,
    };
    let b = SqPose {
        shape: &shape_b.0,
        pos: vec3_arg("pos_b", pos_b)?,
        rot: rotation("quat_b", quat_b)?,
    };
    let warm = match warm_point {
        Some(p) => Some(WarmStart::new(
            vec3_arg("warm_point", p)?,
            check_positive("warm_lambda", warm_lambda).map_err(to_py_err)?,
        )),
        None => None,
    };
    let settings = MidwaySettings {
        tolerance,
        max_iterations,
        method,
    };
    let rule = CurvatureRule::default();
    let (ra, rb) = (r_eq(a.shape), r_eq(b.shape));
    let run = || {
        contact_convex_convex(
            &a,
            &b,
            (&a.pos, &a.rot),
            warm.as_ref(),
            &settings,
            &rule,
            ra,
            rb,
        )
    };
    let t0 = Instant::now();
    let mut c = run();
    for _ in 1..repeat {
        c = std::hint::black_box(run());
    }
    let seconds = t0.elapsed().as_secs_f64() / repeat as f64;
    let Some(g) = c.geometry else {
        return Ok(None);
    };
    let d = PyDict::new(py);
    d.set_item("point", <[f64; 3]>::from(g.point))?;
    d.set_item("normal", <[f64; 3]>::from(g.normal))?;
    d.set_item("overlap", g.overlap)?;
    d.set_item("radius_a", g.radius_a)?;
    d.set_item("radius_b", g.radius_b)?;
    d.set_item("iterations", c.iterations)?;
    d.set_item("converged", c.converged)?;
    d.set_item("fallback", c.fallback)?;
    d.set_item("short_path", c.short_path)?;
    let x0: Vec3 = a.pos + a.rot * c.warm.x_body_a;
    d.set_item("midway", <[f64; 3]>::from(x0))?;
    d.set_item("lambda", c.warm.lambda())?;
    d.set_item("seconds", seconds)?;
    Ok(Some(d))
}

/// The engine's contact between a superquadric and the plane through `point` with unit normal
/// `normal` (pointing into the domain). None when apart, else a dict: point, normal (SQ → wall),
/// overlap, radius_a.
#[pyfunction]
#[pyo3(signature = (shape, pos, quat, point, normal))]
pub fn sq_plane_contact<'py>(
    py: Python<'py>,
    shape: &PySuperquadric,
    pos: [f64; 3],
    quat: [f64; 4],
    point: [f64; 3],
    normal: [f64; 3],
) -> PyResult<Option<Bound<'py, PyDict>>> {
    let sq = SqPose {
        shape: &shape.0,
        pos: vec3_arg("pos", pos)?,
        rot: rotation("quat", quat)?,
    };
    let p = vec3_arg("point", point)?;
    let n = vec3_arg("normal", normal)?;
    if n.norm() <= 1e-300 {
        return Err(to_py_err(DemError::invalid(
            "normal",
            format!("{normal:?}"),
            "must be non-zero",
        )));
    }
    let n = n.normalize();
    let Some(g) = contact_sq_plane(&sq, &p, &n, &CurvatureRule::default(), r_eq(sq.shape)) else {
        return Ok(None);
    };
    let d = PyDict::new(py);
    d.set_item("point", <[f64; 3]>::from(g.point))?;
    d.set_item("normal", <[f64; 3]>::from(g.normal))?;
    d.set_item("overlap", g.overlap)?;
    d.set_item("radius_a", g.radius_a)?;
    Ok(Some(d))
}
