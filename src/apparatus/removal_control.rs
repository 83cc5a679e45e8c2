//! Removal of particles: by mask, inside or outside a region now, or by rules checked every k
//! steps (the discharge scenes). Every removal is logged (time, mass, count, ids).
//!
//! Indices: removal compacts the particle arrays *in order*, so the map old → new index is
//! monotone. Contact keys (a < b, sub_a, sub_b) are remapped by it and stay sorted, the
//! contacts and histories of removed particles are dropped, and the neighbour list is remapped
//! (no rebuild). Survivors' forces are re-reduced from their remaining contact records, so the
//! state after a removal is the one the force evaluation would have given without those
//! particles (no second force evaluation, so no spring is advanced twice). `Particles::id` (the
//! insertion number) is the stable identity across removals.

use super::region::Region;
use super::removal::RemovalRule;
use crate::contact::key::ContactKey;
use crate::error::{DemError, DemResult};
use crate::pipeline::reduce::{reduce_forces, Tally};
use crate::world::world::World;

impl World {
    /// Add an automatic removal rule; returns its index.
    pub fn add_removal_rule(&mut self, rule: RemovalRule) -> DemResult<usize> {
        rule.region.validate()?;
        if rule.every == 0 {
            return Err(DemError::invalid("every", 0, "must be >= 1 step"));
        }
        self.removal.rules.push(rule);
        Ok(self.removal.rules.len() - 1)
    }

    pub fn clear_removal_rules(&mut self) {
        self.removal.rules.clear();
    }

    /// Remove the particles whose centre is inside (`inside`) or outside `region`; returns how
    /// many were removed.
    pub fn remove_in_region(&mut self, region: &Region, inside: bool) -> DemResult<usize> {
        region.validate()?;
        let mask: Vec<bool> = self
            .particles
            .pos
            .iter()
            .map(|x| region.contains(x) == inside)
            .collect();
        Ok(self.remove_mask(&mask))
    }

    /// Remove the particles with the given indices (duplicates allowed).
    pub fn remove_particles(&mut self, indices: &[usize]) -> DemResult<usize> {
        let mut mask = vec![false; self.particles.len()];
        for &i in indices {
            self.check_particle(i)?;
            mask[i] = true;
        }
        Ok(self.remove_mask(&mask))
    }

    /// Apply the rules due at the current step.
    pub(crate) fn apply_removal_rules(&mut self) {
        let steps = self.steps;
        let due: Vec<RemovalRule> = self
            .removal
            .rules
            .iter()
            .filter(|r| steps % r.every == 0)
            .copied()
            .collect();
        if due.is_empty() {
            return;
        }
        let mask: Vec<bool> = self
            .particles
            .pos
            .iter()
            .map(|x| due.iter().any(|r| r.region.contains(x) == r.inside))
            .collect();
        self.remove_mask(&mask);
    }

    /// Remove where `mask` is true; logs the event and keeps contacts, histories, the neighbour
    /// list and the survivors' forces consistent.
    pub fn remove_mask(&mut self, mask: &[bool]) -> usize {
        let n = self.particles.len();
        assert_eq!(mask.len(), n, "mask length");
        let count = mask.iter().filter(|&&m| m).count();
        if count == 0 {
            return 0;
        }
        let mut map = vec![u32::MAX; n];
        let mut next = 0u32;
        for (i, &m) in mask.iter().enumerate() {
            if !m {
                map[i] = next;
                next += 1;
            }
        }
        // Log first, with the old indices.
        let log = &mut self.removal.log;
        let event = log.time.len() as u64;
        let mut mass = 0.0;
        for i in (0..n).filter(|&i| mask[i]) {
            mass += self.particles.mass[i];
            log.ids.push(self.particles.id[i]);
            log.event.push(event);
        }
        log.time.push(self.time);
        log.mass.push(mass);
        log.count.push(count as u64);
        log.total_mass += mass;

        self.particles.retain_mask(mask);
        let remap = |k: &mut ContactKey| -> bool {
            let a = map[k.a as usize];
            if a == u32::MAX {
                return false;
            }
            k.a = a;
            if !k.is_wall() {
                let b = map[k.b as usize];
                if b == u32::MAX {
                    return false;
                }
                k.b = b;
            }
            true
        };
        self.contacts.retain_mut(|c| remap(&mut c.key));
        self.history.retain_mut(remap);
        self.neighbours.remap(&map);
        self.separations.clear(); // keyed by index: rebuilt by the next evaluation
        self.separation_budgets.clear();
        if self.forces_valid {
            let (p, rot) = (&mut self.particles, self.effects.rotation);
            let tally = Tally::of_list(
                &self.contacts,
                &p.pos,
                &self.periodic,
                rot,
                &mut p.force,
                &mut p.torque,
            );
            reduce_forces(
                &mut p.force,
                &mut p.torque,
                &mut self.walls,
                std::slice::from_ref(&tally),
                rot,
            );
            self.stats.contacts = self.contacts.len();
        }
        count
    }

    /// Total mass of the particles in the world.
    pub fn total_mass(&self) -> f64 {
        self.particles.mass.iter().sum()
    }
}
