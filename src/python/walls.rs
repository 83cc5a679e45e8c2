//! Wall bindings: boxes, cylinders, cones, meshes; motion, servo, activation, loads.

use super::convert::{rows3, vec3_arg, vec3_array};
use super::errors::to_py_err;
use super::world::PyWorld;
use crate::apparatus::{MeshWall, MotionKey, Servo, Wall, WallMotion};
use crate::error::DemError;
use crate::math::Vec3;
use numpy::{PyArray2, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

fn nonzero(name: &str, v: [f64; 3]) -> PyResult<Vec3> {
    let x = vec3_arg(name, v)?;
    if x.norm() < 1e-300 {
        return Err(to_py_err(DemError::invalid(
            name,
            format!("{v:?}"),
            "must be non-zero",
        )));
    }
    Ok(x)
}

#[pymethods]
impl PyWorld {
    /// The axis-aligned box [lo, hi]; `inside`: particles inside it (else outside a solid box).
    #[pyo3(signature = (lo, hi, material, inside = true))]
    fn add_box(
        &mut self,
        lo: [f64; 3],
        hi: [f64; 3],
        material: usize,
        inside: bool,
    ) -> PyResult<usize> {
        let wall = Wall::cuboid(
            vec3_arg("lo", lo)?,
            vec3_arg("hi", hi)?,
            inside,
            material as u32,
        )
        .map_err(to_py_err)?;
        self.w.add_wall(wall).map_err(to_py_err)
    }

    /// Inner surface of a cylinder from `base_point` along `axis`; ends optionally closed.
    #[pyo3(signature = (base_point, axis, radius, height, material, closed_bottom = false, closed_top = false))]
    #[allow(clippy::too_many_arguments)]
    fn add_cylinder(
        &mut self,
        base_point: [f64; 3],
        axis: [f64; 3],
        radius: f64,
        height: f64,
        material: usize,
        closed_bottom: bool,
        closed_top: bool,
    ) -> PyResult<usize> {
        crate::error::check_positive("radius", radius).map_err(to_py_err)?;
        self.add_cone(
            base_point,
            axis,
            radius,
            radius,
            height,
            material,
            closed_bottom,
            closed_top,
        )
    }

    /// Inner surface of a frustum (a funnel): radius `r_bottom` at `base_point`, `r_top` at
    /// `base_point + height·axis`.
    #[pyo3(signature = (base_point, axis, r_bottom, r_top, height, material, closed_bottom = false, closed_top = false))]
    #[allow(clippy::too_many_arguments)]
    fn add_cone(
        &mut self,
        base_point: [f64; 3],
        axis: [f64; 3],
        r_bottom: f64,
        r_top: f64,
        height: f64,
        material: usize,
        closed_bottom: bool,
        closed_top: bool,
    ) -> PyResult<usize> {
        let wall = Wall::frustum(
            vec3_arg("base_point", base_point)?,
            nonzero("axis", axis)?,
            r_bottom,
            r_top,
            height,
            closed_bottom,
            closed_top,
            material as u32,
        )
        .map_err(to_py_err)?;
        self.w.add_wall(wall).map_err(to_py_err)
    }

    /// A triangle mesh from vertices (n, 3) and triangles (m, 3) of vertex indices.
    fn add_mesh(
        &mut self,
        vertices: PyReadonlyArray2<'_, f64>,
        triangles: PyReadonlyArray2<'_, i64>,
        material: usize,
    ) -> PyResult<usize> {
        let v = rows3("vertices", &vertices, None)?;
        let t = triangles.as_array();
        if t.shape()[1] != 3 {
            return Err(super::convert::bad_shape("triangles", t.shape(), "(m, 3)"));
        }
        let mut tris = Vec::with_capacity(t.shape()[0]);
        for (k, r) in t.rows().into_iter().enumerate() {
            let mut tri = [0u32; 3];
            for c in 0..3 {
                if r[c] < 0 || r[c] as usize >= v.len() {
                    return Err(to_py_err(DemError::invalid(
                        &format!("triangles[{k}]"),
                        format!("{:?}", r.to_vec()),
                        &format!("vertex indices must lie in [0, {})", v.len()),
                    )));
                }
                tri[c] = r[c] as u32;
            }
            tris.push(tri);
        }
        let m = MeshWall::new(v, tris).map_err(to_py_err)?;
        self.w
            .add_wall(Wall::mesh(m, material as u32))
            .map_err(to_py_err)
    }

    /// A triangle mesh from an STL file (binary or ASCII); vertices scaled then offset.
    #[pyo3(signature = (path, material, scale = 1.0, offset = [0.0, 0.0, 0.0]))]
    fn add_mesh_stl(
        &mut self,
        path: &str,
        material: usize,
        scale: f64,
        offset: [f64; 3],
    ) -> PyResult<usize> {
        let m = MeshWall::from_stl(path, scale, vec3_arg("offset", offset)?).map_err(to_py_err)?;
        self.w
            .add_wall(Wall::mesh(m, material as u32))
            .map_err(to_py_err)
    }

    #[getter]
    fn n_walls(&self) -> usize {
        self.w.walls.len()
    }

    /// Prescribe a wall's motion: constant `velocity` and `angular_velocity` (about
    /// `axis_point`, default the wall's reference point), or a `table` (k, 7) of rows
    /// [t, vx, vy, vz, wx, wy, wz], linear between rows and held beyond them.
    #[pyo3(signature = (id, velocity = [0.0, 0.0, 0.0], angular_velocity = [0.0, 0.0, 0.0], axis_point = None, table = None))]
    fn set_wall_motion(
        &mut self,
        id: usize,
        velocity: [f64; 3],
        angular_velocity: [f64; 3],
        axis_point: Option<[f64; 3]>,
        table: Option<PyReadonlyArray2<'_, f64>>,
    ) -> PyResult<()> {
        self.w.check_wall(id).map_err(to_py_err)?;
        let motion = match table {
            None => WallMotion::constant(
                vec3_arg("velocity", velocity)?,
                vec3_arg("angular_velocity", angular_velocity)?,
            ),
            Some(t) => {
                let a = t.as_array();
                if a.shape()[1] != 7 || a.shape()[0] == 0 {
                    return Err(super::convert::bad_shape(
                        "table",
                        a.shape(),
                        "(k >= 1, 7) rows [t, vx, vy, vz, wx, wy, wz]",
                    ));
                }
                let keys = a
                    .rows()
                    .into_iter()
                    .map(|r| MotionKey {
                        time: r[0],
                        velocity: Vec3::new(r[1], r[2], r[3]),
                        omega: Vec3::new(r[4], r[5], r[6]),
                    })
                    .collect();
                WallMotion::table(keys).map_err(to_py_err)?
            }
        };
        let p = match axis_point {
            Some(p) => vec3_arg("axis_point", p)?,
            None => self.w.walls[id].reference_point(),
        };
        self.w.set_wall_motion(id, motion, p).map_err(to_py_err)
    }

    /// Drive the wall along `axis` by a PID controller to hold `target_force` (N), or
    /// `target_stress` (Pa) over `area` (m²): the load is the force component against `axis`.
    #[pyo3(signature = (id, axis, kp, v_max, ki = 0.0, kd = 0.0, target_force = None, target_stress = None, area = None))]
    #[allow(clippy::too_many_arguments)]
    fn set_wall_servo(
        &mut self,
        id: usize,
        axis: [f64; 3],
        kp: f64,
        v_max: f64,
        ki: f64,
        kd: f64,
        target_force: Option<f64>,
        target_stress: Option<f64>,
        area: Option<f64>,
    ) -> PyResult<()> {
        self.w.check_wall(id).map_err(to_py_err)?;
        let f = match (target_force, target_stress, area) {
            (Some(f), None, None) => f,
            (None, Some(s), Some(a)) => {
                crate::error::check_positive("area", a).map_err(to_py_err)?;
                crate::error::check_positive("target_stress", s).map_err(to_py_err)?;
                s * a
            }
            _ => {
                return Err(to_py_err(DemError::invalid(
                    "target_force/target_stress",
                    "an invalid combination",
                    "give target_force, or target_stress with area",
                )))
            }
        };
        let s = Servo::new(vec3_arg("axis", axis)?, f, kp, ki, kd, v_max).map_err(to_py_err)?;
        self.w.set_wall_servo(id, Some(s)).map_err(to_py_err)
    }

    /// Stop the servo of wall `id` (`set_wall_servo`): the wall no longer moves to hold a load.
    fn remove_wall_servo(&mut self, id: usize) -> PyResult<()> {
        self.w.set_wall_servo(id, None).map_err(to_py_err)
    }

    /// Servo state of a wall: load, target, speed, integral (None without a servo).
    fn wall_servo_state<'py>(
        &self,
        py: Python<'py>,
        id: usize,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        self.w.check_wall(id).map_err(to_py_err)?;
        let wall = &self.w.walls[id];
        let Some(s) = wall.servo else {
            return Ok(None);
        };
        let d = PyDict::new(py);
        d.set_item("load", s.load(&wall.force))?;
        d.set_item("target_force", s.target_force)?;
        d.set_item("speed", s.speed)?;
        d.set_item("integral", s.integral)?;
        d.set_item("axis", <[f64; 3]>::from(s.axis))?;
        Ok(Some(d))
    }

    /// Switch a wall on or off now, or at `time` (an orifice opening, a wall removed).
    #[pyo3(signature = (id, active, time = None))]
    fn set_wall_active(&mut self, id: usize, active: bool, time: Option<f64>) -> PyResult<()> {
        self.w.set_wall_active(id, active, time).map_err(to_py_err)
    }

    #[getter]
    fn wall_active(&self) -> Vec<bool> {
        self.w.walls.iter().map(|w| w.active).collect()
    }

    /// Take a wall's torque about this world point (it then moves with the wall).
    fn set_wall_torque_point(&mut self, id: usize, point: [f64; 3]) -> PyResult<()> {
        let p = vec3_arg("point", point)?;
        self.w.set_wall_torque_point(id, p).map_err(to_py_err)
    }

    /// Reference points of the walls at their current poses, (n_walls, 3).
    #[getter]
    fn wall_positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<_> = self.w.walls.iter().map(|w| w.reference_point()).collect();
        vec3_array(py, &v)
    }
    /// Current translation velocities of the walls, (n_walls, 3).
    #[getter]
    fn wall_velocities<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let v: Vec<_> = self.w.walls.iter().map(|w| w.velocity).collect();
        vec3_array(py, &v)
    }
    /// Orientations of the walls as [w, x, y, z], (n_walls, 4).
    #[getter]
    fn wall_quaternions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let q: Vec<_> = self.w.walls.iter().map(|w| w.pose.rotation).collect();
        super::convert::quat_array(py, &q)
    }
}
