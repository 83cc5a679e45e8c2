//! Particle state as a structure of arrays.

use crate::dynamics::DofLocks;
use crate::math::{Quat, Vec3};

/// Particle state, structure of arrays. Index = particle id.
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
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
    /// Periods crossed per axis (periodic boundaries); unwrapped = pos + image · L.
    pub image: Vec<[i32; 3]>,
    /// Stable id: the particle's insertion number in its world (kept through removals).
    pub id: Vec<u64>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.pos.len()
    }
    pub fn is_empty(&self) -> bool {
        self.pos.is_empty()
    }

    /// Drop the particles where `mask` is true, keeping the order of the others.
    pub(crate) fn retain_mask(&mut self, mask: &[bool]) {
        fn keep<T>(v: &mut Vec<T>, mask: &[bool]) {
            let mut k = 0;
            v.retain(|_| {
                k += 1;
                !mask[k - 1]
            });
        }
        keep(&mut self.pos, mask);
        keep(&mut self.quat, mask);
        keep(&mut self.vel, mask);
        keep(&mut self.omega, mask);
        keep(&mut self.force, mask);
        keep(&mut self.torque, mask);
        keep(&mut self.shape, mask);
        keep(&mut self.material, mask);
        keep(&mut self.mass, mask);
        keep(&mut self.inertia, mask);
        keep(&mut self.locks, mask);
        keep(&mut self.image, mask);
        keep(&mut self.id, mask);
    }

    /// Drop every particle from index `n` on.
    pub(crate) fn truncate(&mut self, n: usize) {
        self.pos.truncate(n);
        self.quat.truncate(n);
        self.vel.truncate(n);
        self.omega.truncate(n);
        self.force.truncate(n);
        self.torque.truncate(n);
        self.shape.truncate(n);
        self.material.truncate(n);
        self.mass.truncate(n);
        self.inertia.truncate(n);
        self.locks.truncate(n);
        self.image.truncate(n);
        self.id.truncate(n);
    }
}
