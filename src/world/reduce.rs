//! Deterministic parallel reduction of contact forces onto particles.
//!
//! Contacts are sorted by key (a-major), so each particle's contacts as body A form one range;
//! its contacts as body B are listed by a stable counting sort. Each particle then sums its own
//! contributions in that fixed order, in parallel: the result is the same for any thread count.

use super::contacts::ContactRecord;
use super::particles::Particles;
use super::periodic::Periodic;
use super::wall::Wall;
use crate::math::Vec3;
use rayon::prelude::*;

/// The reduction's index arrays, kept between calls (`StepBuffers`) so that they are refilled,
/// not allocated, every step. They are counted (`begin`, `count`) while the contact list is laid
/// out, a run of records at a time while that run is still in cache: the reduction then makes
/// no pass over the whole list (144 B a record) just to read keys.
#[derive(Default)]
pub(crate) struct Offsets {
    /// Each particle's range of contacts as body A (counts until `reduce_forces` sums them).
    a_start: Vec<u32>,
    /// Each particle's range in `b_idx` (counts, likewise).
    b_start: Vec<u32>,
    /// The counting sort's fill cursor per particle.
    fill: Vec<u32>,
    /// Body B of every contact in list order (`u32::MAX` for a wall).
    b_of: Vec<u32>,
    /// Contact indices grouped by body B.
    b_idx: Vec<u32>,
    /// Indices of the wall contacts.
    wall_idx: Vec<u32>,
}

impl Offsets {
    /// Start counting a contact list of `n` particles.
    pub(crate) fn begin(&mut self, n: usize) {
        for v in [&mut self.a_start, &mut self.b_start] {
            v.clear();
            v.resize(n + 1, 0);
        }
        self.b_of.clear();
        self.wall_idx.clear();
    }

    /// Count the next run of the contact list (runs come in list order).
    pub(crate) fn count(&mut self, recs: &[ContactRecord]) {
        for c in recs {
            self.a_start[c.key.a as usize + 1] += 1;
            if c.key.is_wall() {
                self.wall_idx.push(self.b_of.len() as u32);
                self.b_of.push(u32::MAX);
            } else {
                self.b_start[c.key.b as usize + 1] += 1;
                self.b_of.push(c.key.b);
            }
        }
    }
}

pub(crate) fn reduce_forces(
    p: &mut Particles,
    walls: &mut [Wall],
    contacts: &[ContactRecord],
    periodic: &Periodic,
    rot: bool,
    offsets: &mut Offsets,
) {
    debug_assert_eq!(offsets.b_of.len(), contacts.len(), "offsets not counted");
    let Offsets {
        a_start,
        b_start,
        fill,
        b_of,
        b_idx,
        wall_idx,
    } = offsets;
    let n = p.len();
    for k in 0..n {
        a_start[k + 1] += a_start[k];
        b_start[k + 1] += b_start[k];
    }
    fill.clear();
    fill.extend_from_slice(&b_start[..n]);
    b_idx.resize(b_start[n] as usize, 0);
    for (ci, &b) in b_of.iter().enumerate() {
        if b != u32::MAX {
            let f = &mut fill[b as usize];
            b_idx[*f as usize] = ci as u32;
            *f += 1;
        }
    }
    let b_start = &*b_start;
    let (a_start, b_idx, pos) = (&*a_start, &*b_idx, &p.pos);
    (&mut p.force, &mut p.torque)
        .into_par_iter()
        .with_min_len(super::step::PARTICLES_PER_TASK)
        .enumerate()
        .for_each(|(k, (f, t))| {
            let (mut fs, mut ts) = (Vec3::zeros(), Vec3::zeros());
            for c in &contacts[a_start[k] as usize..a_start[k + 1] as usize] {
                fs -= c.force;
                if rot {
                    ts += c.couple - (c.geom.point - pos[k]).cross(&c.force);
                }
            }
            for &ci in &b_idx[b_start[k] as usize..b_start[k + 1] as usize] {
                let c = &contacts[ci as usize];
                fs += c.force;
                if rot {
                    // B's image at the contact: the shift the pair was evaluated with (the
                    // contact point is within a particle size of it, far less than a period).
                    let shift = if periodic.any() {
                        periodic.shift(&(pos[k] - c.geom.point))
                    } else {
                        Vec3::zeros()
                    };
                    ts += (c.geom.point - (pos[k] + shift)).cross(&c.force) - c.couple;
                }
            }
            *f = fs;
            *t = ts;
        });
    for w in walls.iter_mut() {
        w.force = Vec3::zeros();
        w.torque = Vec3::zeros();
    }
    for &ci in wall_idx.iter() {
        let c = &contacts[ci as usize];
        let w = &mut walls[c.key.wall_index()];
        w.force += c.force;
        w.torque += (c.geom.point - w.torque_point_world()).cross(&c.force) - c.couple;
    }
}
