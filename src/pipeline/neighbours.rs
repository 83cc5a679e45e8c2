//! The neighbour list's update: the staleness check, the rebuild from the broad phase, the
//! particle–wall candidates.

use super::broadphase::{candidate_pairs, wall_candidates};
use super::neighbour_list::NeighbourList;
use super::task_size::PARTICLES_PER_TASK;
use crate::world::world::World;
use rayon::prelude::*;

impl NeighbourList {
    fn stale(&self, w: &World, skin: f64) -> bool {
        let p = &w.particles;
        if self.ref_pos.len() != p.len() || self.skin != skin {
            return true;
        }
        let lim2 = (0.5 * skin) * (0.5 * skin);
        // Unwrapped positions: a particle crossing a periodic boundary has not moved.
        let per = &w.periodic;
        // One task per PARTICLES_PER_TASK particles, a plain loop each (`verlet_pass`).
        const C: usize = PARTICLES_PER_TASK;
        (
            p.pos.par_chunks(C),
            p.image.par_chunks(C),
            self.ref_pos.par_chunks(C),
        )
            .into_par_iter()
            .any(|(pos, image, refs)| {
                pos.iter()
                    .zip(image)
                    .zip(refs)
                    .any(|((a, im), b)| (per.unwrap(a, im) - b).norm_squared() > lim2)
            })
    }

    /// Rebuild if stale; returns whether it was rebuilt.
    pub(crate) fn update(&mut self, w: &World) -> bool {
        let (_, skin) = w.cutoff();
        if !self.stale(w, skin) {
            return false;
        }
        self.pairs = candidate_pairs(w, skin);
        if !self.wall_state.is_empty() {
            self.walls = wall_candidates(w, skin);
        }
        self.ref_pos = w.unwrapped_positions();
        self.skin = skin;
        self.builds += 1;
        true
    }

    /// Bring the particle–wall candidates up to date for this step: `None` when the cached list
    /// (`cached_wall_pairs`) holds (every wall static and unchanged since the build), else a
    /// fresh list (no skin) for moving walls.
    pub(crate) fn fresh_wall_pairs(&mut self, w: &World) -> Option<Vec<(u32, u32)>> {
        let static_walls = w.walls.iter().all(|wall| wall.is_static());
        let state: Vec<bool> = w.walls.iter().map(|wall| wall.active).collect();
        if !static_walls {
            self.wall_state.clear();
            return Some(wall_candidates(w, 0.0));
        }
        if state != self.wall_state {
            // Rebuild the particle list too, so both share one reference configuration.
            self.ref_pos.clear();
            self.update(w);
            self.walls = wall_candidates(w, self.skin);
            self.wall_state = state;
        }
        None
    }
}
