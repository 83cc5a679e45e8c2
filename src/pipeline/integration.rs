//! The two halves of a velocity-Verlet step over the particle arrays, in parallel.

use super::task_size::PARTICLES_PER_TASK;
use crate::dynamics::VerletBody;
use crate::world::world::World;
use rayon::prelude::*;

impl World {
    /// The first half of a step for every particle (half kick, drift, rotation).
    pub(super) fn start_pass<const ROT: bool>(&mut self) {
        let (dt, g) = (self.dt, self.gravity);
        self.verlet_pass(|b| {
            b.kick_drift::<ROT>(&g, dt);
            false
        });
    }

    /// The second half of a step for every particle, and with `NEXT` the first half of the next
    /// step right after it; true if some particle's end-of-step state is not finite.
    pub(super) fn end_pass<const ROT: bool, const NEXT: bool>(&mut self) -> bool {
        let (dt, g) = (self.dt, self.gravity);
        self.verlet_pass(|b| {
            let ok = b.kick::<ROT>(&g, dt);
            if NEXT && ok {
                b.kick_drift::<ROT>(&g, dt);
            }
            !ok
        })
    }

    /// `f` on every particle in parallel; true if it returned true for some particle. One task
    /// per `PARTICLES_PER_TASK` particles, each a plain loop over its slices of the arrays: a
    /// parallel iterator per particle spent about a fifth of the pass in its own bookkeeping.
    fn verlet_pass(&mut self, f: impl Fn(&mut VerletBody<'_>) -> bool + Sync) -> bool {
        const C: usize = PARTICLES_PER_TASK;
        let p = &mut self.particles;
        (
            p.pos.par_chunks_mut(C),
            p.quat.par_chunks_mut(C),
            p.vel.par_chunks_mut(C),
            p.omega.par_chunks_mut(C),
            p.force.par_chunks(C),
            p.torque.par_chunks(C),
            p.mass.par_chunks(C),
            p.inertia.par_chunks(C),
            p.locks.par_chunks(C),
        )
            .into_par_iter()
            .map(|(x, q, v, w, force, torque, mass, inertia, locks)| {
                let mut bad = false;
                let state = x.iter_mut().zip(q).zip(v).zip(w);
                let drive = force.iter().zip(torque).zip(mass).zip(inertia).zip(locks);
                for ((((x, q), v), w), ((((force, torque), m), inertia), locks)) in state.zip(drive)
                {
                    bad |= f(&mut VerletBody {
                        x,
                        q,
                        v,
                        w,
                        force,
                        torque,
                        mass: *m,
                        inertia,
                        locks: *locks,
                    });
                }
                bad
            })
            .reduce(|| false, |a, b| a || b)
    }
}
