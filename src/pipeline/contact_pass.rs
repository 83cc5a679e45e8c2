//! The contact pass of a force evaluation: the neighbour list brought up to date, then one
//! parallel task per block of particles, each running its candidate pairs and wall pairs
//! through the dispatcher and the force kernel (`narrow.rs`) and summing its particles' forces
//! as body A; then the history and contacts kept, and the reduction onto bodies B and walls.

use super::block_starts::block_starts;
use super::capacity::{hist_room, room};
use super::history::HistoryStore;
use super::narrow::{particle_pair, particle_wall};
use super::reduce::reduce_forces;
use super::task_output::Out;
use super::task_size::PARTICLES_PER_TASK;
use crate::contact::key::ContactKey;
use crate::contact::separation::SepOut;
use crate::error::{DemError, DemResult};
use crate::force::normal_model::NormalModel;
use crate::force::rolling_model::RollingModel;
use crate::force::tangential_model::TangentialModel;
use crate::math::{Mat3, Vec3};
use crate::shape::Shape;
use crate::world::contact_list::ContactList;
use crate::world::settings::StepStats;
use crate::world::world::World;
use rayon::prelude::*;

impl World {
    pub(super) fn compute_forces_with<
        N: NormalModel,
        T: TangentialModel,
        R: RollingModel,
        const ROT: bool,
    >(
        &mut self,
        rolling: &R,
        keep: bool,
    ) -> DemResult<()> {
        self.contacts = ContactList::default();
        let old_hist = std::mem::take(&mut self.history);
        if self.periodic.any() {
            self.check_period()?;
        }
        let mut nl = std::mem::take(&mut self.neighbours);
        let builds = nl.builds;
        let rebuilt = nl.update(self);
        let fresh_walls = nl.fresh_wall_pairs(self);
        let rebuilt = rebuilt || nl.builds != builds;
        // The odometers only serve the SQ–SQ separation budgets: no pass over the particles
        // without SQs.
        let has_sq = self
            .shapes
            .iter()
            .any(|s| matches!(s.shape, Shape::Superquadric(_)));
        let mut odometer = std::mem::take(&mut self.odometer);
        let running = if self.settings.separation_cache && has_sq {
            let radii: Vec<f64> = self.shapes.iter().map(|s| s.bounding_radius).collect();
            odometer.advance(&self.particles, &self.periodic, &radii)
        } else {
            odometer = Default::default();
            false
        };
        self.odometer = odometer;
        self.budgets_valid = running
            && !self.odometer.reading.is_empty()
            && self.separation_budgets.len() == self.separations.len();
        let pairs: &[(u32, u32)] = &nl.pairs;
        let wpairs: &[(u32, u32)] = fresh_walls.as_deref().unwrap_or(nl.cached_wall_pairs());
        // One task per block of particles, each particle's pairs then its walls: the records
        // come out in key order (wall keys sort after the particle keys of the same body A), so
        // the tasks' lists are only laid end to end, not merged.
        let blocks = particle_blocks(pairs, wpairs, self.particles.len());
        // Last step's starts as hints (right while neither the blocks nor the lists changed).
        let sp = &self.spare;
        let ps_at = block_starts(pairs, |p| p.0, &blocks, &sp.pairs_at);
        let ws_at = block_starts(wpairs, |p| p.0, &blocks, &sp.walls_at);
        // Each task's history is the run the same block's task made last step; only after the
        // blocks changed are the runs joined and cut anew.
        let old_hist = old_hist.for_blocks(&blocks);
        let hists = old_hist.views(&blocks);
        let last_counts = (self.spare.blocks == blocks).then(|| &self.spare.block_contacts[..]);
        // Each task sums its particles' contacts as body A straight into their force and torque
        // (`Tally::push`, `take_a`): the blocks split the arrays into disjoint slices.
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        let slices = block_slices(&blocks, &mut force, &mut torque);
        // The tasks' outputs of the last evaluation, emptied and refilled: their tallies'
        // room is kept (no allocation per task for the reduction's lists).
        let mut chunks = std::mem::take(&mut self.spare.outs);
        chunks.resize_with(slices.len(), Out::default);
        // Rotation matrices once per particle for this pass (none for spheres only).
        let mut rots = std::mem::take(&mut self.spare.rots);
        rots.clear();
        if self
            .shapes
            .iter()
            .any(|s| !matches!(s.shape, Shape::Sphere(_)))
        {
            let q = &self.particles.quat;
            rots.par_extend(
                q.par_iter()
                    .with_min_len(PARTICLES_PER_TASK)
                    .map(|q| *q.to_rotation_matrix().matrix()),
            );
        }
        self.spare.rots = rots;
        let mut ms_world = std::mem::take(&mut self.spare.ms_world);
        let mut ms_at = std::mem::take(&mut self.spare.ms_at);
        fill_ms_world(&mut ms_world, &mut ms_at, &self.spare.rots, self);
        (self.spare.ms_world, self.spare.ms_at) = (ms_world, ms_at);
        let this: &World = self;
        let bad: Vec<Option<ContactKey>> = slices
            .into_par_iter()
            .zip(hists)
            .zip(chunks.par_iter_mut())
            .enumerate()
            .map(|(t, (((fa, ta), hist), out))| {
                let (a0, a1) = (blocks[t], blocks[t + 1]);
                let ps = &pairs[ps_at[t]..ps_at[t + 1]];
                let ws = &wpairs[ws_at[t]..ws_at[t + 1]];
                // Room for last step's count in the same block and some more; after a rebuild,
                // one contact per candidate (multi-spheres' lists may then grow). The history
                // lists ask for less (`hist_room`): theirs is the room of the run written two
                // passes ago, fitted to `room` of its length, so a block's count may rise a
                // little without a reallocation (and the fit's shrink back) every step.
                let (contacts, springs) = match last_counts {
                    Some(c) => (room(c[t]), hist_room(c[t])),
                    None => (ps.len() + ws.len() + 16, ps.len() + ws.len() + 16),
                };
                out.reset(
                    contacts,
                    springs,
                    ws.len() + 4,
                    keep,
                    T::HISTORY,
                    R::HISTORY,
                );
                if !hist.warm.is_empty() {
                    out.hist.warm.reserve(hist_room(hist.warm.len()));
                }
                let mut subs = Vec::new();
                let mut cursors = hist.cursors(&this.separations);
                let (mut k, mut l) = (0, 0);
                for a in a0..a1 {
                    while k < ps.len() && ps[k].0 == a {
                        let j = ps[k].1 as usize;
                        particle_pair::<N, T, R, ROT>(
                            this,
                            &mut cursors,
                            rolling,
                            a as usize,
                            j,
                            &mut subs,
                            out,
                        );
                        k += 1;
                    }
                    while l < ws.len() && ws[l].0 == a {
                        let wi = ws[l].1 as usize;
                        particle_wall::<N, T, R, ROT>(
                            this,
                            &mut cursors,
                            rolling,
                            a as usize,
                            wi,
                            &mut subs,
                            out,
                        );
                        l += 1;
                    }
                    let i = (a - a0) as usize;
                    (fa[i], ta[i]) = out.tally.take_a();
                }
                debug_assert!(
                    k == ps.len() && l == ws.len(),
                    "candidates not sorted by particle"
                );
                out.trim();
                out.bad
            })
            .collect();
        self.spare.rots.clear();
        self.spare.ms_world.clear();
        self.spare.ms_at.clear();
        self.particles.force = force;
        self.particles.torque = torque;
        self.spare.block_contacts.clear();
        (self.spare.block_contacts).extend(chunks.iter().map(|c| c.tally.len()));
        self.spare.blocks = blocks;
        self.spare.pairs_at = ps_at;
        self.spare.walls_at = ws_at;
        let mut stats = StepStats {
            candidate_pairs: pairs.len() + wpairs.len(),
            neighbour_rebuild: rebuilt,
            ..Default::default()
        };
        if let Some(key) = bad.into_iter().flatten().next() {
            self.spare.outs = chunks;
            return Err(DemError::Numerical(format!(
                "non-finite contact force for {key:?}"
            )));
        }
        let (contacts, hist, seps) = concat(&mut chunks, &mut stats);
        stats.contacts = chunks.iter().map(|c| c.tally.len()).sum();
        let p = &mut self.particles;
        reduce_forces(&mut p.force, &mut p.torque, &mut self.walls, &chunks, ROT);
        // The history this pass read is the room the next pass writes: on the same blocks,
        // each run about the size its task needs (no allocation, no copy per step).
        let old_runs = old_hist.into_runs();
        if old_runs.len() == chunks.len() {
            for (c, r) in chunks.iter_mut().zip(old_runs) {
                c.hist = r.cleared();
            }
        }
        self.spare.outs = chunks;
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

/// The multi-spheres' world sub-sphere centres for a contact pass (`StepBuffers::ms_world`,
/// `ms_at`), made as the narrow phase made them, `(x + 0) + R c` with the pass's rotation
/// matrices `rots`, so that no result changes by a bit; nothing without multi-spheres.
fn fill_ms_world(world: &mut Vec<Vec3>, at: &mut Vec<u32>, rots: &[Mat3], w: &World) {
    world.clear();
    at.clear();
    let subs: Vec<Option<&[Vec3]>> = w
        .shapes
        .iter()
        .map(|s| match &s.shape {
            Shape::MultiSphere(ms) => Some(&ms.centres[..]),
            _ => None,
        })
        .collect();
    if w.ms_centres_uncached || subs.iter().all(Option::is_none) {
        return;
    }
    let p = &w.particles;
    at.reserve(p.len() + 1);
    at.push(0);
    let mut end = 0u32;
    for &s in &p.shape {
        end += subs[s as usize].map_or(0, |c| c.len() as u32);
        at.push(end);
    }
    // One task per block of particles, each writing its particles' disjoint run of centres.
    world.resize(end as usize, Vec3::zeros());
    let n = p.len();
    let mut tasks = Vec::with_capacity(n.div_ceil(PARTICLES_PER_TASK));
    let mut rest = &mut world[..];
    for b0 in (0..n).step_by(PARTICLES_PER_TASK) {
        let b1 = (b0 + PARTICLES_PER_TASK).min(n);
        let (run, tail) = rest.split_at_mut((at[b1] - at[b0]) as usize);
        tasks.push((b0..b1, run));
        rest = tail;
    }
    tasks.into_par_iter().for_each(|(particles, run)| {
        let mut k = 0;
        for i in particles {
            let x = p.pos[i] + Vec3::zeros();
            let r = &rots[i];
            for c in subs[p.shape[i] as usize].unwrap_or(&[]) {
                run[k] = x + r * c;
                k += 1;
            }
        }
    });
}

/// About this many candidates (pairs, or wall pairs) per parallel task (`particle_blocks`; a
/// particle's candidates are never split, so a block holds from a few to ~2 CHUNK of them):
/// large enough to amortise the task's buffers.
const CHUNK: usize = 256;

/// The tasks' history runs and (where kept) records taken as the runs of the history store
/// and of the contact list, as they are (no copy); the separations laid end to end; the
/// counters summed. Only the tallies stay in the tasks' outputs, for the reduction and for the
/// next pass to refill.
fn concat(chunks: &mut [Out], stats: &mut StepStats) -> (ContactList, HistoryStore, SepOut) {
    let n_sep = chunks.iter().map(|c| c.separations.axes.len()).sum();
    let mut s = SepOut {
        axes: Vec::with_capacity(n_sep),
        budgets: Vec::with_capacity(n_sep),
    };
    // The records' runs only on a step that keeps them (no allocation per step otherwise).
    let keep = chunks.first().is_some_and(|c| c.keep);
    let mut runs = Vec::with_capacity(if keep { chunks.len() } else { 0 });
    let mut hist = Vec::with_capacity(chunks.len());
    for c in chunks.iter_mut() {
        if c.keep {
            runs.push(std::mem::take(&mut c.recs));
        }
        hist.push(std::mem::take(&mut c.hist));
        // Drained, not taken: the task keeps its lists' room for the next pass.
        s.axes.append(&mut c.separations.axes);
        s.budgets.append(&mut c.separations.budgets);
        stats.newton_solves += c.stats.newton_solves;
        stats.newton_iterations += c.stats.newton_iterations;
        stats.newton_max_iterations = stats
            .newton_max_iterations
            .max(c.stats.newton_max_iterations);
        stats.newton_fallbacks += c.stats.newton_fallbacks;
        stats.tracked_short_paths += c.stats.tracked_short_paths;
        stats.separation_budget_skips += c.stats.separation_budget_skips;
        stats.separation_support_tests += c.stats.separation_support_tests;
    }
    (
        ContactList::from_runs(runs),
        HistoryStore::from_runs(hist),
        s,
    )
}

/// `force` and `torque` cut at the particle `blocks` boundaries: one disjoint pair of slices
/// per block, in block order.
fn block_slices<'a>(
    blocks: &[u32],
    mut force: &'a mut [Vec3],
    mut torque: &'a mut [Vec3],
) -> Vec<(&'a mut [Vec3], &'a mut [Vec3])> {
    let mut out = Vec::with_capacity(blocks.len().saturating_sub(1));
    for ab in blocks.windows(2) {
        let len = (ab[1] - ab[0]) as usize;
        let (f, f_rest) = force.split_at_mut(len);
        let (t, t_rest) = torque.split_at_mut(len);
        out.push((f, t));
        (force, torque) = (f_rest, t_rest);
    }
    out
}

/// Boundaries [0, …, n] of the particle blocks of the parallel contact pass: a block starts at
/// the first particle of every CHUNK-th pair and of every CHUNK-th wall pair (both lists are
/// sorted by particle), so a block holds about CHUNK candidates and no particle is split.
fn particle_blocks(pairs: &[(u32, u32)], walls: &[(u32, u32)], n: usize) -> Vec<u32> {
    let mut b: Vec<u32> = std::iter::once(0)
        .chain(pairs.iter().step_by(CHUNK).skip(1).map(|p| p.0))
        .chain(walls.iter().step_by(CHUNK).skip(1).map(|p| p.0))
        .chain(std::iter::once(n as u32))
        .collect();
    b.sort_unstable();
    b.dedup();
    b
}
