//! MS–MS narrow phase: sub-sphere pairs of two clusters, found by a sweep along the line of
//! centres instead of all k_A × k_B pairs (an MS(729) pair was 531 441 sphere tests). Small
//! clusters take the direct double loop: for MS(8) the sweep's sort and searches cost more than
//! the 64 distance tests they save (ARCHITECTURE.md, on the MS–MS sweep).

use super::body::{ms_centre, within};
use super::contact_ball_ball::contact_ball_ball;
use super::geometry::ContactGeometry;
use super::key::ContactKey;
use super::sub_contact::{ball_sub, Sub};
use crate::math::{Mat3, Vec3};
use std::cell::RefCell;

/// One cluster in world coordinates: body-frame centres and radii, pose, bounding radius, and
/// the contact pass's world centres where it has them.
pub(crate) struct Cluster<'a> {
    pub centres: &'a [Vec3],
    pub radii: &'a [f64],
    pub pos: Vec3,
    pub rot: Mat3,
    pub bounding_radius: f64,
    pub world: Option<&'a [Vec3]>,
}

/// B's sub-spheres near A (projection, index, world centre, radius) and one sub-sphere of A's
/// hits: kept per thread, so a pair allocates nothing.
type Scratch = (Vec<(f64, usize, Vec3, f64)>, Vec<(usize, ContactGeometry)>);

thread_local! {
    static SCRATCH: RefCell<Scratch> = const { RefCell::new((Vec::new(), Vec::new())) };
}

/// Push the sub-contacts of A and B in (sub_a, sub_b) order, as the all-pairs loop would.
pub(crate) fn ms_ms_subs(
    a: &Cluster,
    b: &Cluster,
    key: impl Fn(usize, usize) -> ContactKey,
    out: &mut Vec<Sub>,
) {
    SCRATCH.with_borrow_mut(|(bl, hits)| {
        if a.radii.len() * b.radii.len() <= DIRECT_MAX {
            direct(a, b, key, out, bl)
        } else {
            sweep(a, b, key, out, bl, hits)
        }
    });
}

/// Pairs of sub-spheres up to which the direct loop is taken (measured).
const DIRECT_MAX: usize = 64;

/// B's sub-spheres that reach into A's bounding sphere, in index order: (index, world centre,
/// radius) in the first slots of `bl` (the projection unused); returns the largest radius.
fn near_b(a: &Cluster, b: &Cluster, bl: &mut Vec<(f64, usize, Vec3, f64)>) -> f64 {
    bl.clear();
    let mut rb_max: f64 = 0.0;
    for (t, &r) in b.radii.iter().enumerate() {
        let cw = ms_centre(b.world, b.centres, &b.pos, &b.rot, t);
        if within(&(cw - a.pos), r + a.bounding_radius) {
            bl.push((0.0, t, cw, r));
            rb_max = rb_max.max(r);
        }
    }
    rb_max
}

/// Every sub-sphere of A near B against every one of B near A, in (sub_a, sub_b) order.
fn direct(
    a: &Cluster,
    b: &Cluster,
    key: impl Fn(usize, usize) -> ContactKey,
    out: &mut Vec<Sub>,
    bl: &mut Vec<(f64, usize, Vec3, f64)>,
) {
    near_b(a, b, bl);
    if bl.is_empty() {
        return;
    }
    for (s, &r) in a.radii.iter().enumerate() {
        let cw = ms_centre(a.world, a.centres, &a.pos, &a.rot, s);
        if !within(&(cw - b.pos), r + b.bounding_radius) {
            continue;
        }
        for e in bl.iter() {
            ball_sub(key(s, e.1), contact_ball_ball(&cw, r, &e.2, e.3), out);
        }
    }
}

