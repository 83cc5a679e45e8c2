//! Bindings for periodic boundaries, regions, random insertion, the check of initial overlaps
//! and particle removal.

use super::convert::{quats, rows3, vec3_arg, vec3_array};
use super::errors::{detach, to_py_err};
use super::world::PyWorld;
use crate::apparatus::{InitialOverlap, Partner, Region, RemovalRule};
use crate::error::DemError;
use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// A region of space for insertion and removal (build it with the static constructors).
#[pyclass(name = "Region", module = "dem_shapes._core", frozen)]
pub struct PyRegion {
    pub(crate) r: Region,
}

fn checked(r: Region) -> PyResult<PyRegion> {
    r.validate().map_err(to_py_err)?;
    Ok(PyRegion { r })
}

#[pymethods]
impl PyRegion {
    /// The axis-aligned box [lo, hi].
    #[staticmethod]
    #[pyo3(name = "box")]
    fn box_(lo: [f64; 3], hi: [f64; 3]) -> PyResult<Self> {
        checked(Region::Box {
            lo: vec3_arg("lo", lo)?,
            hi: vec3_arg("hi", hi)?,
        })
    }
    /// A vertical cylinder about the line through `centre` = (x, y), z in [z0, z1].
    #[staticmethod]
    fn cylinder(centre: [f64; 2], radius: f64, z0: f64, z1: f64) -> PyResult<Self> {
        checked(Region::Cylinder {
            centre: vec3_arg("centre", [centre[0], centre[1], 0.0])?,
            radius,
            z0,
            z1,
        })
    }
    /// A vertical frustum (cone when a radius is 0): radius r0 at z0, r1 at z1.
    #[staticmethod]
    fn frustum(centre: [f64; 2], z0: f64, z1: f64, r0: f64, r1: f64) -> PyResult<Self> {
        checked(Region::Frustum {
            centre: vec3_arg("centre", [centre[0], centre[1], 0.0])?,
            z0,
            z1,
            r0,
            r1,
        })
    }
    /// The points x with (x − point)·normal ≥ 0 (removal only: it is unbounded).
    #[staticmethod]
    fn half_space(point: [f64; 3], normal: [f64; 3]) -> PyResult<Self> {
        checked(Region::HalfSpace {
            point: vec3_arg("point", point)?,
            normal: vec3_arg("normal", normal)?,
        })
    }
    /// Whether each point (n, 3) is inside.
    fn contains<'py>(
        &self,
        py: Python<'py>,
        points: PyReadonlyArray2<'py, f64>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let p = super::convert::rows3("points", &points, None)?;
        let v: Vec<bool> = p.iter().map(|x| self.r.contains(x)).collect();
        Ok(v.to_pyarray(py))
    }
    fn __repr__(&self) -> String {
        format!("Region({:?})", self.r)
    }
}

/// Overlaps as a dict of numpy arrays: `i` (the particle; the smaller index of a pair), `j`
/// (the other particle, −1 for a wall), `wall` (the wall, −1 for a pair), `overlap` (m) and
/// `ratio` (overlap / the smaller equivalent radius).
fn overlaps_dict<'py>(py: Python<'py>, found: &[InitialOverlap]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let i: Vec<i64> = found.iter().map(|o| o.i as i64).collect();
    let (j, wall): (Vec<i64>, Vec<i64>) = found
        .iter()
        .map(|o| match o.with {
            Partner::Particle(j) => (j as i64, -1),
            Partner::Wall(w) => (-1, w as i64),
        })
        .unzip();
    let ov: Vec<f64> = found.iter().map(|o| o.overlap).collect();
    let ratio: Vec<f64> = found.iter().map(|o| o.ratio).collect();
    d.set_item("i", i.to_pyarray(py))?;
    d.set_item("j", j.to_pyarray(py))?;
    d.set_item("wall", wall.to_pyarray(py))?;
    d.set_item("overlap", ov.to_pyarray(py))?;
    d.set_item("ratio", ratio.to_pyarray(py))?;
    Ok(d)
}

