//! The time step: velocity Verlet (`integration.rs`) with the force evaluation in between,
//! specialised to the scene's effects (the contact pass: `contact_pass.rs`). Forces are reduced
//! onto particles in the fixed order of the sorted contact keys, so results do not depend on
//! the thread count.

use super::warm_team::{on_worker, TEAM_PARTICLES};
use crate::error::{DemError, DemResult};
use crate::force::normal_model::Hertz;
use crate::force::rolling_model::{CdtLiggghtsRolling, CdtRolling, EpsdRolling, NoRolling};
use crate::force::tangential_model::{
    NoTangential, SpringCappedTangential, SpringTangential, ViscousTangential,
};
use crate::world::effects::{Rolling, Tangential};
use crate::world::time_step::{TimeStepPolicy, CHECK_EVERY};
use crate::world::world::World;

impl World {
    /// Advance `n` steps, holding dt against the stability bounds as the world's time-step
    /// policy says (`world/time_step.rs`): the Rayleigh bound before the run when dt or the
    /// particle count changed, the contacts' stability limit at every world step that is a
    /// multiple of `CHECK_EVERY` (the run is split there; a split run is bit-identical to an
    /// unsplit one). A refused dt is an error before the step it would have taken.
    ///
    /// The whole loop runs on a worker of rayon's pool: a parallel loop started from outside the
    /// pool (the Python thread) hands its work over and blocks on a latch, a cross-thread
    /// wake-up per loop that cost ~50 µs a step, more than a few-particle scene's whole work.
    /// A world whose per-particle loops split (`TEAM_PARTICLES`) steps with the other workers
    /// kept awake (`warm_team.rs`); a smaller one does not wake them for the call.
    pub fn step(&mut self, n: u64) -> DemResult<()> {
        let team = self.particles.len() >= TEAM_PARTICLES;
        on_worker(team, || self.step_on_worker(n))
    }

    fn step_on_worker(&mut self, n: u64) -> DemResult<()> {
        if self.time_step.policy() != TimeStepPolicy::Fixed {
            let rayleigh = self.rayleigh_time();
            let count = self.particles.len();
            self.time_step
                .check_rayleigh(&mut self.dt, rayleigh, count)?;
        }
        if !self.forces_valid {
            self.compute_forces()?;
        }
        let mut left = n;
        while left > 0 {
            let m = if self.time_step.policy() == TimeStepPolicy::Fixed {
                left
            } else {
                if self.time_step.limit_due(self.steps)
                    && self.time_step.last_check().map(|c| c.step) != Some(self.steps)
                {
                    self.check_stability_limit()?;
                }
                left.min(CHECK_EVERY - self.steps % CHECK_EVERY)
            };
            if self.effects.rotation {
                self.steps_with::<true>(m)?;
            } else {
                self.steps_with::<false>(m)?;
            }
            left -= m;
        }
        Ok(())
    }

    /// The contacts' stability limit now (`stability_limit`), folded into the time-step record
    /// and acted on by the policy (reported, refused or adapted to), as `step` does at its
    /// checks. Returns the limit.
    pub fn check_stability_limit(&mut self) -> DemResult<f64> {
        let limit = self.stability_limit().dt_limit;
        let (steps, time) = (self.steps, self.time);
        self.time_step
            .check_limit(&mut self.dt, steps, time, limit)?;
        Ok(limit)
    }

    /// `n` velocity-Verlet steps. Between two steps of one call (and no removal rule to apply
    /// in between) the end of the one and the start of the next are one pass over the particle
    /// arrays (`end_pass::<ROT, true>`): the same arithmetic in the same order as two
    /// passes, so the result does not depend on how a run is split into calls (tested:
    /// `one_call_of_n_steps_is_bit_identical_to_n_single_steps`), and the arrays are read once
    /// instead of twice a step.
    fn steps_with<const ROT: bool>(&mut self, n: u64) -> DemResult<()> {
        let mut started = false;
        for s in 0..n {
            if !started {
                self.start_pass::<ROT>();
            }
            self.wrap_positions();
            self.advance_walls(self.dt);
            // The contact records are output: only the last evaluation of the call is seen
            // (and a removal rule re-reduces from them between steps).
            let last = s + 1 == n || !self.removal.rules.is_empty();
            self.evaluate_forces(self.dt, last)?;
            let fuse = s + 1 < n && self.removal.rules.is_empty();
            let bad = if fuse {
                self.end_pass::<ROT, true>()
            } else {
                self.end_pass::<ROT, false>()
            };
            started = fuse;
            self.time += self.dt;
            self.steps += 1;
            if bad {
                return Err(DemError::Numerical(format!(
                    "non-finite particle state at t = {:.6e} s (step {}); reduce dt (Rayleigh time {:.3e} s)",
                    self.time,
                    self.steps,
                    self.rayleigh_time()
                )));
            }
            if !self.removal.rules.is_empty() {
                self.apply_removal_rules();
            }
        }
        Ok(())
    }

    /// Detect contacts and compute all forces and torques at the current state, with the kernel
    /// specialised to the scene's effects. A re-evaluation at the same instant (after a set_*
    /// call, or on demand): the contact history (tangential springs, rolling springs) is carried
    /// over, re-projected on the current tangent planes, but not advanced — no time has passed.
    pub fn compute_forces(&mut self) -> DemResult<()> {
        self.evaluate_forces(0.0, true)
    }

    /// The force evaluation, with the springs advanced by `spring_dt` (dt after a step's drift,
    /// 0 for a re-evaluation at an unchanged time); with `keep` the contact records are kept
    /// (`World::contacts`), else the list is left empty (the forces do not need it).
    fn evaluate_forces(&mut self, spring_dt: f64, keep: bool) -> DemResult<()> {
        if rayon::current_thread_index().is_none() {
            return rayon::scope(|_| self.evaluate_forces(spring_dt, keep));
        }
        self.spring_dt = spring_dt;
        // Hertz is the one normal model: a type parameter, with no branch to choose it.
        macro_rules! with_rot {
            ($t:ty, $r:expr) => {
                if self.effects.rotation {
                    self.compute_forces_with::<Hertz, $t, _, true>(&$r, keep)
                } else {
                    self.compute_forces_with::<Hertz, $t, _, false>(&$r, keep)
                }
            };
        }
        macro_rules! with_rolling {
            ($t:ty) => {
                match self.effects.rolling {
                    Rolling::None => with_rot!($t, NoRolling),
                    Rolling::Cdt => with_rot!($t, CdtRolling),
                    Rolling::CdtLiggghts => with_rot!($t, CdtLiggghtsRolling),
                    Rolling::Epsd { damping } => with_rot!($t, EpsdRolling { damping }),
                }
            };
        }
        match self.effects.tangential {
            Tangential::None => with_rolling!(NoTangential),
            Tangential::NoHistory => with_rolling!(ViscousTangential),
            Tangential::History => with_rolling!(SpringTangential),
            Tangential::HistoryLiggghts => with_rolling!(SpringCappedTangential),
        }
    }
}
