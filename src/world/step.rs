//! The time step: velocity Verlet with the force evaluation in between, parallel over particles
//! (integration) and over candidate pairs (contacts). Forces are reduced onto particles in the
//! fixed order of the sorted contact keys, so results do not depend on the thread count.

use super::broadphase::{candidate_pairs, wall_candidates};
use super::contacts::{ContactRecord, HistoryStore};
use super::effects::{Rolling, Tangential};
use super::kernel::{
    CdtRolling, EpsdRolling, NewHistory, NoRolling, NoTangential, RollingModel, SpringTangential,
    TangentialModel, ViscousTangential,
};
use super::narrow::{particle_pair, particle_wall};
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
            if self.effects.rotation {
                self.step_once::<true>()?;
            } else {
                self.step_once::<false>()?;
            }
        }
        Ok(())
    }

    fn step_once<const ROT: bool>(&mut self) -> DemResult<()> {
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
                if ROT {
                    if locks.rotation() {
                        if w.norm_squared() > 0.0 {
                            *q = Quat::from_scaled_axis(*w * dt) * *q;
                        }
                    } else {
                        let l = angular_momentum(q, inertia, w) + t * (0.5 * dt);
                        *q = free_rotation(q, inertia, &l, dt);
                        *w = omega_from_l(q, inertia, &l);
                    }
                }
            });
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
                if ROT && !locks.rotation() {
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

    /// Detect contacts and compute all forces and torques at the current state, with the kernel
    /// specialised to the scene's effects.
    pub fn compute_forces(&mut self) -> DemResult<()> {
        macro_rules! with_rot {
            ($t:ty, $r:expr) => {
                if self.effects.rotation {
                    self.compute_forces_with::<$t, _, true>(&$r)
                } else {
                    self.compute_forces_with::<$t, _, false>(&$r)
                }
            };
        }
        macro_rules! with_rolling {
            ($t:ty) => {
                match self.effects.rolling {
                    Rolling::None => with_rot!($t, NoRolling),
                    Rolling::Cdt => with_rot!($t, CdtRolling),
                    Rolling::Epsd { damping } => with_rot!($t, EpsdRolling { damping }),
                }
            };
        }
        match self.effects.tangential {
            Tangential::None => with_rolling!(NoTangential),
            Tangential::NoHistory => with_rolling!(ViscousTangential),
            Tangential::History => with_rolling!(SpringTangential),
        }
    }

    fn compute_forces_with<T: TangentialModel, R: RollingModel, const ROT: bool>(
        &mut self,
        rolling: &R,
    ) -> DemResult<()> {
        let old = std::mem::take(&mut self.contacts);
        let old_hist = std::mem::take(&mut self.history);
        let pairs = candidate_pairs(self);
        let wpairs = wall_candidates(self);
        let this: &World = self;
        let res: Vec<(Vec<ContactRecord>, NewHistory, StepStats)> = pairs
            .par_iter()
            .map(|&(i, j)| {
                particle_pair::<T, R, ROT>(this, &old, &old_hist, rolling, i as usize, j as usize)
            })
            .collect();
        let wres: Vec<(Vec<ContactRecord>, NewHistory)> = wpairs
            .par_iter()
            .map(|&(i, w)| {
                particle_wall::<T, R, ROT>(this, &old_hist, rolling, i as usize, w as usize)
            })
            .collect();
        let mut stats = StepStats {
            candidate_pairs: pairs.len() + wpairs.len(),
            ..Default::default()
        };
        let mut contacts = Vec::with_capacity(res.iter().map(|r| r.0.len()).sum::<usize>());
        let mut hist = HistoryStore::default();
        for (c, h, s) in res {
            contacts.extend(c);
            hist.tangential.extend(h.tangential);
            hist.rolling.extend(h.rolling);
            stats.newton_solves += s.newton_solves;
            stats.newton_iterations += s.newton_iterations;
            stats.newton_max_iterations = stats.newton_max_iterations.max(s.newton_max_iterations);
            stats.newton_fallbacks += s.newton_fallbacks;
        }
        for (c, h) in wres {
            contacts.extend(c);
            hist.tangential.extend(h.tangential);
            hist.rolling.extend(h.rolling);
        }
        contacts.sort_unstable_by_key(|c| c.key);
        hist.tangential.sort_unstable_by_key(|h| h.0);
        hist.rolling.sort_unstable_by_key(|h| h.0);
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
            if !(c.force.iter().all(|x| x.is_finite()) && c.couple.iter().all(|x| x.is_finite())) {
                return Err(DemError::Numerical(format!(
                    "non-finite contact force for {:?}",
                    c.key
                )));
            }
            let a = c.key.a as usize;
            p.force[a] -= c.force;
            if ROT {
                p.torque[a] += c.couple - (c.geom.point - p.pos[a]).cross(&c.force);
            }
            if c.key.is_wall() {
                let w = &mut self.walls[c.key.wall_index()];
                w.force += c.force;
                w.torque += c.geom.point.cross(&c.force) - c.couple;
            } else {
                let b = c.key.b as usize;
                p.force[b] += c.force;
                if ROT {
                    p.torque[b] += (c.geom.point - p.pos[b]).cross(&c.force) - c.couple;
                }
            }
        }
        self.contacts = contacts;
        self.history = hist;
        self.stats = stats;
        self.forces_valid = true;
        Ok(())
    }
}
