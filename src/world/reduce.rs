//! Deterministic parallel reduction of contact forces onto particles.
//!
//! Contacts are sorted by key (a-major), so each particle's contacts as body A form one run of
//! the list, all inside one parallel task of the contact pass: that task sums them into the
//! particle's force and torque as the kernel makes them ([`Tally::push`], [`Tally::take_a`]), and
//! keeps for each contact only what body B or the wall receives (52 B, not the 144-B record). The
//! reduction then sorts those contributions by body B (a stable counting sort, so each B gets
//! them in list order) and adds them in parallel. Every particle sums the same terms in the
//! same order as one serial pass over the list would (A's terms, then B's): the result does not
//! depend on the thread count or on how the list was split into tasks.

use super::contact_list::ContactList;
use super::contacts::ContactKey;
use super::periodic::Periodic;
use super::wall::Wall;
use crate::math::Vec3;
use rayon::prelude::*;

/// What a task of the contact pass hands the reduction: its particles' sums as body A are
/// accumulated contact by contact (`push`, then `take_a` after each particle) and written into
/// their force and torque by the task; the contributions to the bodies B and the walls are kept.
#[derive(Default)]
pub(crate) struct Tally {
    /// The running sums of the current body A: force, torque.
    acc: (Vec3, Vec3),
    /// Body B of every particle–particle contact, in list order.
    b_of: Vec<u32>,
    /// Force and torque on that body B (zero torque without rotation).
    b_val: Vec<(Vec3, Vec3)>,
    /// Wall contacts in list order: wall index, force on the wall, contact point, couple on A.
    walls: Vec<(u32, Vec3, Vec3, Vec3)>,
}

impl Tally {
    /// Room for `n` particle–particle contacts and `walls` wall contacts.
    pub(crate) fn with_capacity(n: usize, walls: usize) -> Tally {
        Tally {
            b_of: Vec::with_capacity(n),
            b_val: Vec::with_capacity(n),
            walls: Vec::with_capacity(walls),
            ..Default::default()
        }
    }

    /// Contacts tallied (particle–particle and wall).
    pub(crate) fn len(&self) -> usize {
        self.b_of.len() + self.walls.len()
    }

    /// One contact of the current body A: `force` on B (A gets −force), `couple` on A (B gets
    /// −couple), at `point`, with `ra` = point − x_A and `rb` = point − x_B (B's image at the
    /// contact; unused for a wall).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn push(
        &mut self,
        key: &ContactKey,
        point: &Vec3,
        ra: &Vec3,
        rb: &Vec3,
        force: &Vec3,
        couple: &Vec3,
        rot: bool,
    ) {
        self.acc.0 -= force;
        if rot {
            self.acc.1 += couple - ra.cross(force);
        }
        if key.is_wall() {
            let w = key.wall_index() as u32;
            self.walls.push((w, *force, *point, *couple));
            return;
        }
        let t = if rot {
            rb.cross(force) - couple
        } else {
            Vec3::zeros()
        };
        self.b_of.push(key.b);
        self.b_val.push((*force, t));
    }

    /// The current body A's force and torque; the sums restart at zero for the next.
    #[inline]
    pub(crate) fn take_a(&mut self) -> (Vec3, Vec3) {
        std::mem::take(&mut self.acc)
    }

    /// Every particle's body-A sums of a whole key-sorted list into `force` and `torque` (zero
    /// for a particle without contacts as A), and the tally of the rest: the serial counterpart
    /// of the contact pass's tallies, for a list changed outside it (removals).
    pub(crate) fn of_list(
        recs: &ContactList,
        pos: &[Vec3],
        periodic: &Periodic,
        rot: bool,
        force: &mut [Vec3],
        torque: &mut [Vec3],
    ) -> Tally {
        force.fill(Vec3::zeros());
        torque.fill(Vec3::zeros());
        let mut t = Tally::with_capacity(recs.len(), 0);
        for run in recs
            .runs()
            .iter()
            .flat_map(|r| r.chunk_by(|x, y| x.key.a == y.key.a))
        {
            for c in run {
                let (a, b) = (c.key.a as usize, c.key.b as usize);
                let p = c.geom.point;
                let rb = if c.key.is_wall() {
                    Vec3::zeros()
                } else {
                    // B's image at the contact: the minimum image of B about the point, the
                    // shift the pair was evaluated with (a particle size is far below a period).
                    let shift = if periodic.any() {
                        periodic.shift(&(pos[b] - p))
                    } else {
                        Vec3::zeros()
                    };
                    p - (pos[b] + shift)
                };
                t.push(&c.key, &p, &(p - pos[a]), &rb, &c.force, &c.couple, rot);
            }
            let a = run[0].key.a as usize;
            (force[a], torque[a]) = t.take_a();
        }
        t
    }
}

/// The reduction's arrays, kept between calls (`StepBuffers`) so that they are refilled, not
/// allocated, every step.
#[derive(Default)]
pub(crate) struct Offsets {
    /// Each particle's range in `b_sorted`.
    b_start: Vec<u32>,
    /// The counting sort's fill cursor per particle.
    fill: Vec<u32>,
    /// The body-B contributions grouped by body B, in list order within a group.
    b_sorted: Vec<(Vec3, Vec3)>,
}

/// Add the body-B contributions of `tallies` (in list order) to `force` and `torque`, which
/// hold the body-A sums, and set the walls' force and torque.
pub(crate) fn reduce_forces(
    force: &mut [Vec3],
    torque: &mut [Vec3],
    walls: &mut [Wall],
    tallies: &[Tally],
    rot: bool,
    offsets: &mut Offsets,
) {
    let n = force.len();
    let Offsets {
        b_start,
        fill,
        b_sorted,
    } = offsets;
    b_start.clear();
    b_start.resize(n + 1, 0);
    for t in tallies {
        for &b in &t.b_of {
            b_start[b as usize + 1] += 1;
        }
    }
    for k in 0..n {
        b_start[k + 1] += b_start[k];
    }
    fill.clear();
    fill.extend_from_slice(&b_start[..n]);
    b_sorted.resize(b_start[n] as usize, (Vec3::zeros(), Vec3::zeros()));
    for t in tallies {
        for (&b, v) in t.b_of.iter().zip(&t.b_val) {
            let f = &mut fill[b as usize];
            b_sorted[*f as usize] = *v;
            *f += 1;
        }
    }
    let (b_start, b_sorted) = (&*b_start, &*b_sorted);
    (force, torque)
        .into_par_iter()
        .with_min_len(super::step::PARTICLES_PER_TASK)
        .enumerate()
        .for_each(|(k, (f, t))| {
            for (fb, tb) in &b_sorted[b_start[k] as usize..b_start[k + 1] as usize] {
                *f += fb;
                if rot {
                    *t += tb;
                }
            }
        });
    for w in walls.iter_mut() {
        w.force = Vec3::zeros();
        w.torque = Vec3::zeros();
    }
    for t in tallies {
        for (wi, f, point, couple) in &t.walls {
            let w = &mut walls[*wi as usize];
            w.force += f;
            w.torque += (point - w.torque_point_world()).cross(f) - couple;
        }
    }
}
