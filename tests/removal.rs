//! Removal: survivors are unaffected by removing particles they do not touch (bit-identical to a
//! world that never had them, contact history included), mass is conserved in a discharge
//! through an opened orifice (in bed + removed = initial), and the log is consistent.

mod common;
use common::*;
use dem_shapes::apparatus::{Region, RemovalRule, Wall};
use dem_shapes::math::Vec3;
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

/// Two separate piles falling onto a floor; pile 1 inserted at random at x < 7 mm, pile 2 the
/// same particles shifted by 27 mm in x. With `both`, the particles of the two piles alternate
/// in index order.
fn piles(both: bool) -> World {
    let mut w = study_world(4e-6, Vec3::new(0.0, 0.0, -50.0), 0.5, 0.45, 0.3, 0.56);
    let sh = [
        w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 6.0).unwrap())),
        w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap())),
        w.add_shape(Shape::MultiSphere(
            MultiSphere::cube(2, 2e-3, false).unwrap(),
        )),
    ];
    // Pile 1 from the insertion itself (in a scratch world with the same shapes).
    let mut scratch = w.clone();
    let region = Region::Box {
        lo: Vec3::zeros(),
        hi: Vec3::new(7e-3, 7e-3, 8e-3),
    };
    for (k, &s) in sh.iter().enumerate() {
        scratch
            .insert_random(s, 0, 4, &region, k as u64, 5000)
            .unwrap();
    }
    let p = &scratch.particles;
    for i in 0..p.len() {
        let (s, x, q) = (p.shape[i] as usize, p.pos[i], p.quat[i]);
        w.add_particle(s, 0, x, q, Vec3::zeros(), Vec3::zeros())
            .unwrap();
        if both {
            let x2 = x + Vec3::new(27e-3, 0.0, 0.0);
            w.add_particle(s, 0, x2, q, Vec3::zeros(), Vec3::zeros())
                .unwrap();
        }
    }
    floor(&mut w);
    w
}

#[test]
fn removing_a_separate_pile_leaves_the_other_bit_identical() {
    let (mut a, mut b) = (piles(true), piles(false));
    let pile2 = Region::Box {
        lo: Vec3::new(20e-3, -1.0, -1.0),
        hi: Vec3::new(1.0, 1.0, 1.0),
    };
    let keep: Vec<usize> = (0..a.particles.len()).step_by(2).collect();
    let same = |a: &World, b: &World, idx: &[usize]| {
        for (kb, &ka) in idx.iter().enumerate() {
            assert_eq!(a.particles.pos[ka], b.particles.pos[kb]);
            assert_eq!(a.particles.quat[ka], b.particles.quat[kb]);
            assert_eq!(a.particles.vel[ka], b.particles.vel[kb]);
            assert_eq!(a.particles.force[ka], b.particles.force[kb]);
            assert_eq!(a.particles.torque[ka], b.particles.torque[kb]);
        }
    };
    a.step(4000).unwrap();
    b.step(4000).unwrap();
    same(&a, &b, &keep);
    // Springs of pile 1 before the removal, by the stable ids of their particles.
    let by_id = |w: &World| -> Vec<((u64, u64, u32, u32), Vec3)> {
        let mut v: Vec<_> = w
            .history
            .tangential()
            .iter()
            .filter(|(k, _)| !k.is_wall() && w.particles.pos[k.a as usize].x < 20e-3)
            .map(|(k, s)| {
                let id = |i: u32| w.particles.id[i as usize];
                ((id(k.a), id(k.b), k.sub_a, k.sub_b), *s)
            })
            .collect();
        v.sort_by_key(|x| x.0);
        v
    };
    let before = by_id(&a);
    assert!(
        before.len() >= 2 && before.iter().all(|(_, s)| s.norm() > 0.0),
        "pile 1 must have particle contacts with loaded springs ({:?})",
        before
    );
    let m0 = a.total_mass();
    let removed = a.remove_in_region(&pile2, true).unwrap();
    assert_eq!(removed, keep.len());
    assert_eq!(a.particles.len(), b.particles.len());
    assert_eq!(by_id(&a), before, "surviving springs must be kept");
    assert!(((a.total_mass() + a.removal.log.total_mass - m0) / m0).abs() < 1e-15);
    // Ids are the insertion numbers of the survivors (even ones).
    let ids: Vec<u64> = keep.iter().map(|&i| i as u64).collect();
    assert_eq!(a.particles.id, ids);
    let all: Vec<usize> = (0..b.particles.len()).collect();
    // Forces were re-reduced without the removed pile: identical to the world without it.
    same(&a, &b, &all);
    a.step(400).unwrap();
    b.step(400).unwrap();
    same(&a, &b, &all);
    assert_eq!(a.contacts.len(), b.contacts.len());
}

