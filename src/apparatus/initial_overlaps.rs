//! The overlaps particles are placed with: every pair and particle–wall contact of the particles
//! added from an index on whose overlap exceeds a fraction of the smaller equivalent radius, as
//! the contact detector sees it (`contact_probe.rs`: a cell grid, periodic-aware, then the narrow
//! phase). A particle placed deep inside another leaves at the first step with the elastic energy
//! of the overlap (a 90 % overlapped sphere pair at 10 m/s, a coincident MS(27) pair at 3 km/s);
//! the check finds such placements before they run, for new particles or for candidates.

use super::contact_probe::{for_each_wall_contact, ProbeCells};
use crate::contact::sub_contact::Sub;
use crate::error::{DemError, DemResult};
use crate::math::{Quat, Vec3};
use crate::world::settings::StepStats;
use crate::world::world::World;
use rayon::prelude::*;
use std::ops::ControlFlow;

/// What a particle overlaps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Partner {
    /// Another particle, by index (the larger index of the pair).
    Particle(usize),
    /// A wall, by index.
    Wall(usize),
}

/// One overlap above the asked fraction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialOverlap {
    /// The particle: the smaller index of a pair.
    pub i: usize,
    /// The other particle or the wall.
    pub with: Partner,
    /// The overlap of the deepest (sub-)contact (m): r_i + r_j − d for two spheres; for a
    /// multi-sphere the deepest sub-sphere contact, for a mesh the deepest triangle.
    pub overlap: f64,
    /// `overlap` / the smaller equivalent radius of the two particles (the particle's own
    /// against a wall).
    pub ratio: f64,
}

/// The deepest of a pair's (sub-)contacts.
fn deepest(subs: &[Sub]) -> f64 {
    subs.iter()
        .map(|s| s.geom.overlap)
        .fold(f64::NEG_INFINITY, f64::max)
}

impl World {
    /// Every pair with a particle of index `first` or above (with another new one or with one
    /// already there) and every contact of such a particle with an active wall whose overlap
    /// exceeds `fraction` × the smaller equivalent radius ([`ShapeEntry::equivalent_radius`]),
    /// sorted by (i, partner). Pairs of particles below `first` are not looked at. Costs a
    /// cell grid of all particles and the narrow phase of the new particles' candidate pairs,
    /// in parallel.
    ///
    /// [`ShapeEntry::equivalent_radius`]: crate::world::world::ShapeEntry::equivalent_radius
    pub fn initial_overlaps(&self, first: usize, fraction: f64) -> DemResult<Vec<InitialOverlap>> {
        let n = self.particles.len();
        if first > n {
            return Err(DemError::invalid(
                "first",
                first,
                &format!("must be at most the particle count {n}"),
            ));
        }
        if !(fraction.is_finite() && fraction >= 0.0) {
            return Err(DemError::invalid(
                "fraction",
                fraction,
                "must be finite and >= 0",
            ));
        }
        if first == n {
            return Ok(Vec::new());
        }
        let mut cells = ProbeCells::new(self, self.cutoff().0);
        for k in 0..n {
            cells.insert(self, k);
        }
        let p = &self.particles;
        let req = |k: usize| self.shapes[p.shape[k] as usize].equivalent_radius;
        let per_particle: Vec<Vec<InitialOverlap>> = (first..n)
            .into_par_iter()
            .map_init(
                || (Vec::new(), StepStats::default()),
                |(subs, stats), m| {
                    let mut out = Vec::new();
                    let pairs = cells.for_each_contact(self, m, subs, stats, |k, s| {
                        let overlap = deepest(s);
                        let ratio = overlap / req(k).min(req(m));
                        if ratio > fraction {
                            out.push(InitialOverlap {
                                i: k,
                                with: Partner::Particle(m),
                                overlap,
                                ratio,
                            });
                        }
                        ControlFlow::Continue(())
                    });
                    let walls = for_each_wall_contact(self, m, subs, |wi, s| {
                        let overlap = deepest(s);
                        let ratio = overlap / req(m);
                        if ratio > fraction {
                            out.push(InitialOverlap {
                                i: m,
                                with: Partner::Wall(wi),
                                overlap,
                                ratio,
                            });
                        }
                        ControlFlow::Continue(())
                    });
                    debug_assert!(pairs.is_continue() && walls.is_continue());
                    out
                },
            )
            .collect();
        let mut found: Vec<InitialOverlap> = per_particle.into_iter().flatten().collect();
        found.sort_by_key(|o| (o.i, o.with));
        Ok(found)
    }

    /// [`World::initial_overlaps`] of particles of `shape` / `material` at the poses `poses`,
    /// as if they were added (at indices from the current count on), without adding them: the
    /// world is left as it was. The same checks of the arguments as `add_particle`.
    pub fn candidate_overlaps(
        &mut self,
        shape: usize,
        material: usize,
        poses: &[(Vec3, Quat)],
        fraction: f64,
    ) -> DemResult<Vec<InitialOverlap>> {
        let (n0, id0, valid) = (self.particles.len(), self.next_id, self.forces_valid);
        let mut added = Ok(());
        for (x, q) in poses {
            let z = Vec3::zeros();
            if let Err(e) = self.add_particle(shape, material, *x, *q, z, z) {
                added = Err(e);
                break;
            }
        }
        let found = added.and_then(|()| self.initial_overlaps(n0, fraction));
        self.particles.truncate(n0);
        self.next_id = id0;
        self.forces_valid = valid;
        found
    }
}
