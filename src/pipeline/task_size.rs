//! The size of a parallel task in the per-particle loops.

/// Particles per parallel task in the cheap per-particle loops (integration, reduction, the
/// displacement check): below this a loop runs on the calling worker without a split, so small
/// scenes pay no scheduling cost. The split does not change any result (no cross-item state).
pub(crate) const PARTICLES_PER_TASK: usize = 512;
