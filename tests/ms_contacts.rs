//! Multi-sphere contacts against an all-pairs check over sub-spheres: in a dense, periodic
//! flow of MS(8) and MS(27) clusters on a floor, at every checked step, the contact pass finds
//! exactly the overlapping sub-sphere pairs (particle–particle across the period too, and
//! particle–floor), with their overlaps. (The pass works from cached world centres of the
//! clusters where a body is not a periodic image.)

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;
use std::collections::BTreeMap;

/// A 5 × 4 × 5 lattice of `shapes` (in turn) at `pitch`, randomly turned and thrown at up to
/// 0.3 m/s, periodic in y (one lattice row per pitch), on a floor; returns the period.
fn periodic_flow(w: &mut World, shapes: &[usize], pitch: f64) -> f64 {
    let (nx, ny, nz) = (5, 4, 5);
    let period = ny as f64 * pitch;
    w.set_periodic(1, 0.0, period).unwrap();
    let mut rnd = uniform_sequence();
    for i in 0..nx {
        for j in 0..ny {
            for l in 0..nz {
                let p = Vec3::new(i as f64, j as f64 + 0.5, l as f64) * pitch
                    + Vec3::new(1.5e-3, 0.0, 1.5e-3);
                let q = Quat::from_scaled_axis(Vec3::new(rnd(), rnd(), rnd()) * 6.0);
                let v = Vec3::new(rnd(), rnd(), rnd()) * 0.6;
                let s = shapes[(i + j + l) % shapes.len()];
                w.add_particle(s, 0, p, q, v, Vec3::zeros()).unwrap();
            }
        }
    }
    floor(w);
    period
}

fn ms(k: usize) -> Shape {
    Shape::MultiSphere(MultiSphere::cube(k, 2e-3, false).unwrap())
}

#[test]
fn ms_contacts_equal_an_all_pairs_check_over_sub_spheres() {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.5, 0.3);
    let shapes = [w.add_shape(ms(2)), w.add_shape(ms(3))];
    let period = periodic_flow(&mut w, &shapes, 2.3e-3);
    let n = w.particles.len();
    let (mut pairs_seen, mut across, mut floor_seen) = (0, 0, 0);
    for _ in 0..30 {
        w.step(100).unwrap();
        // All pairs of sub-spheres, from the positions and orientations alone.
        let p = &w.particles;
        let subs = |i: usize| -> Vec<(Vec3, f64)> {
            let Shape::MultiSphere(ms) = &w.shapes[p.shape[i] as usize].shape else {
                unreachable!()
            };
            let r = p.quat[i].to_rotation_matrix();
            ms.centres
                .iter()
                .zip(&ms.radii)
                .map(|(c, &rad)| (p.pos[i] + r * c, rad))
                .collect()
        };
        let all: Vec<_> = (0..n).map(subs).collect();
        let mut want = BTreeMap::new();
        for a in 0..n {
            for b in a + 1..n {
                let mut d = p.pos[b] - p.pos[a];
                d.y -= period * (d.y / period).round();
                let shift = d - (p.pos[b] - p.pos[a]);
                for (s, (ca, ra)) in all[a].iter().enumerate() {
                    for (t, (cb, rb)) in all[b].iter().enumerate() {
                        let overlap = ra + rb - (cb + shift - ca).norm();
                        if overlap > 0.0 {
                            want.insert((a, b, s, t), (overlap, shift.y != 0.0));
                        }
                    }
                }
            }
            for (s, (c, r)) in all[a].iter().enumerate() {
                if c.z < *r {
                    want.insert((a, usize::MAX, s, 0), (r - c.z, false));
                }
            }
        }
        let mut got = BTreeMap::new();
        for c in w.contacts.iter() {
            let b = if c.key.is_wall() {
                usize::MAX
            } else {
                c.key.b as usize
            };
            let key = (
                c.key.a as usize,
                b,
                c.key.sub_a as usize,
                c.key.sub_b as usize,
            );
            got.insert(key, c.geom.overlap);
        }
        assert_eq!(
            got.keys().collect::<Vec<_>>(),
            want.keys().collect::<Vec<_>>(),
            "step {}",
            w.steps
        );
        for (key, (overlap, periodic)) in &want {
            let g = got[key];
            assert!(
                (g - overlap).abs() <= 1e-12 * 1e-3,
                "{key:?}: {g} against {overlap}"
            );
            if key.1 == usize::MAX {
                floor_seen += 1;
            } else {
                pairs_seen += 1;
                across += *periodic as usize;
            }
        }
    }
    assert!(
        pairs_seen > 500 && across > 20 && floor_seen > 100,
        "{pairs_seen} sub-contacts, {across} across the period, {floor_seen} on the floor"
    );
}

/// The contact pass's cached world centres change no result: a periodic flow of MS(8), MS(27),
/// blocky SQs and spheres (MS–MS, MS–SQ, MS–sphere and MS–wall contacts, across the period too)
/// is bit for bit the same run with every centre made on the spot.
#[test]
fn cached_ms_centres_give_the_same_run_bit_for_bit() {
    let run = |uncached: bool| {
        let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.5, 0.3);
        let shapes = [
            w.add_shape(ms(2)),
            w.add_shape(Shape::Superquadric(
                Superquadric::cube(0.8e-3, 6.0).unwrap(),
            )),
            w.add_shape(ms(3)),
            w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap())),
        ];
        periodic_flow(&mut w, &shapes, 2.85e-3);
        w.ms_centres_uncached = uncached;
        let mut kinds = [0usize; 3]; // MS–MS, MS with SQ or sphere, MS–wall
        for _ in 0..40 {
            w.step(500).unwrap();
            let p = &w.particles;
            let is_ms = |i: u32| p.shape[i as usize] == 0 || p.shape[i as usize] == 2;
            for c in w.contacts.iter() {
                match (is_ms(c.key.a), c.key.is_wall() || is_ms(c.key.b)) {
                    (true, true) if c.key.is_wall() => kinds[2] += 1,
                    (true, true) => kinds[0] += 1,
                    (true, false) | (false, true) if !c.key.is_wall() => kinds[1] += 1,
                    _ => {}
                }
            }
        }
        let p = &w.particles;
        let mut bits: Vec<u64> = Vec::new();
        for k in 0..p.len() {
            for v in [&p.pos[k], &p.vel[k], &p.omega[k], &p.force[k], &p.torque[k]] {
                bits.extend(v.iter().map(|x| x.to_bits()));
            }
            bits.extend(p.quat[k].coords.iter().map(|x| x.to_bits()));
        }
        (bits, kinds)
    };
    let (cached, kinds) = run(false);
    let (uncached, _) = run(true);
    assert!(kinds.iter().all(|&k| k > 40), "contacts by kind {kinds:?}");
    assert!(cached == uncached, "the cache changed the run");
}
