//! Walls: their kinds (plane, box, frustum, triangle mesh), pose, motion state, and the force
//! and torque the particles put on them.

use super::mesh::MeshWall;
use super::wall_motion::{Servo, WallMotion};
use crate::contact::contact_gauge_frustum::FrustumSide;
use crate::error::{check_finite_vec, check_positive, DemError, DemResult};
use crate::math::{Point3, Quat, Vec3};
use parry3d_f64::math::{Isometry, Translation};
use parry3d_f64::shape::HalfSpace;
use std::sync::Arc;

/// Wall geometry in the wall's local frame (`Wall::pose` maps it to the world).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub enum WallKind {
    /// The half-space behind the local origin with unit local `normal` pointing into the domain.
    Plane { normal: Vec3, shape: HalfSpace },
    /// The box [−half, half]: particles inside it (six inward faces) or outside a solid box.
    Cuboid { half: Vec3, inside: bool },
    /// The inner surface of a frustum about local z from z = 0 (radius r0) to z = height
    /// (radius r1): a cylinder when r0 = r1, a funnel otherwise; ends optionally closed by discs.
    Frustum {
        r0: f64,
        r1: f64,
        height: f64,
        cap_bottom: bool,
        cap_top: bool,
    },
    /// A triangle mesh.
    Mesh(Arc<MeshWall>),
}

#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Wall {
    pub kind: WallKind,
    pub material: u32,
    /// Local → world; advances with the wall's motion every step.
    pub pose: Isometry<f64>,
    pub motion: WallMotion,
    pub servo: Option<Servo>,
    /// World point the angular velocity turns the wall about (moves with its translation).
    pub axis_point: Vec3,
    /// Current translation and angular velocity (used for the contacts' relative velocity).
    pub velocity: Vec3,
    pub omega: Vec3,
    /// An inactive wall has no contacts (an orifice opened, a wall removed).
    pub active: bool,
    /// Scheduled switch: at `time`, set `active` to the flag.
    pub switch: Option<(f64, bool)>,
    /// Point (wall-local, moving with the wall) the torque is taken about.
    pub torque_point: Vec3,
    /// Total force and torque (about `torque_point`) the particles exert on the wall.
    pub force: Vec3,
    pub torque: Vec3,
}

impl Wall {
    fn with(kind: WallKind, pose: Isometry<f64>, material: u32) -> Self {
        let p = pose.translation.vector;
        Wall {
            kind,
            material,
            pose,
            motion: WallMotion::default(),
            servo: None,
            axis_point: p,
            velocity: Vec3::zeros(),
            omega: Vec3::zeros(),
            active: true,
            switch: None,
            torque_point: Vec3::zeros(),
            force: Vec3::zeros(),
            torque: Vec3::zeros(),
        }
    }

    /// A plane through `point` with `normal` pointing into the domain.
    pub fn plane(point: Vec3, normal: Vec3, material: u32) -> Self {
        let n = nalgebra::Unit::new_normalize(normal);
        Self::with(
            WallKind::Plane {
                normal: n.into_inner(),
                shape: HalfSpace::new(n),
            },
            Isometry::translation(point.x, point.y, point.z),
            material,
        )
    }

    /// The axis-aligned box [lo, hi]; `inside`: particles are inside it.
    pub fn cuboid(lo: Vec3, hi: Vec3, inside: bool, material: u32) -> DemResult<Self> {
        check_finite_vec("lo", lo.as_slice())?;
        check_finite_vec("hi", hi.as_slice())?;
        for k in 0..3 {
            if hi[k].is_nan() || lo[k].is_nan() || hi[k] <= lo[k] {
                return Err(DemError::invalid(
                    &format!("hi[{k}]"),
                    hi[k],
                    &format!("must be > lo[{k}] = {}", lo[k]),
                ));
            }
        }
        let c = 0.5 * (lo + hi);
        Ok(Self::with(
            WallKind::Cuboid {
                half: 0.5 * (hi - lo),
                inside,
            },
            Isometry::translation(c.x, c.y, c.z),
            material,
        ))
    }

    /// The inner surface of a frustum with base centre `base`, axis `axis`, radii `r0` at the
    /// base and `r1` at `base + height·axis`.
    #[allow(clippy::too_many_arguments)]
    pub fn frustum(
        base: Vec3,
        axis: Vec3,
        r0: f64,
        r1: f64,
        height: f64,
        cap_bottom: bool,
        cap_top: bool,
        material: u32,
    ) -> DemResult<Self> {
        check_finite_vec("base_point", base.as_slice())?;
        check_finite_vec("axis", axis.as_slice())?;
        if axis.norm() < 1e-300 {
            return Err(DemError::invalid(
                "axis",
                format!("{:?}", axis.as_slice()),
                "must be non-zero",
            ));
        }
        check_positive("height", height)?;
        if !(r0.is_finite() && r0 >= 0.0 && r1.is_finite() && r1 >= 0.0 && r0.max(r1) > 0.0) {
            return Err(DemError::invalid(
                "radius",
                format!("({r0}, {r1})"),
                "radii must be finite, >= 0 and not both 0",
            ));
        }
        let rot = Quat::rotation_between(&Vec3::z(), &axis)
            .unwrap_or_else(|| Quat::from_axis_angle(&Vec3::x_axis(), std::f64::consts::PI));
        Ok(Self::with(
            WallKind::Frustum {
                r0,
                r1,
                height,
                cap_bottom,
                cap_top,
            },
            Isometry::from_parts(Translation::from(base), rot),
            material,
        ))
    }

