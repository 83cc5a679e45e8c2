//! Verlet neighbour list with a skin: the candidate pairs are kept until some particle has moved
//! more than skin / 2 since the list was built (then no pair can have come into contact unseen),
//! or particles were added. Contact history is keyed by particle ids, so it survives rebuilds.

use super::broadphase::{candidate_pairs, wall_candidates};
use super::World;
use crate::math::{Quat, Vec3};
use rayon::prelude::*;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct NeighbourList {
    pub pairs: Vec<(u32, u32)>,
    /// (particle, wall) pairs within the skin, valid while every wall stays static and keeps
    /// its active flag (`wall_state`); moving walls are checked every step instead.
    walls: Vec<(u32, u32)>,
    wall_state: Vec<bool>,
    ref_pos: Vec<Vec3>,
    /// Orientations at the build, for the drifts of the separation budgets (`narrow_sep.rs`);
    /// not checkpointed (a resumed run has no drifts until the next build).
    #[serde(skip)]
    ref_quat: Vec<Quat>,
    skin: f64,
    /// How many times the list was built.
    pub builds: u64,
}

/// Keep the per-particle entries of the particles `map` keeps (all cleared if `v` does not hold
/// one entry per old particle).
fn keep_mapped<T>(v: &mut Vec<T>, map: &[u32]) {
    if v.len() != map.len() {
        v.clear();
        return;
    }
    let mut k = 0;
    v.retain(|_| {
        k += 1;
        map[k - 1] != u32::MAX
    });
}

impl NeighbourList {
    /// The skin used for the current list.
    pub fn skin(&self) -> f64 {
        self.skin
    }

    fn stale(&self, w: &World, skin: f64) -> bool {
        let p = &w.particles;
        if self.ref_pos.len() != p.len() || self.skin != skin {
            return true;
        }
        let lim2 = (0.5 * skin) * (0.5 * skin);
        // Unwrapped positions: a particle crossing a periodic boundary has not moved.
        let per = &w.periodic;
        (&p.pos, &p.image, &self.ref_pos)
            .into_par_iter()
            .with_min_len(super::step::PARTICLES_PER_TASK)
            .any(|(a, im, b)| (per.unwrap(a, im) - b).norm_squared() > lim2)
    }

    /// Follow a removal: `map[old] = new index` (u32::MAX: removed); monotone, so the pairs
    /// stay sorted and the list stays valid without a rebuild.
    pub(crate) fn remap(&mut self, map: &[u32]) {
        self.pairs.retain_mut(|(i, j)| {
            let (a, b) = (map[*i as usize], map[*j as usize]);
            *i = a;
            *j = b;
            a != u32::MAX && b != u32::MAX
        });
        // The cached particle–wall pairs follow the same map (monotone: they stay sorted).
        self.walls.retain_mut(|(i, _)| {
            let a = map[*i as usize];
            *i = a;
            a != u32::MAX
        });
        keep_mapped(&mut self.ref_pos, map);
        keep_mapped(&mut self.ref_quat, map);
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
        self.ref_quat = w.particles.quat.clone();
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

    /// The cached particle–wall candidates (see `fresh_wall_pairs`).
    pub(crate) fn cached_wall_pairs(&self) -> &[(u32, u32)] {
        &self.walls
    }

    /// Each particle's drift from the reference configuration, an upper bound on how far any
    /// point of it has moved since the build: |c − c_ref| + r θ (r the bounding radius, θ the
    /// rotation angle, bounded above by 2 |v| / |w| of the relative quaternion (w, v), since
    /// tan x ≥ x, or by π). Empty when the list has no reference orientations.
    pub(crate) fn drifts(&self, w: &World) -> Vec<f64> {
        let p = &w.particles;
        if self.ref_quat.len() != p.len() || self.ref_pos.len() != p.len() {
            return Vec::new();
        }
        let per = &w.periodic;
        (&p.pos, &p.image, &p.quat, &p.shape)
            .into_par_iter()
            .zip(self.ref_pos.par_iter().zip(&self.ref_quat))
            .with_min_len(super::step::PARTICLES_PER_TASK)
            .map(|((x, im, q, s), (x0, q0))| {
                let r = q0.inverse() * q;
                let (wq, v) = (r.scalar().abs(), r.imag().norm());
                let theta = if wq > 0.5 {
                    (2.0 * v / wq).min(std::f64::consts::PI)
                } else {
                    std::f64::consts::PI
                };
                let rb = w.shapes[*s as usize].bounding_radius;
                (per.unwrap(x, im) - x0).norm() + rb * theta
            })
            .collect()
    }

    /// Force a rebuild at the next update (positions were set from outside).
    pub fn invalidate(&mut self) {
        self.ref_pos.clear();
        self.wall_state.clear();
    }
}
