//! Verlet neighbour list with a skin: the candidate pairs are kept until some particle has moved
//! more than skin / 2 since the list was built (then no pair can have come into contact unseen),
//! or particles were added (the update: `neighbours.rs`). Contact history is keyed by particle
//! ids, so it survives rebuilds.

use crate::math::Vec3;

#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct NeighbourList {
    pub pairs: Vec<(u32, u32)>,
    /// (particle, wall) pairs within the skin, valid while every wall stays static and keeps
    /// its active flag (`wall_state`); moving walls are checked every step instead.
    pub(crate) walls: Vec<(u32, u32)>,
    pub(crate) wall_state: Vec<bool>,
    pub(crate) ref_pos: Vec<Vec3>,
    pub(crate) skin: f64,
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
    }

    /// The cached particle–wall candidates (see `fresh_wall_pairs`).
    pub(crate) fn cached_wall_pairs(&self) -> &[(u32, u32)] {
        &self.walls
    }

    /// Force a rebuild at the next update (positions were set from outside).
    pub fn invalidate(&mut self) {
        self.ref_pos.clear();
        self.wall_state.clear();
    }
}
