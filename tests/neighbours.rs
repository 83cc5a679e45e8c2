//! The Verlet list with skin never misses a contact: at every step of a fast, dense, random
//! sphere flow the contacts found equal an all-pairs check.

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{Shape, Sphere};

#[test]
fn neighbour_list_finds_every_contact_and_rebuilds_rarely() {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.9, 0.3);
    let s = w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap()));
    let mut rnd = uniform_sequence();
    for i in 0..6 {
        for j in 0..6 {
            for l in 0..6 {
                let p = Vec3::new(i as f64, j as f64, l as f64) * 2.05e-3 + Vec3::repeat(1.5e-3);
                let v = Vec3::new(rnd(), rnd(), rnd()) * 2.0; // up to 1 m/s
                w.add_particle(s, 0, p, Quat::identity(), v, Vec3::zeros())
                    .unwrap();
            }
        }
    }
    floor(&mut w);
    let n = w.particles.len();
    let mut rebuilds = 0;
    let mut max_contacts = 0;
    for _ in 0..1500 {
        w.step(1).unwrap();
        rebuilds += w.stats.neighbour_rebuild as usize;
        let pos = &w.particles.pos;
        let mut brute = 0;
        for a in 0..n {
            for b in a + 1..n {
                if (pos[a] - pos[b]).norm() < 2e-3 {
                    brute += 1;
                }
            }
        }
        assert_key_order(&w);
        let found = w.contacts.iter().filter(|c| !c.key.is_wall()).count();
        assert_eq!(
            found, brute,
            "step {}: list found {found}, all-pairs {brute}",
            w.steps
        );
        max_contacts = max_contacts.max(found);
    }
    assert!(
        max_contacts > 20,
        "the flow must be dense enough to test ({max_contacts})"
    );
    assert!(
        rebuilds > 1 && rebuilds < 500,
        "rebuilt {rebuilds} times in 1500 steps"
    );
}

/// The force reduction and next step's history lookups rely on the contact list being sorted by
/// key (particle A, then B with walls after particles, then sub-contacts), with the springs in
/// the same order and only for live contacts.
fn assert_key_order(w: &dem_shapes::world::World) {
    let keys: Vec<_> = w.contacts.iter().map(|c| c.key).collect();
    assert!(
        keys.windows(2).all(|k| k[0] < k[1]),
        "contacts out of key order at step {}",
        w.steps
    );
    let springs: Vec<_> = w.history.tangential().iter().map(|h| h.0).collect();
    assert_eq!(springs, keys, "one spring per contact, in key order");
}

/// Mixed SQ, MS and sphere particles falling into a box of walls: many particles per parallel
/// task with pair and wall contacts of several sub-contacts each, all in key order at every step.
#[test]
fn contacts_stay_in_key_order_with_walls_and_sub_contacts() {
    let mut w = study_world(5e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.5, 0.3);
    mixed_lattice(&mut w, 8, 2.1e-3, 1.2e-3);
    let side = 8.0 * 2.2e-3 + 2e-3;
    floor(&mut w);
    for (p, n) in [
        (Vec3::new(0.5e-3, 0.0, 0.0), Vec3::x()),
        (Vec3::new(0.0, 0.5e-3, 0.0), Vec3::y()),
        (Vec3::new(side, side, 0.0), -Vec3::x()),
        (Vec3::new(side, side, 0.0), -Vec3::y()),
    ] {
        w.add_wall(dem_shapes::apparatus::Wall::plane(p, n, 1))
            .unwrap();
    }
    let (mut walls, mut subs) = (0, 0);
    for _ in 0..40 {
        w.step(100).unwrap();
        assert_key_order(&w);
        let c = &w.contacts;
        walls = walls.max(c.iter().filter(|c| c.key.is_wall()).count());
        subs = subs.max(c.iter().filter(|c| c.key.sub_a + c.key.sub_b > 0).count());
    }
    assert!(
        walls > 40 && subs > 20,
        "{walls} wall and {subs} sub-sphere contacts"
    );
}
