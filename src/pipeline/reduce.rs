//! Deterministic parallel reduction of contact forces onto particles.
//!
//! Contacts are sorted by key (a-major), so each particle's contacts as body A form one run of
//! the list, all inside one parallel task of the contact pass: that task sums them into the
//! particle's force and torque as the kernel makes them ([`Tally::push`], [`Tally::take_a`]), and
//! keeps for each contact only what body B or the wall receives (52 B, not the 144-B record). The
//! reduction then adds those contributions to their bodies B in list order (in parallel by
//! ranges of B). Every particle sums the same terms in the same order as one serial pass over
//! the list would (A's terms, then B's): the result does not depend on the thread count or on
//! how the list was split into tasks.

use super::capacity::trim;
use super::task_size::PARTICLES_PER_TASK;
use crate::apparatus::periodic::Periodic;
use crate::apparatus::wall::Wall;
use crate::contact::key::ContactKey;
use crate::math::Vec3;
use crate::world::contact_list::ContactList;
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
        let mut t = Tally::default();
        t.reset(n, walls);
        t
    }

    /// Emptied, with room for `n` particle–particle contacts and `walls` wall contacts.
    pub(crate) fn reset(&mut self, n: usize, walls: usize) {
        self.acc = Default::default();
        self.b_of.clear();
        self.b_of.reserve(n);
        self.b_val.clear();
        self.b_val.reserve(n);
        self.walls.clear();
        self.walls.reserve(walls);
    }

    /// Spare room cut back where it is far above what was used (`capacity::trim`).
    pub(crate) fn trim(&mut self) {
        trim(&mut self.b_of);
        trim(&mut self.b_val);
        trim(&mut self.walls);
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

/// Add the body-B contributions of `tallies` (in list order) to `force` and `torque`, which
/// hold the body-A sums, and set the walls' force and torque.
///
/// The contributions are added where they point, in list order: each body B gets them in the
/// order of one serial pass over the list. With several threads, each task takes a range of
/// bodies B and walks all tallies for the entries that fall in it, so the order per body is the
/// same and the result does not depend on the thread count. (A counting sort by body B, as
/// before, made two random-access passes and a copy of every entry: at 9e4 particles it was
/// 6 % of a sphere bed's step.)
pub(crate) fn reduce_forces<T: AsRef<Tally> + Sync>(
    force: &mut [Vec3],
    torque: &mut [Vec3],
    walls: &mut [Wall],
    tallies: &[T],
    rot: bool,
) {
    let n = force.len();
    let threads = rayon::current_num_threads();
    let entries: usize = tallies.iter().map(|t| t.as_ref().b_of.len()).sum();
    if threads == 1 || entries < 4 * PARTICLES_PER_TASK {
        scatter(force, torque, 0, tallies, rot);
    } else {
        let width = n.div_ceil(threads).max(1);
        force
            .par_chunks_mut(width)
            .zip(torque.par_chunks_mut(width))
            .enumerate()
            .for_each(|(k, (f, t))| scatter(f, t, k * width, tallies, rot));
    }
    for w in walls.iter_mut() {
        w.force = Vec3::zeros();
        w.torque = Vec3::zeros();
    }
    for t in tallies {
        for (wi, f, point, couple) in &t.as_ref().walls {
            let w = &mut walls[*wi as usize];
            w.force += f;
            w.torque += (point - w.torque_point_world()).cross(f) - couple;
        }
    }
}

/// The entries of `tallies` for the bodies `first .. first + force.len()`, in list order, added
/// to those bodies' `force` and `torque`.
fn scatter<T: AsRef<Tally>>(
    force: &mut [Vec3],
    torque: &mut [Vec3],
    first: usize,
    tallies: &[T],
    rot: bool,
) {
    let len = force.len();
    for t in tallies {
        let t = t.as_ref();
        for (&b, (fb, tb)) in t.b_of.iter().zip(&t.b_val) {
            let k = (b as usize).wrapping_sub(first);
            if k < len {
                force[k] += fb;
                if rot {
                    torque[k] += tb;
                }
            }
        }
    }
}

impl AsRef<Tally> for Tally {
    fn as_ref(&self) -> &Tally {
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `tallies` tallies of `per` body-B entries each, bodies in 0..n, values of magnitudes from
    /// 1e-6 to 1e6 (so that a change in the order of the sums shows in the bits).
    fn tallies(n: u32, count: usize, per: usize) -> Vec<Tally> {
        let mut k = 11u64;
        let mut next = move || {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            k >> 11
        };
        let val = move |r: u64| {
            let u = (r % 2_000_001) as f64 / 1e6 - 1.0;
            u * 10f64.powi((r % 13) as i32 - 6)
        };
        (0..count)
            .map(|_| {
                let mut t = Tally::with_capacity(per, 0);
                for _ in 0..per {
                    t.b_of.push((next() % n as u64) as u32);
                    let v: Vec<f64> = (0..6).map(|_| val(next())).collect();
                    t.b_val
                        .push((Vec3::new(v[0], v[1], v[2]), Vec3::new(v[3], v[4], v[5])));
                }
                t
            })
            .collect()
    }

    /// The in-place reduction adds every body's terms in list order (against a plain serial
    /// loop over the tallies), bit for bit, whatever the thread count: the parallel path (by
    /// ranges of B) is taken here, with more entries than its threshold.
    #[test]
    fn body_b_terms_are_added_in_list_order_for_any_thread_count() {
        let n = 3000;
        let ts = tallies(n as u32, 9, 1000);
        assert!(ts.iter().map(|t| t.b_of.len()).sum::<usize>() > 4 * PARTICLES_PER_TASK);
        let start: Vec<Vec3> = (0..n)
            .map(|k| Vec3::new(k as f64 * 1e-3, 1.0, -0.5))
            .collect();
        let (mut f_ref, mut t_ref) = (start.clone(), start.clone());
        for t in &ts {
            for (&b, (fb, tb)) in t.b_of.iter().zip(&t.b_val) {
                f_ref[b as usize] += fb;
                t_ref[b as usize] += tb;
            }
        }
        // The check can fail: the same terms in the opposite order give other bits.
        let mut f_rev = start.clone();
        for t in ts.iter().rev() {
            for (&b, (fb, _)) in t.b_of.iter().zip(&t.b_val).rev() {
                f_rev[b as usize] += fb;
            }
        }
        assert_ne!(f_rev, f_ref, "the order of the sums must show in the bits");
        for threads in [1, 2, 3] {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            for rot in [true, false] {
                let (mut f, mut t) = (start.clone(), start.clone());
                pool.install(|| reduce_forces(&mut f, &mut t, &mut [], &ts, rot));
                assert_eq!(f, f_ref, "{threads} threads");
                let want = if rot { &t_ref } else { &start };
                assert_eq!(&t, want, "{threads} threads, rot {rot}");
            }
        }
    }
}
