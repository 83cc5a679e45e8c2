//! The time step: velocity Verlet with the force evaluation in between, parallel over particles
//! (integration) and over candidate pairs (contacts). Forces are reduced onto particles in the
//! fixed order of the sorted contact keys, so results do not depend on the thread count.

use super::broadphase::{candidate_pairs, wall_candidates};
use super::narrow::particle_pair;
use super::narrow_wall::particle_wall;
use super::settings::StepStats;
use super::World;
use crate::dynamics::free_rotation;
use crate::error::{DemError, DemResult};
use crate::math::{Quat, Vec3};
use rayon::prelude::*;

#[inline]
fn angular_momentum(q: &Quat, inertia: &Vec3, omega: &Vec3) -> Vec3 {
    q.transform_vector(&q.inverse_transform_vector(omega).component_mul(inertia))
}

#[inline]
fn omega_from_l(q: &Quat, inertia: &Vec3, l: &Vec3) -> Vec3 {
    q.transform_vector(&q.inverse_transform_vector(l).component_div(inertia))
}

impl World {
    /// Advance `n` steps.
    pub fn step(&mut self, n: u64) -> DemResult<()> {
        if !self.forces_valid {
            self.compute_forces()?;
        }
        for _ in 0..n {
            self.step_once()?;
        }
        Ok(())
    }

    fn step_once(&mut self) -> DemResult<()> {
        let dt = self.dt;
        let g = self.gravity;
        let p = &mut self.particles;
        (
            &mut p.pos,
            &mut p.quat,
            &mut p.vel,
            &mut p.omega,
            (&p.force, &p.torque, &p.mass, &p.inertia, &p.locks),
        )
            .into_par_iter()
            .for_each(|(x, q, v, w, (f, t, m, inertia, locks))| {
                for k in 0..3 {
                    if !locks.translation(k) {
                        v[k] += (f[k] / m + g[k]) * 0.5 * dt;
                    }
                }
                *x += *v * dt;
                if locks.rotation() {
                    if w.norm_squared() > 0.0 {
                        *q = Quat::from_scaled_axis(*w * dt) * *q;
                    }
                } else {
                    let l = angular_momentum(q, inertia, w) + t * (0.5 * dt);
                    *q = free_rotation(q, inertia, &l, dt);
                    *w = omega_from_l(q, inertia, &l);
                }
            });
        self.advance_walls(dt);
        self.compute_forces()?;
        let p = &mut self.particles;
        let bad = (
            &mut p.vel,
            &mut p.omega,
            (
                &p.pos, &p.quat, &p.force, &p.torque, &p.mass, &p.inertia, &p.locks,
            ),
        )
            .into_par_iter()
            .map(|(v, w, (x, q, f, t, m, inertia, locks))| {
                for k in 0..3 {
                    if !locks.translation(k) {
                        v[k] += (f[k] / m + g[k]) * 0.5 * dt;
                    }
                }
                if !locks.rotation() {
                    let l = angular_momentum(q, inertia, w) + t * (0.5 * dt);
                    *w = omega_from_l(q, inertia, &l);
                }
                !(x.iter().all(|c| c.is_finite())
                    && v.iter().all(|c| c.is_finite())
                    && w.iter().all(|c| c.is_finite()))
            })
            .any(|b| b);
        self.time += dt;
        self.steps += 1;
        if bad {
            return Err(DemError::Numerical(format!(
                "non-finite particle state at t = {:.6e} s (step {}); reduce dt (Rayleigh time {:.3e} s)",
                self.time,
                self.steps,
                self.rayleigh_time()
            )));
        }
        Ok(())
    }

    /// Detect contacts and compute all forces and torques at the current state.
    pub fn compute_forces(&mut self) -> DemResult<()> {
        let old = std::mem::take(&mut self.contacts);
        let pairs = candidate_pairs(self);
        let wpairs = wall_candidates(self);
        let this: &World = self;
        let res: Vec<(Vec<super::ContactRecord>, StepStats)> = pairs
            .par_iter()
            .map(|&(i, j)| particle_pair(this, &old, i as usize, j as usize))
            .collect();
        let wres: Vec<Vec<super::ContactRecord>> = wpairs
            .par_iter()
            .map(|&(i, w)| particle_wall(this, &old, i as usize, w as usize))
            .collect();
        let mut stats = StepStats {
            candidate_pairs: pairs.len() + wpairs.len(),
            ..Default::default()
        };
        let mut contacts = Vec::with_capacity(res.iter().map(|r| r.0.len()).sum::<usize>());
        for (c, s) in res {
            contacts.extend(c);
            stats.newton_solves += s.newton_solves;
            stats.newton_iterations += s.newton_iterations;
            stats.newton_max_iterations = stats.newton_max_iterations.max(s.newton_max_iterations);
            stats.newton_fallbacks += s.newton_fallbacks;
        }
        for c in wres {
            contacts.extend(c);
        }
        contacts.sort_unstable_by_key(|c| c.key);
        stats.contacts = contacts.len();
        // Fixed-order reduction.
        let p = &mut self.particles;
        p.force.iter_mut().for_each(|f| *f = Vec3::zeros());
        p.torque.iter_mut().for_each(|t| *t = Vec3::zeros());
        for w in self.walls.iter_mut() {
            w.force = Vec3::zeros();
            w.torque = Vec3::zeros();
        }
        for c in &contacts {
            if !(c.force.iter().all(|x| x.is_finite())) {
                return Err(DemError::Numerical(format!(
                    "non-finite contact force for {:?}",
                    c.key
                )));
            }
            let a = c.key.a as usize;
            p.force[a] -= c.force;
            p.torque[a] -= (c.geom.point - p.pos[a]).cross(&c.force);
            if c.key.is_wall() {
                let w = &mut self.walls[c.key.wall_index()];
                w.force += c.force;
                w.torque += (c.geom.point - w.torque_point_world()).cross(&c.force);
            } else {
                let b = c.key.b as usize;
                p.force[b] += c.force;
                p.torque[b] += (c.geom.point - p.pos[b]).cross(&c.force);
            }
        }
        self.contacts = contacts;
        self.stats = stats;
        self.forces_valid = true;
        Ok(())
    }
}
