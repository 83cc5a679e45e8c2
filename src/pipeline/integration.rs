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

    /// `f` on every particle in parallel; true if it returned true for some particle.
    fn verlet_pass(&mut self, f: impl Fn(&mut VerletBody<'_>) -> bool + Sync) -> bool {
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
            .map(|(x, q, v, w, (force, torque, m, inertia, locks))| {
                f(&mut VerletBody {
                    x,
                    q,
                    v,
                    w,
                    force,
                    torque,
                    mass: *m,
                    inertia,
                    locks: *locks,
                })
            })
            .any(|bad| bad)
    }
}