    /// A triangle mesh whose vertices are given in world coordinates.
    pub fn mesh(mesh: MeshWall, material: u32) -> Self {
        Self::with(
            WallKind::Mesh(Arc::new(mesh)),
            Isometry::identity(),
            material,
        )
    }

    /// The wall's reference point in the world (plane point, box centre, frustum base centre,
    /// mesh origin).
    pub fn reference_point(&self) -> Vec3 {
        self.pose.translation.vector
    }
    /// The world point torques are taken about.
    pub fn torque_point_world(&self) -> Vec3 {
        self.pose
            .transform_point(&Point3::from(self.torque_point))
            .coords
    }

    /// Velocity of the wall's material point at world point `x`.
    #[inline]
    pub fn velocity_at(&self, x: &Vec3) -> Vec3 {
        self.velocity + self.omega.cross(&(x - self.axis_point))
    }

    /// World-frame side of a frustum wall.
    pub fn frustum_side(&self) -> Option<FrustumSide> {
        match &self.kind {
            WallKind::Frustum {
                r0,
                r1,
                height,
                cap_bottom,
                cap_top,
            } => Some(FrustumSide {
                base: self.pose.translation.vector,
                axis: self.pose.rotation * Vec3::z(),
                r0: *r0,
                r1: *r1,
                height: *height,
                rim_bottom: !cap_bottom,
                rim_top: !cap_top,
            }),
            _ => None,
        }
    }

    /// Signed distance of a point from a plane wall (positive on the domain side); for other
    /// kinds, a lower bound of the distance to the surface used by the broad phase.
    pub fn signed_distance(&self, x: &Vec3) -> f64 {
        let xl = self.pose.inverse_transform_point(&Point3::from(*x)).coords;
        match &self.kind {
            WallKind::Plane { normal, .. } => xl.dot(normal),
            WallKind::Cuboid { half, inside: true } => (0..3)
                .map(|k| half[k] - xl[k].abs())
                .fold(f64::INFINITY, f64::min),
            WallKind::Cuboid {
                half,
                inside: false,
            } => {
                let d = xl.abs() - half;
                let out = d.map(|c| c.max(0.0)).norm();
                if out > 0.0 {
                    out
                } else {
                    d.max()
                }
            }
            WallKind::Frustum {
                height,
                cap_bottom,
                cap_top,
                ..
            } => {
                let side = self.frustum_side().expect("frustum");
                let mut d = -side.depth(x);
                let z = xl.z;
                if *cap_bottom {
                    d = d.min(z);
                }
                if *cap_top {
                    d = d.min(height - z);
                }
                // Beyond an open end the side still bounds the distance from below.
                d.max(-z).max(z - height)
            }
            WallKind::Mesh(m) => {
                let a = &m.local_aabb;
                let d = (a.mins.coords - xl).sup(&(xl - a.maxs.coords));
                d.map(|c| c.max(0.0)).norm()
            }
        }
    }

    /// Can a particle with bounding radius `r` at `x` touch the wall?
    /// Not moving now and not about to: no velocity, no servo, no scheduled switch.
    pub fn is_static(&self) -> bool {
        self.velocity == Vec3::zeros()
            && self.omega == Vec3::zeros()
            && self.servo.is_none()
            && self.switch.is_none()
            && self.motion.is_still()
    }

    #[inline]
    pub fn may_touch(&self, x: &Vec3, r: f64) -> bool {
        self.active && self.signed_distance(x) < r
    }

    /// Advance the pose by one step of length `dt` starting at time `t`: the servo (if any)
    /// updates from the last wall force, the motion table is read at mid-step.
    pub fn advance(&mut self, t: f64, dt: f64) {
        if let Some((ts, on)) = self.switch {
            if t + dt >= ts {
                self.active = on;
                self.switch = None;
            }
        }
        let (mut v, om) = self.motion.rates(t + 0.5 * dt);
        if let Some(s) = self.servo.as_mut() {
            v += s.axis * s.update(&self.force, dt);
        }
        self.velocity = v;
        self.omega = om;
        let dx = v * dt;
        self.pose.translation.vector += dx;
        self.axis_point += dx;
        if om.norm_squared() > 0.0 {
            let r = Quat::from_scaled_axis(om * dt);
            let p = self.axis_point;
            let x = self.pose.translation.vector;
            self.pose =
                Isometry::from_parts(Translation::from(p + r * (x - p)), r * self.pose.rotation);
        }
    }
}
