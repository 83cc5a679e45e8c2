//! The two halves of a velocity-Verlet step for one particle, so that the step loop can run the
//! end of one step and the start of the next in one pass over the particle arrays (the same
//! arithmetic in the same order as two passes: bit-identical).

use super::rotation::{free_rotation, is_isotropic, rotation_quat, DofLocks};
use crate::math::{Quat, Vec3};

/// One particle's state and what drives it, borrowed from the particle arrays.
pub struct VerletBody<'a> {
    pub x: &'a mut Vec3,
    pub q: &'a mut Quat,
    pub v: &'a mut Vec3,
    pub w: &'a mut Vec3,
    pub force: &'a Vec3,
    pub torque: &'a Vec3,
    pub mass: f64,
    pub inertia: &'a Vec3,
    pub locks: DofLocks,
}

#[inline]
fn angular_momentum(q: &Quat, inertia: &Vec3, omega: &Vec3) -> Vec3 {
    q.transform_vector(&q.inverse_transform_vector(omega).component_mul(inertia))
}

#[inline]
fn omega_from_l(q: &Quat, inertia: &Vec3, l: &Vec3) -> Vec3 {
    q.transform_vector(&q.inverse_transform_vector(l).component_div(inertia))
}

impl VerletBody<'_> {
    /// Half kick of the free translational velocities by force and gravity.
    #[inline(always)]
    fn kick_translation(&mut self, g: &Vec3, dt: f64) {
        // One divide, not one per component.
        let inv_m = 1.0 / self.mass;
        for k in 0..3 {
            if !self.locks.translation(k) {
                self.v[k] += (self.force[k] * inv_m + g[k]) * 0.5 * dt;
            }
        }
    }

    /// The start of a step: half kick, drift, and (with rotation) the angular half kick and the
    /// free-body rotation (a body locked in rotation turns at its given ω).
    #[inline(always)]
    pub fn kick_drift<const ROT: bool>(&mut self, g: &Vec3, dt: f64) {
        self.kick_translation(g, dt);
        *self.x += *self.v * dt;
        if ROT {
            if self.locks.rotation() {
                if self.w.norm_squared() > 0.0 {
                    *self.q = Quat::from_scaled_axis(*self.w * dt) * *self.q;
                }
            } else if is_isotropic(self.inertia) {
                // L = I ω: the half kick and the exact turn at constant ω, with no frame change.
                *self.w += self.torque * (0.5 * dt / self.inertia.x);
                *self.q = rotation_quat(&(*self.w * dt)) * *self.q;
            } else {
                let l = angular_momentum(self.q, self.inertia, self.w) + self.torque * (0.5 * dt);
                *self.q = free_rotation(self.q, self.inertia, &l, dt);
                *self.w = omega_from_l(self.q, self.inertia, &l);
            }
        }
    }

    /// The end of a step: the second half kick with the new forces; false if the state is no
    /// longer finite.
    #[inline(always)]
    pub fn kick<const ROT: bool>(&mut self, g: &Vec3, dt: f64) -> bool {
        self.kick_translation(g, dt);
        if ROT && !self.locks.rotation() {
            if is_isotropic(self.inertia) {
                *self.w += self.torque * (0.5 * dt / self.inertia.x);
            } else {
                let l = angular_momentum(self.q, self.inertia, self.w) + self.torque * (0.5 * dt);
                *self.w = omega_from_l(self.q, self.inertia, &l);
            }
        }
        self.x.iter().all(|c| c.is_finite())
            && self.v.iter().all(|c| c.is_finite())
            && self.w.iter().all(|c| c.is_finite())
    }
}
