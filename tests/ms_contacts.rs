//! Multi-sphere contacts against an all-pairs check over sub-spheres: in a dense, periodic
//! flow of MS(8) and MS(27) clusters on a floor, at every checked step, the contact pass finds
//! exactly the overlapping sub-sphere pairs (particle–particle across the period too, and
//! particle–floor), with their overlaps. (The pass works from cached world centres of the
//! clusters where a body is not a periodic image.)

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape};
use std::collections::BTreeMap;

#[test]
fn ms_contacts_equal_an_all_pairs_check_over_sub_spheres() {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.5, 0.3);
    let shapes = [
        w.add_shape(Shape::MultiSphere(
            MultiSphere::cube(2, 2e-3, false).unwrap(),
        )),
        w.add_shape(Shape::MultiSphere(
            MultiSphere::cube(3, 2e-3, false).unwrap(),
        )),
    ];
    let (nx, ny, nz) = (5, 4, 5);
    let pitch = 2.3e-3;
    let period = ny as f64 * pitch;
    w.set_periodic(1, 0.0, period).unwrap();
    let mut k = 0u64;
    let mut rnd = || {
        k = k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (k >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for i in 0..nx {
        for j in 0..ny {
            for l in 0..nz {
                let p = Vec3::new(i as f64, j as f64 + 0.5, l as f64) * pitch
                    + Vec3::new(1.5e-3, 0.0, 1.5e-3);
                let q = Quat::from_scaled_axis(Vec3::new(rnd(), rnd(), rnd()) * 6.0);
                let v = Vec3::new(rnd(), rnd(), rnd()) * 0.6;
                let s = shapes[(i + j + l) % 2];
                w.add_particle(s, 0, p, q, v, Vec3::zeros()).unwrap();
            }
        }
    }
    floor(&mut w);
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
