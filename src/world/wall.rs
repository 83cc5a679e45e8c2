use crate::math::Vec3;
use parry3d_f64::math::Isometry;
use parry3d_f64::shape::HalfSpace;

/// Wall geometry (parry shapes).
#[derive(Clone, Debug)]
pub enum WallKind {
    /// The half-space behind `point` with unit `normal` pointing into the domain.
    Plane {
        point: Vec3,
        normal: Vec3,
        shape: HalfSpace,
        pose: Isometry<f64>,
    },
}

#[derive(Clone, Debug)]
pub struct Wall {
    pub kind: WallKind,
    pub material: u32,
    /// Total force and torque (about the world origin) the particles exert on the wall.
    pub force: Vec3,
    pub torque: Vec3,
}

impl Wall {
    pub fn plane(point: Vec3, normal: Vec3, material: u32) -> Self {
        let n = nalgebra::Unit::new_normalize(normal);
        Wall {
            kind: WallKind::Plane {
                point,
                normal: n.into_inner(),
                shape: HalfSpace::new(n),
                pose: Isometry::translation(point.x, point.y, point.z),
            },
            material,
            force: Vec3::zeros(),
            torque: Vec3::zeros(),
        }
    }

    /// Signed distance of a point from the wall surface (positive on the domain side).
    pub fn signed_distance(&self, x: &Vec3) -> f64 {
        match &self.kind {
            WallKind::Plane { point, normal, .. } => (x - point).dot(normal),
        }
    }
}
