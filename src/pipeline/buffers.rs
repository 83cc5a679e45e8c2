//! Buffers a force evaluation fills and the next one reuses.
//!
//! Each evaluation's tasks fill an output (`task_output::Out`): the tally for the reduction and the
//! history run of their block. Allocating them afresh every step hands the old ones back to the
//! allocator and takes new memory that the first write then faults in page by page; with 2e5
//! particles that is tens of MB a step, thousands of blocks a step through glibc's sorted
//! large-chunk bins, and the frees, faults and copies were ~8 % of a sphere bed's step. Kept
//! here instead, the outputs are emptied and refilled (their capacity stays): the tallies, and
//! as history runs the last step's inputs (`contact_pass.rs`: the history the pass read becomes the
//! room the next pass writes). The contact records are not kept here: they are made only where
//! they are seen.

use super::task_output::Out;

#[derive(Default)]
pub(crate) struct StepBuffers {
    /// The contact pass's task outputs (one per block), emptied and refilled by the next pass.
    pub outs: Vec<Out>,
    /// The last contact pass's particle blocks and each block's contact count: the room a
    /// task reserves when the blocks are the same (between neighbour-list rebuilds).
    pub blocks: Vec<u32>,
    pub block_contacts: Vec<usize>,
    /// Where each block's run starts in the candidate pairs and the wall pairs made by the
    /// last pass: hints for the next (`block_starts`).
    pub pairs_at: Vec<usize>,
    pub walls_at: Vec<usize>,
    /// Every particle's rotation matrix, filled for one contact pass only (a pair's two bodies
    /// each made theirs from the quaternion again, several times a step); empty outside it.
    pub rots: Vec<crate::math::Mat3>,
    /// Every multi-sphere's sub-sphere centres in world coordinates, particle i's at
    /// `ms_world[ms_at[i] .. ms_at[i + 1]]` (none for other shapes), filled for one contact pass
    /// only like `rots`: a cluster's centres were transformed again for each of its candidate
    /// pairs and walls, a dozen times a step in a packing.
    pub ms_world: Vec<crate::math::Vec3>,
    pub ms_at: Vec<u32>,
}

/// Capacities only: the contents are stale by design.
impl std::fmt::Debug for StepBuffers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "StepBuffers {{ {} task outputs kept }}", self.outs.len())
    }
}

/// A copy of a world starts with empty buffers: they hold no state, only capacity.
impl Clone for StepBuffers {
    fn clone(&self) -> Self {
        StepBuffers::default()
    }
}
