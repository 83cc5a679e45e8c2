//! Random insertion without overlap: n particles of one shape at uniformly random centres and
//! uniformly random orientations inside a region, deterministic for a seed.
//!
//! A candidate is accepted when its bounding sphere lies inside the region, and it touches no
//! particle and no active wall *as the contact detector sees it*: bounding spheres first (a cell
//! grid of the particles placed so far, periodic-aware), then the engine's own narrow phase
//! (`pair_geometry`: midway solve for SQs, sub-spheres for MSs; `wall_geometry`), both through
//! `contact_probe.rs`, so blocky shapes pack tighter than bounding spheres allow and the first
//! force evaluation finds no contact. The random stream is ChaCha8 seeded with `seed` (a fixed, portable algorithm); the
//! procedure is sequential, so the result does not depend on the thread count.

use super::contact_probe::{for_each_wall_contact, ProbeCells};
use super::region::Region;
use crate::contact::sub_contact::Sub;
use crate::error::{DemError, DemResult};
use crate::math::{Quat, Vec3};
use crate::world::settings::StepStats;
use crate::world::world::World;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::ops::ControlFlow;

/// Uniform in [0, 1) from the top 53 bits (independent of any distribution crate's version).
#[inline]
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniformly random rotation (Shoemake 1992).
fn random_quat(rng: &mut ChaCha8Rng) -> Quat {
    let (u1, u2, u3) = (unit(rng), unit(rng), unit(rng));
    let tau = std::f64::consts::TAU;
    let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
    Quat::from_quaternion(nalgebra::Quaternion::new(
        b * (tau * u3).cos(),
        a * (tau * u2).sin(),
        a * (tau * u2).cos(),
        b * (tau * u3).sin(),
    ))
}

/// Region draws per attempt before the attempt counts as failed (thin regions).
const DRAWS: usize = 64;

impl World {
    /// Insert `n` particles of `shape` / `material` at random non-overlapping positions and
    /// random orientations inside `region` (bounded kinds only), at rest. At most
    /// `max_attempts` candidates are tried per particle; if one does not fit, nothing is
    /// inserted and the error says how many fitted. Returns the new indices.
    pub fn insert_random(
        &mut self,
        shape: usize,
        material: usize,
        n: usize,
        region: &Region,
        seed: u64,
        max_attempts: u32,
    ) -> DemResult<std::ops::Range<usize>> {
        if shape >= self.shapes.len() {
            return Err(DemError::invalid(
                "shape",
                shape,
                &format!("must be an existing shape id in [0, {})", self.shapes.len()),
            ));
        }
        if material >= self.materials.len() {
            return Err(DemError::invalid(
                "material",
                material,
                &format!(
                    "must be an existing material id in [0, {})",
                    self.materials.len()
                ),
            ));
        }
        region.validate()?;
        let Some((lo, hi)) = region.bounds() else {
            return Err(DemError::invalid(
                "region",
                "a half-space",
                "must be bounded (box, cylinder or frustum)",
            ));
        };
        if max_attempts == 0 {
            return Err(DemError::invalid("max_attempts", 0, "must be >= 1"));
        }
        let r = self.shapes[shape].bounding_radius;
        let rmax = self.cutoff().0.max(r);
        let mut cells = ProbeCells::new(self, rmax);
        for k in 0..self.particles.len() {
            cells.insert(self, k);
        }
        let (n0, id0) = (self.particles.len(), self.next_id);
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let mut subs = Vec::new();
        let mut stats = StepStats::default();
        for placed in 0..n {
            let mut ok = false;
            'attempts: for _ in 0..max_attempts {
                let mut x = None;
                for _ in 0..DRAWS {
                    let c = Vec3::new(
                        lo.x + (hi.x - lo.x) * unit(&mut rng),
                        lo.y + (hi.y - lo.y) * unit(&mut rng),
                        lo.z + (hi.z - lo.z) * unit(&mut rng),
                    );
                    if region.depth(&c) >= r {
                        x = Some(c);
                        break;
                    }
                }
                let Some(x) = x else { continue };
                let q = random_quat(&mut rng);
                let m = self.add_particle(shape, material, x, q, Vec3::zeros(), Vec3::zeros())?;
                let any = |_: usize, _: &[Sub]| ControlFlow::Break(());
                let clash = cells
                    .for_each_contact(self, m, &mut subs, &mut stats, any)
                    .is_break()
                    || for_each_wall_contact(self, m, &mut subs, any).is_break();
                if clash {
                    self.particles.truncate(m);
                    self.next_id -= 1;
                    continue 'attempts;
                }
                cells.insert(self, m);
                ok = true;
                break;
            }
            if !ok {
                self.particles.truncate(n0);
                self.next_id = id0;
                return Err(DemError::invalid(
                    "n",
                    n,
                    &format!(
                        "only {placed} of {n} particles fitted in the region \
                         ({max_attempts} attempts failed for the next one): ask for at most \
                         {placed}, enlarge the region or raise max_attempts"
                    ),
                ));
            }
        }
        self.invalidate();
        Ok(n0..n0 + n)
    }
}