#[pymethods]
impl PyWorld {
    /// The overlaps of the particles from index `first` on, with each other, with the particles
    /// before them and with the active walls, above `fraction` × the smaller equivalent radius
    /// (as the contact detector sees them: SQ midway solve, MS sub-spheres, periodic images).
    /// Returns a dict of arrays `i`, `j` (−1 for a wall), `wall` (−1 for a pair), `overlap` (m)
    /// and `ratio` (overlap / the smaller equivalent radius), sorted by `i`.
    #[pyo3(signature = (first = 0, fraction = 0.05))]
    fn initial_overlaps<'py>(
        &self,
        py: Python<'py>,
        first: usize,
        fraction: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let w = &self.w;
        let found = detach(py, move || w.initial_overlaps(first, fraction))?;
        overlaps_dict(py, &found)
    }

    /// `initial_overlaps` of particles of `shape` / `material` at `positions` (n, 3) with
    /// `quaternions` (n, 4, [w, x, y, z]; default identity) as if added now (indices from
    /// `n_particles` on), without adding them: the world is left as it was.
    #[pyo3(signature = (shape, material, positions, quaternions = None, fraction = 0.05))]
    fn candidate_overlaps<'py>(
        &mut self,
        py: Python<'py>,
        shape: usize,
        material: usize,
        positions: PyReadonlyArray2<'py, f64>,
        quaternions: Option<PyReadonlyArray2<'py, f64>>,
        fraction: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let pos = rows3("positions", &positions, None)?;
        let q = match quaternions {
            Some(a) => quats("quaternions", &a, pos.len())?,
            None => vec![crate::math::Quat::identity(); pos.len()],
        };
        let poses: Vec<_> = pos.into_iter().zip(q).collect();
        let w = &mut self.w;
        let found = detach(py, move || {
            w.candidate_overlaps(shape, material, &poses, fraction)
        })?;
        overlaps_dict(py, &found)
    }

    /// Make `axis` (0, 1, 2) periodic on [lo, hi).
    fn set_periodic(&mut self, axis: usize, lo: f64, hi: f64) -> PyResult<()> {
        self.w.set_periodic(axis, lo, hi).map_err(to_py_err)
    }
    /// Make `axis` (0, 1, 2) non-periodic again (undo `set_periodic`).
    fn clear_periodic(&mut self, axis: usize) -> PyResult<()> {
        self.w.clear_periodic(axis).map_err(to_py_err)
    }
    /// Per axis: (lo, hi) if periodic, else None.
    fn periodic(&self) -> Vec<Option<(f64, f64)>> {
        self.w.periodic.axes.to_vec()
    }
    /// Positions with periodic crossings undone, (n, 3).
    #[getter]
    fn unwrapped_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.unwrapped_positions())
    }
    /// Periods crossed per axis, (n, 3).
    #[getter]
    fn images<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<i64>> {
        let flat: Vec<i64> = self
            .w
            .particles
            .image
            .iter()
            .flat_map(|im| im.map(|c| c as i64))
            .collect();
        Array2::from_shape_vec((self.w.particles.len(), 3), flat)
            .expect("n x 3")
            .into_pyarray(py)
    }
    /// Stable particle ids (insertion numbers; kept through removals), (n,).
    #[getter]
    fn ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        self.w.particles.id.to_pyarray(py)
    }

    /// Insert `n` particles at random non-overlapping positions and orientations in `region`.
    /// Returns their indices.
    #[pyo3(signature = (shape, material, n, region, seed = 0, max_attempts = 1000))]
    #[allow(clippy::too_many_arguments)]
    fn insert_random<'py>(
        &mut self,
        py: Python<'py>,
        shape: usize,
        material: usize,
        n: usize,
        region: PyRef<'py, PyRegion>,
        seed: u64,
        max_attempts: u32,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let r = region.r;
        let w = &mut self.w;
        let range = detach(py, move || {
            w.insert_random(shape, material, n, &r, seed, max_attempts)
        })?;
        let v: Vec<i64> = range.map(|i| i as i64).collect();
        Ok(v.to_pyarray(py))
    }

    /// Remove the particles whose centre is inside (`inside`) or outside `region`; returns how
    /// many were removed.
    #[pyo3(signature = (region, inside = true))]
    fn remove_in_region(&mut self, region: PyRef<'_, PyRegion>, inside: bool) -> PyResult<usize> {
        self.w
            .remove_in_region(&region.r, inside)
            .map_err(to_py_err)
    }

    /// Remove the particles with the given (current) indices.
    fn remove_particles(&mut self, ids: PyReadonlyArray1<'_, i64>) -> PyResult<usize> {
        let n = self.w.particles.len();
        let ix = ids
            .as_array()
            .iter()
            .enumerate()
            .map(|(k, &i)| {
                if i < 0 || i as usize >= n {
                    Err(to_py_err(DemError::invalid(
                        "ids",
                        i,
                        &format!(
                            "entry {k} is not a particle id: this world has {}",
                            match n {
                                0 => "no particles yet".to_string(),
                                _ => format!("{n} particle(s), ids 0 to {}", n - 1),
                            }
                        ),
                    )))
                } else {
                    Ok(i as usize)
                }
            })
            .collect::<PyResult<Vec<_>>>()?;
        self.w.remove_particles(&ix).map_err(to_py_err)
    }

    /// Remove particles inside (or outside) `region` automatically every `every` steps.
    #[pyo3(signature = (region, inside = true, every = 1))]
    fn add_removal_rule(
        &mut self,
        region: PyRef<'_, PyRegion>,
        inside: bool,
        every: u64,
    ) -> PyResult<usize> {
        self.w
            .add_removal_rule(RemovalRule {
                region: region.r,
                inside,
                every,
            })
            .map_err(to_py_err)
    }
    fn clear_removal_rules(&mut self) {
        self.w.clear_removal_rules();
    }

    /// The removal log: per event `time`, `mass`, `count`; per removed particle `ids` and
    /// `event` (its row).
    fn removed_log<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let l = &self.w.removal.log;
        let d = PyDict::new(py);
        d.set_item("time", l.time.to_pyarray(py))?;
        d.set_item("mass", l.mass.to_pyarray(py))?;
        d.set_item("count", l.count.to_pyarray(py))?;
        d.set_item("ids", l.ids.to_pyarray(py))?;
        d.set_item("event", l.event.to_pyarray(py))?;
        Ok(d)
    }
    /// Total mass removed so far (kg).
    #[getter]
    fn removed_mass(&self) -> f64 {
        self.w.removal.log.total_mass
    }
    /// Total mass of the particles in the world (kg).
    #[getter]
    fn total_mass(&self) -> f64 {
        self.w.total_mass()
    }
}
