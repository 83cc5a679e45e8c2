//! The time step: velocity Verlet with the force evaluation in between, parallel over particles
//! (integration) and over candidate pairs (contacts). Forces are reduced onto particles in the
//! fixed order of the sorted contact keys, so results do not depend on the thread count.

use super::contacts::{ContactKey, ContactRecord, HistoryStore};
use super::effects::{Rolling, Tangential};
use super::kernel::{
    CdtRolling, EpsdRolling, NoRolling, NoTangential, Out, RollingModel, SpringTangential,
    TangentialModel, ViscousTangential,
};
use super::narrow::particle_pair;
use super::narrow_sep::SepOut;
use super::narrow_wall::particle_wall;
use super::reduce::reduce_forces;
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
    ///
    /// The whole loop runs on a worker of rayon's pool: a parallel loop started from outside the
    /// pool (the Python thread) hands its work over and blocks on a latch, a cross-thread
    /// wake-up per loop that cost ~50 µs a step, more than a few-particle scene's whole work.
    pub fn step(&mut self, n: u64) -> DemResult<()> {
        if rayon::current_thread_index().is_none() {
            return rayon::scope(|_| self.step(n));
        }
        if !self.forces_valid {
            self.compute_forces()?;
        }
        for _ in 0..n {
            if self.effects.rotation {
                self.step_once::<true>()?;
            } else {
                self.step_once::<false>()?;
            }
            if !self.removal.rules.is_empty() {
                self.apply_removal_rules();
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
            .with_min_len(PARTICLES_PER_TASK)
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
        self.wrap_positions();
        self.advance_walls(dt);
        self.evaluate_forces(dt)?;
        let p = &mut self.particles;
        let bad = (
            &mut p.vel,
            &mut p.omega,
            (
                &p.pos, &p.quat, &p.force, &p.torque, &p.mass, &p.inertia, &p.locks,
            ),
        )
            .into_par_iter()
            .with_min_len(PARTICLES_PER_TASK)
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
    /// specialised to the scene's effects. A re-evaluation at the same instant (after a set_*
    /// call, or on demand): the contact history (tangential springs, rolling springs) is carried
    /// over, re-projected on the current tangent planes, but not advanced — no time has passed.
    pub fn compute_forces(&mut self) -> DemResult<()> {
        self.evaluate_forces(0.0)
    }

    /// The force evaluation, with the springs advanced by `spring_dt` (dt after a step's drift,
    /// 0 for a re-evaluation at an unchanged time).
    fn evaluate_forces(&mut self, spring_dt: f64) -> DemResult<()> {
        if rayon::current_thread_index().is_none() {
            return rayon::scope(|_| self.evaluate_forces(spring_dt));
        }
        self.spring_dt = spring_dt;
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
        if self.periodic.any() {
            self.check_period()?;
        }
        let mut nl = std::mem::take(&mut self.neighbours);
        let builds = nl.builds;
        let rebuilt = nl.update(self);
        let wpairs = nl.wall_pairs(self).into_owned();
        let rebuilt = rebuilt || nl.builds != builds;
        // Drifts only serve the SQ–SQ separation budgets: no pass over the particles without SQs.
        let has_sq = self
            .shapes
            .iter()
            .any(|s| matches!(s.shape, crate::shape::Shape::Superquadric(_)));
        self.drift = if self.settings.separation_cache && has_sq {
            nl.drifts(self)
        } else {
            Vec::new()
        };
        self.budgets_valid = !rebuilt
            && !self.drift.is_empty()
            && self.separation_budgets.len() == self.separations.len();
        let this: &World = self;
        let pair_chunks: Vec<Out> = nl
            .pairs
            .par_chunks(CHUNK)
            .map(|chunk| {
                let (mut out, mut subs) = (Out::default(), Vec::new());
                for &(i, j) in chunk {
                    particle_pair::<T, R, ROT>(
                        this, &old, &old_hist, rolling, i as usize, j as usize, &mut subs, &mut out,
                    );
                }
                out
            })
            .collect();
        let wall_chunks: Vec<Out> = wpairs
            .par_chunks(CHUNK)
            .map(|chunk| {
                let (mut out, mut subs) = (Out::default(), Vec::new());
                for &(i, w) in chunk {
                    particle_wall::<T, R, ROT>(
                        this, &old_hist, rolling, i as usize, w as usize, &mut subs, &mut out,
                    );
                }
                out
            })
            .collect();
        let mut stats = StepStats {
            candidate_pairs: nl.pairs.len() + wpairs.len(),
            neighbour_rebuild: rebuilt,
            ..Default::default()
        };
        let (pairs, pt, pr, seps) = concat(pair_chunks, &mut stats);
        let (walls, wt, wr, _) = concat(wall_chunks, &mut stats);
        // Both lists are in key order; wall keys sort after particle keys of the same body A.
        let contacts = merge_by(pairs, walls, |c| c.key);
        let hist = HistoryStore {
            tangential: merge_by(pt, wt, |h| h.0),
            rolling: merge_by(pr, wr, |h| h.0),
        };
        stats.contacts = contacts.len();
        if let Some(c) = contacts.iter().find(|c| {
            !(c.force.iter().all(|x| x.is_finite()) && c.couple.iter().all(|x| x.is_finite()))
        }) {
            return Err(DemError::Numerical(format!(
                "non-finite contact force for {:?}",
                c.key
            )));
        }
        reduce_forces(&mut self.particles, &mut self.walls, &contacts, ROT);
        self.neighbours = nl;
        self.contacts = contacts;
        self.history = hist;
        self.separations = seps.axes;
        self.separation_budgets = seps.budgets;
        self.stats = stats;
        self.forces_valid = true;
        Ok(())
    }
}

/// Candidate pairs per parallel task: large enough to amortise the task's buffers.
const CHUNK: usize = 256;

/// Particles per parallel task in the cheap per-particle loops (integration, reduction, the
/// displacement check): below this a loop runs on the calling worker without a split, so small
/// scenes pay no scheduling cost. The split does not change any result (no cross-item state).
pub(crate) const PARTICLES_PER_TASK: usize = 512;

type Concat = (
    Vec<ContactRecord>,
    Vec<(ContactKey, Vec3)>,
    Vec<(ContactKey, Vec3)>,
    SepOut,
);

fn concat(chunks: Vec<Out>, stats: &mut StepStats) -> Concat {
    let mut recs = Vec::with_capacity(chunks.iter().map(|c| c.recs.len()).sum());
    let (mut t, mut r, mut s) = (Vec::new(), Vec::new(), SepOut::default());
    for c in chunks {
        recs.extend(c.recs);
        t.extend(c.tangential);
        r.extend(c.rolling);
        s.extend(c.separations);
        stats.newton_solves += c.stats.newton_solves;
        stats.newton_iterations += c.stats.newton_iterations;
        stats.newton_max_iterations = stats
            .newton_max_iterations
            .max(c.stats.newton_max_iterations);
        stats.newton_fallbacks += c.stats.newton_fallbacks;
        stats.separation_budget_skips += c.stats.separation_budget_skips;
        stats.separation_support_tests += c.stats.separation_support_tests;
    }
    (recs, t, r, s)
}

/// Merge two lists sorted by `key` (linear; stable).
fn merge_by<T, K: Ord>(a: Vec<T>, b: Vec<T>, key: impl Fn(&T) -> K) -> Vec<T> {
    if b.is_empty() {
        return a;
    }
    if a.is_empty() {
        return b;
    }
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut ia, mut ib) = (a.into_iter().peekable(), b.into_iter().peekable());
    loop {
        match (ia.peek(), ib.peek()) {
            (Some(x), Some(y)) => {
                if key(x) <= key(y) {
                    out.push(ia.next().unwrap());
                } else {
                    out.push(ib.next().unwrap());
                }
            }
            (Some(_), None) => out.extend(ia.by_ref()),
            (None, Some(_)) => out.extend(ib.by_ref()),
            (None, None) => break,
        }
    }
    out
}
