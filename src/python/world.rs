//! The `World` class: owns the engine state; Python reads and sets it in bulk as numpy arrays.

use super::convert::{quat_array, quats, rows3, vec3_arg, vec3_array};
use super::errors::{detach, to_py_err};
use super::shapes::extract_shape;
use crate::apparatus::Wall;
use crate::contact::CurvatureMode;
use crate::dynamics::DofLocks;
use crate::error::DemError;
use crate::force::MsRule;
use crate::material::{Material, PairSpec};
use crate::world::time_step::TimeStepPolicy;
use crate::world::{Effects, Rolling, Tangential, World};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2, ToPyArray};
use pyo3::prelude::*;
use pyo3::types::PyDict;

#[pyclass(name = "World", module = "dem_shapes._core", subclass)]
pub struct PyWorld {
    pub(crate) w: World,
}

fn check_ids(w: &World, name: &str, a: &PyReadonlyArray1<'_, i64>) -> PyResult<Vec<usize>> {
    let n = w.particles.len();
    a.as_array()
        .iter()
        .enumerate()
        .map(|(k, &i)| {
            if i < 0 || i as usize >= n {
                Err(to_py_err(DemError::invalid(
                    name,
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
        .collect()
}

#[pymethods]
impl PyWorld {
    #[new]
    #[pyo3(
        signature = (dt, gravity = [0.0, 0.0, 0.0], time_step = "warn"),
        text_signature = "(dt, gravity=(0.0, 0.0, 0.0), time_step='warn')"
    )]
    fn new(dt: f64, gravity: [f64; 3], time_step: &str) -> PyResult<Self> {
        let g = vec3_arg("gravity", gravity)?;
        let mut w = World::new(dt, g).map_err(to_py_err)?;
        let policy = TimeStepPolicy::from_name(time_step).map_err(to_py_err)?;
        w.time_step_mut().set_policy(policy).map_err(to_py_err)?;
        Ok(PyWorld { w })
    }

    #[getter]
    fn dt(&self) -> f64 {
        self.w.dt()
    }
    #[setter]
    fn set_dt(&mut self, dt: f64) -> PyResult<()> {
        self.w.set_dt(dt).map_err(to_py_err)
    }
    #[getter]
    fn time(&self) -> f64 {
        self.w.time
    }
    #[getter]
    fn steps(&self) -> u64 {
        self.w.steps
    }
    #[getter]
    fn n_particles(&self) -> usize {
        self.w.particles.len()
    }
    #[getter]
    fn gravity(&self) -> [f64; 3] {
        self.w.gravity.into()
    }

    /// Add a material; give either `young` or `shear_modulus`. Returns its id.
    #[pyo3(signature = (density, poisson, young = None, shear_modulus = None))]
    fn add_material(
        &mut self,
        density: f64,
        poisson: f64,
        young: Option<f64>,
        shear_modulus: Option<f64>,
    ) -> PyResult<usize> {
        let m = match (young, shear_modulus) {
            (Some(y), None) => Material::new(density, y, poisson),
            (None, Some(g)) => Material::from_shear(density, g, poisson),
            _ => Err(DemError::invalid(
                "young/shear_modulus",
                "both or neither",
                "give exactly one of young, shear_modulus",
            )),
        }
        .map_err(to_py_err)?;
        Ok(self.w.add_material(m))
    }

    /// Restitution, sliding friction and rolling friction of a material pair.
    #[pyo3(signature = (material_a, material_b, restitution, friction, rolling_friction = 0.0))]
    fn set_pair(
        &mut self,
        material_a: usize,
        material_b: usize,
        restitution: f64,
        friction: f64,
        rolling_friction: f64,
    ) -> PyResult<()> {
        let spec = PairSpec::new(restitution, friction)
            .and_then(|s| s.with_rolling(rolling_friction))
            .map_err(to_py_err)?;
        self.w
            .set_pair(material_a, material_b, spec)
            .map_err(to_py_err)
    }

    /// Choose the physics of the scene: `tangential` "history" | "no_history" | "none";
    /// `rolling` "none" | "cdt" | "epsd" (with `rolling_damping` η_r) | "cdt_liggghts" (the CDT
    /// in LIGGGHTS's form, for side-by-side runs); `rotation` False locks
    /// rotation everywhere (no torque work at all).
    #[pyo3(signature = (tangential = "history", rolling = "none", rolling_damping = 0.3, rotation = true))]
    fn set_effects(
        &mut self,
        tangential: &str,
        rolling: &str,
        rolling_damping: f64,
        rotation: bool,
    ) -> PyResult<()> {
        let t = match tangential {
            "history" => Tangential::History,
            "history_liggghts" => Tangential::HistoryLiggghts,
            "no_history" => Tangential::NoHistory,
            "none" => Tangential::None,
            _ => {
                return Err(to_py_err(DemError::invalid(
                    "tangential",
                    tangential,
                    "must be 'history', 'no_history', 'none' or 'history_liggghts'",
                )))
            }
        };
        let r = match rolling {
            "none" => Rolling::None,
            "cdt" => Rolling::Cdt,
            "cdt_liggghts" => Rolling::CdtLiggghts,
            "epsd" => Rolling::Epsd {
                damping: rolling_damping,
            },
            _ => {
                return Err(to_py_err(DemError::invalid(
                    "rolling",
                    rolling,
                    "must be 'none', 'cdt', 'epsd' or 'cdt_liggghts'",
                )))
            }
        };
        self.w
            .set_effects(Effects {
                tangential: t,
                rolling: r,
                rotation,
            })
            .map_err(to_py_err)
    }

    /// The scene's effects as a dict (recorded in every run's config).
    fn effects<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = &self.w.effects;
        let d = PyDict::new(py);
        let g = self.w.gravity;
        if g.norm() > 0.0 {
            d.set_item("gravity", <[f64; 3]>::from(g))?;
        } else {
            d.set_item("gravity", py.None())?;
        }
        let t = match e.tangential {
            Tangential::History => "history",
            Tangential::HistoryLiggghts => "history_liggghts",
            Tangential::NoHistory => "no_history",
            Tangential::None => "none",
        };
        d.set_item("tangential", t)?;
        match e.rolling {
            Rolling::None => d.set_item("rolling", "none")?,
            Rolling::Cdt => d.set_item("rolling", "cdt")?,
            Rolling::CdtLiggghts => d.set_item("rolling", "cdt_liggghts")?,
            Rolling::Epsd { damping } => {
                d.set_item("rolling", "epsd")?;
                d.set_item("rolling_damping", damping)?;
            }
        }
        d.set_item("rotation", e.rotation)?;
        d.set_item("ms_rule", self.ms_rule())?;
        Ok(d)
    }

    /// Largest sliding and rolling friction set on any material pair (for effect checks).
    fn max_pair_friction(&self) -> (f64, f64) {
        let m = &self.w.materials;
        let n = m.len();
        let mut mu: f64 = 0.0;
        for a in 0..n {
            for b in 0..n {
                mu = mu.max(m.params(a, b).friction);
            }
        }
        (mu, m.max_rolling_friction())
    }

    /// Number of stored tangential and rolling springs (zero for models without history).
    fn history_sizes(&self) -> (usize, usize) {
        (
            self.w.history.tangential().len(),
            self.w.history.rolling().len(),
        )
    }

    /// Register a shape (`Sphere`, `Superquadric` or `MultiSphere`) for particles to use;
    /// returns its shape id (0, 1, … in the order added), the `shape` of `add_particles`.
    fn add_shape(&mut self, shape: &Bound<'_, PyAny>) -> PyResult<usize> {
        Ok(self.w.add_shape(extract_shape(shape)?))
    }

    /// Add particles of one shape and material. Returns their ids.
    #[pyo3(signature = (shape, material, positions, quaternions = None, velocities = None, angular_velocities = None))]
    #[allow(clippy::too_many_arguments)]
    fn add_particles<'py>(
        &mut self,
        py: Python<'py>,
        shape: usize,
        material: usize,
        positions: PyReadonlyArray2<'py, f64>,
        quaternions: Option<PyReadonlyArray2<'py, f64>>,
        velocities: Option<PyReadonlyArray2<'py, f64>>,
        angular_velocities: Option<PyReadonlyArray2<'py, f64>>,
    ) -> PyResult<Bound<'py, PyArray1<i64>>> {
        let pos = rows3("positions", &positions, None)?;
        let n = pos.len();
        let q = match quaternions {
            Some(a) => quats("quaternions", &a, n)?,
            None => vec![crate::math::Quat::identity(); n],
        };
        let v = match velocities {
            Some(a) => rows3("velocities", &a, Some(n))?,
            None => vec![crate::math::Vec3::zeros(); n],
        };
        let om = match angular_velocities {
            Some(a) => rows3("angular_velocities", &a, Some(n))?,
            None => vec![crate::math::Vec3::zeros(); n],
        };
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            out.push(
                self.w
                    .add_particle(shape, material, pos[k], q[k], v[k], om[k])
                    .map_err(to_py_err)? as i64,
            );
        }
        Ok(out.to_pyarray(py))
    }

    /// A plane wall through `point` with `normal` pointing into the domain. Returns its id.
    fn add_plane(&mut self, point: [f64; 3], normal: [f64; 3], material: usize) -> PyResult<usize> {
        let p = vec3_arg("point", point)?;
        let n = vec3_arg("normal", normal)?;
        if n.norm() < 1e-300 {
            return Err(to_py_err(DemError::invalid(
                "normal",
                format!("{normal:?}"),
                "must be non-zero",
            )));
        }
        self.w
            .add_wall(Wall::plane(p, n, material as u32))
            .map_err(to_py_err)
    }

    /// Lock degrees of freedom: `translation` flags per world axis, `rotation` for all rotation.
    /// A locked component keeps its current velocity (prescribed motion).
    #[pyo3(signature = (ids, translation = [false, false, false], rotation = false))]
    fn set_locks(
        &mut self,
        ids: PyReadonlyArray1<'_, i64>,
        translation: [bool; 3],
        rotation: bool,
    ) -> PyResult<()> {
        let mut bits = 0u8;
        for (k, t) in translation.iter().enumerate() {
            if *t {
                bits |= 1 << k;
            }
        }
        if rotation {
            bits |= DofLocks::ROT;
        }
        for i in check_ids(&self.w, "ids", &ids)? {
            self.w.set_locks(i, DofLocks(bits)).map_err(to_py_err)?;
        }
        Ok(())
    }

    /// Advance `n` steps with the GIL released.
    fn step(&mut self, py: Python<'_>, n: u64) -> PyResult<()> {
        let w = &mut self.w;
        detach(py, move || w.step(n))
    }

    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.particles.pos)
    }
    #[getter]
    fn velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.particles.vel)
    }
    #[getter]
    fn angular_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.particles.omega)
    }
    #[getter]
    fn forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.particles.force)
    }
    #[getter]
    fn torques<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.particles.torque)
    }
    /// Orientations as [w, x, y, z].
    #[getter]
    fn quaternions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        quat_array(py, &self.w.particles.quat)
    }
    #[getter]
    fn masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.w.particles.mass.to_pyarray(py)
    }
    #[getter]
    fn principal_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        vec3_array(py, &self.w.particles.inertia)
    }
    #[getter]
    fn shape_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u32>> {
        self.w.particles.shape.to_pyarray(py)
    }

    /// Set the centres (k, 3) of the particles `ids` (k,), in m; contact history is kept.
    fn set_positions(
        &mut self,
        ids: PyReadonlyArray1<'_, i64>,
        values: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let ix = check_ids(&self.w, "ids", &ids)?;
        let v = rows3("positions", &values, Some(ix.len()))?;
        for (k, i) in ix.into_iter().enumerate() {
            self.w.particles.pos[i] = v[k];
        }
        self.w.invalidate();
        Ok(())
    }
    /// Set the translational velocities (k, 3) of the particles `ids` (k,), in m/s.
    fn set_velocities(
        &mut self,
        ids: PyReadonlyArray1<'_, i64>,
        values: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let ix = check_ids(&self.w, "ids", &ids)?;
        let v = rows3("velocities", &values, Some(ix.len()))?;
        for (k, i) in ix.into_iter().enumerate() {
            self.w.particles.vel[i] = v[k];
        }
        self.w.invalidate();
        Ok(())
    }
    fn set_angular_velocities(
        &mut self,
        ids: PyReadonlyArray1<'_, i64>,
        values: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let ix = check_ids(&self.w, "ids", &ids)?;
        let v = rows3("angular_velocities", &values, Some(ix.len()))?;
        for (k, i) in ix.into_iter().enumerate() {
            self.w.particles.omega[i] = v[k];
        }
        self.w.invalidate();
        Ok(())
    }
    fn set_quaternions(
        &mut self,
        ids: PyReadonlyArray1<'_, i64>,
        values: PyReadonlyArray2<'_, f64>,
    ) -> PyResult<()> {
        let ix = check_ids(&self.w, "ids", &ids)?;
        let q = quats("quaternions", &values, ix.len())?;
        for (k, i) in ix.into_iter().enumerate() {
            self.w.particles.quat[i] = q[k];
        }
        self.w.invalidate();
        Ok(())
    }

    /// "standard" (sum of sub-contact forces) or "advanced" (divided by their number).
    #[setter]
    fn set_ms_rule(&mut self, rule: &str) -> PyResult<()> {
        self.w.settings.ms_rule = match rule {
            "standard" => MsRule::Standard,
            "advanced" => MsRule::Advanced,
            _ => {
                return Err(to_py_err(DemError::invalid(
                    "ms_rule",
                    rule,
                    "must be 'standard' or 'advanced'",
                )))
            }
        };
        self.w.invalidate();
        Ok(())
    }
    #[getter]
    fn ms_rule(&self) -> &'static str {
        match self.w.settings.ms_rule {
            MsRule::Standard => "standard",
            MsRule::Advanced => "advanced",
        }
    }

    /// SQ contact radius: `mode` "mean" or "gaussian"; `limit_factor` ≥ 0 caps it at
    /// limit_factor × the volume-equivalent radius (0: use that radius).
    fn set_curvature(&mut self, mode: &str, limit_factor: f64) -> PyResult<()> {
        let m = match mode {
            "mean" => CurvatureMode::Mean,
            "gaussian" => CurvatureMode::Gaussian,
            _ => {
                return Err(to_py_err(DemError::invalid(
                    "mode",
                    mode,
                    "must be 'mean' or 'gaussian'",
                )))
            }
        };
        crate::error::check_range("limit_factor", limit_factor, 0.0, 1e6).map_err(to_py_err)?;
        self.w.settings.curvature.mode = m;
        self.w.settings.curvature.limit_factor = limit_factor;
        self.w.invalidate();
        Ok(())
    }

    /// Newton settings of the SQ midway-point solve.
    #[pyo3(signature = (tolerance, max_iterations = 60))]
    fn set_newton(&mut self, tolerance: f64, max_iterations: u32) -> PyResult<()> {
        crate::error::check_range("tolerance", tolerance, 1e-15, 1e-2).map_err(to_py_err)?;
        if !(1..=10_000).contains(&max_iterations) {
            return Err(to_py_err(DemError::invalid(
                "max_iterations",
                max_iterations,
                "must lie in [1, 10000]",
            )));
        }
        self.w.settings.midway.tolerance = tolerance;
        self.w.settings.midway.max_iterations = max_iterations;
        Ok(())
    }

    /// How a contact that persists from the last step is solved: "tracked" (the default: last
    /// step's midway point corrected by one Newton step, accepted when the scaled residual is
    /// ≤ `tolerance`, else the full solve) or "midway" (the full solve to the Newton tolerance
    /// every step, the reference). Not part of a checkpoint: `load_checkpoint` keeps this
    /// world's method.
    #[pyo3(signature = (method, tolerance = crate::contact::TRACKED_TOLERANCE))]
    fn set_contact_method(&mut self, method: &str, tolerance: f64) -> PyResult<()> {
        self.w.settings.midway.method =
            crate::contact::ContactMethod::from_name(method, tolerance).map_err(to_py_err)?;
        Ok(())
    }

    /// The effective configuration of the contact model, for run records.
    fn config<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        let s = &self.w.settings;
        d.set_item("dt", self.w.dt())?;
        d.set_item("gravity", <[f64; 3]>::from(self.w.gravity))?;
        d.set_item("ms_rule", self.ms_rule())?;
        d.set_item(
            "curvature_mode",
            match s.curvature.mode {
                CurvatureMode::Mean => "mean",
                CurvatureMode::Gaussian => "gaussian",
            },
        )?;
        d.set_item("curvature_limit_factor", s.curvature.limit_factor)?;
        d.set_item("newton_tolerance", s.midway.tolerance)?;
        d.set_item("newton_max_iterations", s.midway.max_iterations)?;
        d.set_item("contact_method", s.midway.method.name())?;
        if let crate::contact::ContactMethod::Tracked { tolerance } = s.midway.method {
            d.set_item("tracked_tolerance", tolerance)?;
        }
        Ok(d)
    }

    /// The live contacts as arrays: `i`, `j` (−1 for a wall), `wall` (−1 for a particle),
    /// `sub_i`, `sub_j` (MS sub-sphere ids), `point`, `normal` (from i towards j or the wall),
    /// `overlap`, `force` (on particle i), `iterations` (SQ Newton), `fallback`.
    fn contacts<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let c = &self.w.contacts;
        let d = PyDict::new(py);
        let i: Vec<i64> = c.iter().map(|r| r.key.a as i64).collect();
        let j: Vec<i64> = c
            .iter()
            .map(|r| if r.key.is_wall() { -1 } else { r.key.b as i64 })
            .collect();
        let wall: Vec<i64> = c
            .iter()
            .map(|r| {
                if r.key.is_wall() {
                    r.key.wall_index() as i64
                } else {
                    -1
                }
            })
            .collect();
        let sa: Vec<i64> = c.iter().map(|r| r.key.sub_a as i64).collect();
        let sb: Vec<i64> = c.iter().map(|r| r.key.sub_b as i64).collect();
        let pt: Vec<_> = c.iter().map(|r| r.geom.point).collect();
        let nrm: Vec<_> = c.iter().map(|r| r.geom.normal).collect();
        let f: Vec<_> = c.iter().map(|r| -r.force).collect();
        let ov: Vec<f64> = c.iter().map(|r| r.geom.overlap).collect();
        let it: Vec<u32> = c.iter().map(|r| r.iterations).collect();
        let fb: Vec<bool> = c.iter().map(|r| r.fallback).collect();
        let has_hist = self.w.effects.tangential_history();
        let springs = self.w.history.tangential().to_vec();
        let hist: Vec<_> = c
            .iter()
            .map(|r| crate::contact::find_history(&springs, &r.key).unwrap_or_default())
            .collect();
        d.set_item("i", i.to_pyarray(py))?;
        d.set_item("j", j.to_pyarray(py))?;
        d.set_item("wall", wall.to_pyarray(py))?;
        d.set_item("sub_i", sa.to_pyarray(py))?;
        d.set_item("sub_j", sb.to_pyarray(py))?;
        d.set_item("point", vec3_array(py, &pt))?;
        d.set_item("normal", vec3_array(py, &nrm))?;
        d.set_item("overlap", ov.to_pyarray(py))?;
        d.set_item("force", vec3_array(py, &f))?;
        if has_hist {
            d.set_item("tangential_history", vec3_array(py, &hist))?;
        }
        d.set_item("iterations", it.to_pyarray(py))?;
        d.set_item("fallback", fb.to_pyarray(py))?;
        Ok(d)
    }

    /// Total force the particles exert on each wall, (n_walls, 3).
    #[getter]
    fn wall_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<_> = self.w.walls.iter().map(|w| w.force).collect();
        vec3_array(py, &v)
    }
    /// Total torque the particles exert on each wall, about its torque point (default: the
    /// wall's reference point), (n_walls, 3).
    #[getter]
    fn wall_torques<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<_> = self.w.walls.iter().map(|w| w.torque).collect();
        vec3_array(py, &v)
    }

    /// Counters of the last force evaluation.
    fn stats<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = &self.w.stats;
        let d = PyDict::new(py);
        d.set_item("candidate_pairs", s.candidate_pairs)?;
        d.set_item("contacts", s.contacts)?;
        d.set_item("newton_solves", s.newton_solves)?;
        d.set_item("newton_iterations", s.newton_iterations)?;
        d.set_item("newton_max_iterations", s.newton_max_iterations)?;
        d.set_item("newton_fallbacks", s.newton_fallbacks)?;
        d.set_item("tracked_short_paths", s.tracked_short_paths)?;
        d.set_item("separation_budget_skips", s.separation_budget_skips)?;
        d.set_item("separation_support_tests", s.separation_support_tests)?;
        Ok(d)
    }

    /// Smallest Rayleigh time of the particles (s).
    fn rayleigh_time(&self) -> f64 {
        self.w.rayleigh_time()
    }
    /// Total kinetic energy of the particles, translational + rotational (J).
    fn kinetic_energy(&self) -> f64 {
        self.w.kinetic_energy()
    }
    /// The linearised packing at the last force evaluation: the largest damping rate λ_C
    /// (1/s), the largest squared frequency λ_K (1/s²) and the time-step limit they allow (s).
    fn stability_limit<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let s = self.w.stability_limit();
        let d = PyDict::new(py);
        d.set_item("damping_rate", s.damping_rate)?;
        d.set_item("stiffness_rate", s.stiffness_rate)?;
        d.set_item("dt_limit", s.dt_limit)?;
        Ok(d)
    }
    /// Recompute contacts and forces at the current state without stepping.
    fn compute_forces(&mut self, py: Python<'_>) -> PyResult<()> {
        let w = &mut self.w;
        detach(py, move || w.compute_forces())
    }
    /// Write the whole state to `path` (atomically); see `World.load_checkpoint`.
    fn save_checkpoint(&self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let w = &self.w;
        detach(py, move || w.save_checkpoint(&path))
    }
    /// Replace this world's whole state by the checkpoint at `path`. The file is read and
    /// checked completely first: a missing, truncated or corrupt file raises `CheckpointError`
    /// and leaves the world as it was.
    fn load_checkpoint(&mut self, py: Python<'_>, path: std::path::PathBuf) -> PyResult<()> {
        let mut loaded = detach(py, move || World::load_checkpoint(&path))?;
        // The policy is how this world is driven, not part of the saved state: it stays, and
        // the record of checks starts afresh at the loaded step.
        let policy = self.w.time_step().policy();
        loaded.settings.midway.method = self.w.settings.midway.method;
        let steps = loaded.steps;
        let ts = loaded.time_step_mut();
        ts.set_policy(policy).map_err(to_py_err)?;
        ts.reset_record(steps);
        self.w = loaded;
        Ok(())
    }
    /// The time-step policy: "fixed" (dt as given, nothing checked), "warn" (the default: a
    /// dt above 20 % of the Rayleigh time, or above the contacts' stability limit checked every
    /// 1000 steps, gives a `TimeStepWarning`), "refuse" (the same checks refuse the step with
    /// `InvalidParameterError`, parameter "dt") or "adaptive" (dt is the largest step: it starts
    /// at 0.9 x 20 % of the Rayleigh time at most, and is lowered to 0.7 x the limit whenever a
    /// check finds it above 0.9 x the limit; never raised).
    #[getter]
    fn time_step(&self) -> &'static str {
        self.w.time_step().policy().name()
    }
    #[setter]
    fn set_time_step(&mut self, policy: &str) -> PyResult<()> {
        let p = TimeStepPolicy::from_name(policy).map_err(to_py_err)?;
        self.w.time_step_mut().set_policy(p).map_err(to_py_err)
    }
    /// The record of the stability-limit checks: `last_check` ((world step, dt, limit) or
    /// None), `ratio_max` (the largest dt / limit since world step `ratio_since`; NaN: no check
    /// yet) and `changes` ((time, new dt) of each lowering by the adaptive policy, shape (k, 2)).
    fn time_step_record<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = self.w.time_step();
        let d = PyDict::new(py);
        d.set_item(
            "last_check",
            t.last_check().map(|c| (c.step, c.dt, c.limit)),
        )?;
        d.set_item("ratio_max", t.ratio_max())?;
        d.set_item("ratio_since", t.ratio_since())?;
        let flat: Vec<f64> = t.changes().iter().flat_map(|&(a, b)| [a, b]).collect();
        let k = flat.len() / 2;
        d.set_item("changes", PyArray1::from_vec(py, flat).reshape([k, 2])?)?;
        Ok(d)
    }
    /// Start the record of checks afresh from world step `since` (a resumed scene merges the
    /// record it saved with the one from here on).
    fn reset_time_step_record(&mut self, since: u64) {
        self.w.time_step_mut().reset_record(since);
    }
    /// The messages of the checks' findings since the last call (`World.step` turns each into
    /// a `TimeStepWarning`).
    fn take_time_step_notices(&mut self) -> Vec<String> {
        self.w
            .time_step_mut()
            .take_notices()
            .iter()
            .map(|n| n.to_string())
            .collect()
    }
    /// The contacts' stability limit now (`dt_limit`), recorded as a check and acted on by the
    /// time-step policy (reported, refused or adapted to), as `step` does every 1000 steps.
    fn check_stability_limit(&mut self) -> PyResult<f64> {
        self.w.check_stability_limit().map_err(to_py_err)
    }
}