fn sweep(
    a: &Cluster,
    b: &Cluster,
    key: impl Fn(usize, usize) -> ContactKey,
    out: &mut Vec<Sub>,
    bl: &mut Vec<(f64, usize, Vec3, f64)>,
    hits: &mut Vec<(usize, ContactGeometry)>,
) {
    let d = b.pos - a.pos;
    let u = if d.norm_squared() > 0.0 {
        d.normalize()
    } else {
        Vec3::x()
    };
    // B's sub-spheres that reach into A's bounding sphere, sorted by their projection on u.
    let rb_max = near_b(a, b, bl);
    if bl.is_empty() {
        return;
    }
    for e in bl.iter_mut() {
        e.0 = e.2.dot(&u);
    }
    bl.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
    for (s, &r) in a.radii.iter().enumerate() {
        let cw = ms_centre(a.world, a.centres, &a.pos, &a.rot, s);
        if !within(&(cw - b.pos), r + b.bounding_radius) {
            continue;
        }
        let p = cw.dot(&u);
        let reach = r + rb_max;
        let lo = bl.partition_point(|e| e.0 < p - reach);
        hits.clear();
        for e in bl[lo..].iter().take_while(|e| e.0 <= p + reach) {
            if let Some(g) = contact_ball_ball(&cw, r, &e.2, e.3) {
                hits.push((e.1, g));
            }
        }
        hits.sort_by_key(|h| h.0);
        for &(t, g) in hits.iter() {
            ball_sub(key(s, t), Some(g), out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Quat;
    use rand_chacha::rand_core::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn uniform(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (rng.next_u64() as f64 / u64::MAX as f64)
    }

    /// The sweep finds exactly the sub-contacts of the all-pairs loop, in the same order.
    #[test]
    fn sweep_matches_all_pairs() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for case in 0..200 {
            let mut make = |n: usize| -> (Vec<Vec3>, Vec<f64>) {
                let c = (0..n)
                    .map(|_| {
                        Vec3::new(
                            uniform(&mut rng, -1.0, 1.0),
                            uniform(&mut rng, -1.0, 1.0),
                            uniform(&mut rng, -1.0, 1.0),
                        )
                    })
                    .collect();
                let r = (0..n).map(|_| uniform(&mut rng, 0.1, 0.6)).collect();
                (c, r)
            };
            let (ca, ra) = make(1 + case % 40);
            let (cb, rb) = make(1 + (case * 7) % 50);
            let bound = |c: &[Vec3], r: &[f64]| {
                c.iter()
                    .zip(r)
                    .map(|(c, r)| c.norm() + r)
                    .fold(0.0, f64::max)
            };
            let q = |rng: &mut ChaCha8Rng| {
                let axis = Vec3::new(
                    uniform(rng, -1.0, 1.0),
                    uniform(rng, -1.0, 1.0),
                    uniform(rng, -1.0, 1.0),
                );
                *Quat::from_scaled_axis(axis * 3.0)
                    .to_rotation_matrix()
                    .matrix()
            };
            let a = Cluster {
                centres: &ca,
                radii: &ra,
                pos: Vec3::zeros(),
                rot: q(&mut rng),
                bounding_radius: bound(&ca, &ra),
                world: None,
            };
            let dir = Vec3::new(
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
                uniform(&mut rng, -1.0, 1.0),
            );
            let b = Cluster {
                centres: &cb,
                radii: &rb,
                pos: dir.normalize() * uniform(&mut rng, 0.0, 3.5),
                rot: q(&mut rng),
                bounding_radius: bound(&cb, &rb),
                world: None,
            };
            let key = |s: usize, t: usize| ContactKey {
                a: 0,
                b: 1,
                sub_a: s as u32,
                sub_b: t as u32,
            };
            let mut fast = Vec::new();
            ms_ms_subs(&a, &b, key, &mut fast);
            // Both paths, whichever the sizes choose.
            let (mut swept, mut looped) = (Vec::new(), Vec::new());
            let (mut bl, mut hits) = (Vec::new(), Vec::new());
            sweep(&a, &b, key, &mut swept, &mut bl, &mut hits);
            direct(&a, &b, key, &mut looped, &mut bl);
            let mut brute = Vec::new();
            for s in 0..ca.len() {
                for t in 0..cb.len() {
                    let g = contact_ball_ball(
                        &(a.pos + a.rot * ca[s]),
                        ra[s],
                        &(b.pos + b.rot * cb[t]),
                        rb[t],
                    );
                    ball_sub(key(s, t), g, &mut brute);
                }
            }
            let keys = |v: &[Sub]| v.iter().map(|s| s.key).collect::<Vec<_>>();
            for found in [&fast, &swept, &looped] {
                assert_eq!(keys(found), keys(&brute), "case {case}");
                for (f, b) in found.iter().zip(&brute) {
                    assert_eq!(f.geom.overlap.to_bits(), b.geom.overlap.to_bits());
                    assert_eq!(f.geom.point, b.geom.point);
                    assert_eq!(f.geom.normal, b.geom.normal);
                }
            }
        }
    }
}