#[test]
fn discharge_through_an_opened_orifice_conserves_mass() {
    let mut w = study_world(4e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.5, 0.3);
    let s = w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap()));
    let c = Vec3::zeros();
    // A funnel open at the bottom (orifice radius 4 mm), closed by a plate until t = 4 ms.
    w.add_wall(Wall::frustum(c, Vec3::z(), 4e-3, 10e-3, 15e-3, false, false, 1).unwrap())
        .unwrap();
    let plate = w
        .add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1))
        .unwrap();
    let fill = Region::Frustum {
        centre: c,
        z0: 0.0,
        z1: 15e-3,
        r0: 4e-3,
        r1: 10e-3,
    };
    w.insert_random(s, 0, 60, &fill, 5, 2000).unwrap();
    let m0 = w.total_mass();
    w.set_wall_active(plate, false, Some(4e-3)).unwrap();
    // Remove what falls 1.5 mm below the orifice, checked every 10 steps.
    w.add_removal_rule(RemovalRule {
        region: Region::HalfSpace {
            point: Vec3::new(0.0, 0.0, -1.5e-3),
            normal: -Vec3::z(),
        },
        inside: true,
        every: 10,
    })
    .unwrap();
    for _ in 0..30 {
        w.step(500).unwrap();
        let log = &w.removal.log;
        let rel = (w.total_mass() + log.total_mass - m0) / m0;
        assert!(rel.abs() < 1e-13, "mass balance off by {rel:e}");
        let logged: f64 = log.mass.iter().sum();
        assert!((logged - log.total_mass).abs() <= 1e-15 * m0);
        let count: u64 = log.count.iter().sum();
        assert_eq!(count as usize + w.particles.len(), 60);
        assert_eq!(log.ids.len() as u64, count);
        // Before the orifice opens nothing leaves.
        assert!(log.time.iter().all(|&t| t > 4e-3));
        // Events only on the rule's steps.
        for &t in &log.time {
            let step = (t / w.dt()).round() as u64;
            assert_eq!(step % 10, 0, "removal at step {step}");
        }
        // No survivor has a centre in the removal half-space.
        assert!(w.particles.pos.iter().all(|x| x.z >= -1.5e-3));
    }
    let log = &w.removal.log;
    assert!(log.ids.len() >= 10, "only {} discharged", log.ids.len());
    // Removed and remaining ids partition the inserted ones.
    let mut all: Vec<u64> = log.ids.iter().chain(&w.particles.id).copied().collect();
    all.sort_unstable();
    assert_eq!(all, (0..60).collect::<Vec<u64>>());
}

#[test]
fn removal_checks_its_arguments() {
    let mut w = piles(false);
    assert!(w.remove_particles(&[w.particles.len()]).is_err());
    assert!(w
        .add_removal_rule(RemovalRule {
            region: Region::Box {
                lo: Vec3::zeros(),
                hi: Vec3::zeros()
            },
            inside: true,
            every: 1
        })
        .is_err());
    assert!(w
        .add_removal_rule(RemovalRule {
            region: Region::HalfSpace {
                point: Vec3::zeros(),
                normal: Vec3::z()
            },
            inside: true,
            every: 0
        })
        .is_err());
    assert_eq!(w.remove_particles(&[0, 0, 3]).unwrap(), 2);
    assert_eq!(w.removal.log.count, vec![2]);
}
