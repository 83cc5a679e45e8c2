use crate::dynamics::DofLocks;
use crate::math::{Quat, Vec3};

/// Particle state, structure of arrays. Index = particle id.
#[derive(Clone, Debug, Default)]
pub struct Particles {
    pub pos: Vec<Vec3>,
    pub quat: Vec<Quat>,
    pub vel: Vec<Vec3>,
    pub omega: Vec<Vec3>,
    pub force: Vec<Vec3>,
    pub torque: Vec<Vec3>,
    pub shape: Vec<u32>,
    pub material: Vec<u32>,
    pub mass: Vec<f64>,
    /// Principal moments of inertia (body frame).
    pub inertia: Vec<Vec3>,
    pub locks: Vec<DofLocks>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }
}
