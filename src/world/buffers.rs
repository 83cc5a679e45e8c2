//! Buffers a force evaluation fills and the next one reuses.
//!
//! Each evaluation builds new spring lists from the last ones, and each of its tasks fills an
//! output (`kernel::Out`). Allocating them afresh every step hands the old ones back to the
//! allocator and takes new memory that the first write then faults in page by page; with 2e5
//! particles that is tens of MB a step, and the frees, faults and copies were ~8 % of a sphere
//! bed's step. Kept here instead, the spring lists of the step before last are cleared and
//! refilled (their capacity stays), and so are the tasks' outputs (their tallies keep their room).
//! The contact records are not kept here: they are made only where they are seen (`step.rs`).

use super::contacts::ContactKey;
use crate::contact::WarmStart;
use crate::math::Vec3;

#[derive(Default)]
pub(crate) struct StepBuffers {
    pub tangential: Vec<(ContactKey, Vec3)>,
    pub rolling: Vec<(ContactKey, Vec3)>,
    pub warm: Vec<(ContactKey, WarmStart)>,
    /// The contact pass's task outputs (one per block), emptied and refilled by the next pass.
    pub outs: Vec<super::kernel::Out>,
    /// The last contact pass's particle blocks and each block's contact count: the room a
    /// task reserves when the blocks are the same (between neighbour-list rebuilds).
    pub blocks: Vec<u32>,
    pub block_contacts: Vec<usize>,
    /// Where each block's run starts in the candidate pairs, the wall pairs and the three
    /// history lists made by the last pass: hints for the next (`block_starts`).
    pub pairs_at: Vec<usize>,
    pub walls_at: Vec<usize>,
    pub history_at: [Vec<usize>; 3],
}

/// Capacities only: the contents are stale by design.
impl std::fmt::Debug for StepBuffers {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "StepBuffers {{ tangential: {} reserved }}",
            self.tangential.capacity()
        )
    }
}

/// A copy of a world starts with empty buffers: they hold no state, only capacity.
impl Clone for StepBuffers {
    fn clone(&self) -> Self {
        StepBuffers::default()
    }
}

/// `v` emptied, with room for `n` entries.
pub(crate) fn emptied<T>(mut v: Vec<T>, n: usize) -> Vec<T> {
    v.clear();
    v.reserve(n);
    v
}
