//! Deterministic parallel reduction of contact forces onto particles.
//!
//! Contacts are sorted by key (a-major), so each particle's contacts as body A form one range;
//! its contacts as body B are listed by a stable counting sort. Each particle then sums its own
//! contributions in that fixed order, in parallel: the result is the same for any thread count.

use super::contacts::ContactRecord;
use super::particles::Particles;
use super::wall::Wall;
use crate::math::Vec3;
use rayon::prelude::*;

/// The reduction's index arrays, kept between calls (`StepBuffers`) so that they are refilled,
/// not allocated, every step.
#[derive(Default)]
pub(crate) struct Offsets {
    /// Each particle's range of contacts as body A.
    a_start: Vec<u32>,
    /// Each particle's range in `b_idx`.
    b_start: Vec<u32>,
    /// The counting sort's fill cursor per particle.
    fill: Vec<u32>,
    /// Contact indices grouped by body B.
    b_idx: Vec<u32>,
}

pub(crate) fn reduce_forces(
    p: &mut Particles,
    walls: &mut [Wall],
    contacts: &[ContactRecord],
    rot: bool,
    offsets: &mut Offsets,
) {
    let Offsets {
        a_start,
        b_start,
        fill,
        b_idx,
    } = offsets;
    let n = p.len();
    let zeroed = |v: &mut Vec<u32>, len: usize| {
        v.clear();
        v.resize(len, 0);
    };
    zeroed(a_start, n + 1);
    zeroed(b_start, n + 1);
    let b_count = b_start;
    for c in contacts {
        a_start[c.key.a as usize + 1] += 1;
        if !c.key.is_wall() {
            b_count[c.key.b as usize + 1] += 1;
        }
    }
    for k in 0..n {
        a_start[k + 1] += a_start[k];
        b_count[k + 1] += b_count[k];
    }
    let b_start = &*b_count;
    fill.clear();
    fill.extend_from_slice(b_start);
    zeroed(b_idx, b_start[n] as usize);
    for (ci, c) in contacts.iter().enumerate() {
        if !c.key.is_wall() {
            let b = c.key.b as usize;
            b_idx[fill[b] as usize] = ci as u32;
            fill[b] += 1;
        }
    }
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
                    ts += (c.geom.point - (pos[k] + c.shift)).cross(&c.force) - c.couple;
                }
            }
            *f = fs;
            *t = ts;
        });
    for w in walls.iter_mut() {
        w.force = Vec3::zeros();
        w.torque = Vec3::zeros();
    }
    for c in contacts.iter().filter(|c| c.key.is_wall()) {
        let w = &mut walls[c.key.wall_index()];
        w.force += c.force;
        w.torque += (c.geom.point - w.torque_point_world()).cross(&c.force) - c.couple;
    }
}
