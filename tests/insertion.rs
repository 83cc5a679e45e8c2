//! Random insertion: overlap-free as the contact detector itself sees it, inside the region,
//! reproducible per seed and thread count, with a clear error when the region is too small.

mod common;
use common::*;
use dem_shapes::apparatus::{Region, Wall};
use dem_shapes::error::DemError;
use dem_shapes::math::Vec3;
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};

fn shapes() -> Vec<(&'static str, Shape)> {
    vec![
        ("sphere", Shape::Sphere(Sphere::new(1e-3).unwrap())),
        (
            "sq",
            Shape::Superquadric(Superquadric::cube(1e-3, 8.0).unwrap()),
        ),
        (
            "ms",
            Shape::MultiSphere(MultiSphere::cube(3, 2e-3, false).unwrap()),
        ),
    ]
}

fn regions() -> Vec<(Region, Wall)> {
    let (lo, hi) = (Vec3::zeros(), Vec3::new(14e-3, 12e-3, 16e-3));
    let c = Vec3::new(5e-3, 5e-3, 0.0);
    vec![
        (
            Region::Box { lo, hi },
            Wall::cuboid(lo, hi, true, 1).unwrap(),
        ),
        (
            Region::Cylinder {
                centre: c,
                radius: 7e-3,
                z0: 0.0,
                z1: 16e-3,
            },
            Wall::frustum(c, Vec3::z(), 7e-3, 7e-3, 16e-3, true, true, 1).unwrap(),
        ),
        (
            // A funnel, narrow at the bottom.
            Region::Frustum {
                centre: c,
                z0: 0.0,
                z1: 16e-3,
                r0: 4e-3,
                r1: 9e-3,
            },
            Wall::frustum(c, Vec3::z(), 4e-3, 9e-3, 16e-3, true, true, 1).unwrap(),
        ),
    ]
}

#[test]
fn inserted_particles_touch_nothing_and_lie_in_the_region() {
    for (name, shape) in shapes() {
        for (region, wall) in regions() {
            let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
            let s = w.add_shape(shape.clone());
            w.add_wall(wall).unwrap();
            let r = w.shapes[s].bounding_radius;
            let ids = w.insert_random(s, 0, 40, &region, 7, 2000).unwrap();
            assert_eq!(ids, 0..40);
            w.compute_forces().unwrap();
            assert_eq!(w.contacts.len(), 0, "{name} in {region:?}: contacts");
            for x in &w.particles.pos {
                assert!(
                    region.depth(x) >= r,
                    "{name}: bounding sphere leaves the region"
                );
            }
            // Orientations are random, not all the identity.
            let turned = w.particles.quat.iter().filter(|q| q.angle() > 0.1).count();
            assert!(turned > 30, "{name}: orientations");
        }
    }
}

#[test]
fn blocky_shapes_pack_tighter_than_their_bounding_spheres() {
    // Dense insertion of N = 8 cubes: accepted pairs closer than 2 bounding radii exist (the
    // narrow phase, not the bounding sphere, decided), and still no contact.
    let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
    let s = w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 8.0).unwrap()));
    let rb = w.shapes[s].bounding_radius;
    let region = Region::Box {
        lo: Vec3::zeros(),
        hi: Vec3::repeat(14e-3),
    };
    w.insert_random(s, 0, 60, &region, 3, 5000).unwrap();
    w.compute_forces().unwrap();
    assert_eq!(w.contacts.len(), 0);
    let p = &w.particles.pos;
    let close = (0..p.len())
        .flat_map(|i| (i + 1..p.len()).map(move |j| (i, j)))
        .filter(|&(i, j)| (p[i] - p[j]).norm() < 2.0 * rb)
        .count();
    assert!(close > 0, "no pair closer than its bounding spheres");
}

#[test]
fn insertion_is_reproducible_per_seed_and_thread_count() {
    let run = |seed: u64, threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
            let s = w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 4.0).unwrap()));
            let region = Region::Cylinder {
                centre: Vec3::zeros(),
                radius: 8e-3,
                z0: 0.0,
                z1: 20e-3,
            };
            w.insert_random(s, 0, 100, &region, seed, 1000).unwrap();
            (w.particles.pos.clone(), w.particles.quat.clone())
        })
    };
    let a = run(11, 1);
    assert_eq!(a, run(11, 2), "same seed, 1 vs 2 threads");
    let b = run(12, 1);
    assert_ne!(a.0, b.0, "different seeds give different positions");
    assert_ne!(a.1, b.1, "different seeds give different orientations");
}

#[test]
fn insertion_respects_existing_particles_and_periodic_images() {
    let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
    let s = w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap()));
    w.set_periodic(0, 0.0, 10e-3).unwrap();
    let region = Region::Box {
        lo: Vec3::zeros(),
        hi: Vec3::new(10e-3, 12e-3, 12e-3),
    };
    w.insert_random(s, 0, 40, &region, 1, 2000).unwrap();
    w.insert_random(s, 0, 40, &region, 2, 2000).unwrap();
    w.compute_forces().unwrap();
    assert_eq!(w.particles.len(), 80);
    assert_eq!(
        w.contacts.len(),
        0,
        "second batch overlaps the first or an image"
    );
    let ids: Vec<u64> = (0..80).collect();
    assert_eq!(w.particles.id, ids);
}

#[test]
fn a_region_too_small_is_a_clear_error_naming_n() {
    let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
    let s = w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap()));
    let region = Region::Box {
        lo: Vec3::zeros(),
        hi: Vec3::repeat(4.1e-3),
    };
    // At most 8 unit spheres fit a 4.1 mm cube (2 × 2 × 2); ask for 9.
    match w.insert_random(s, 0, 9, &region, 0, 300) {
        Err(DemError::InvalidParameter { name, allowed, .. }) => {
            assert_eq!(name, "n");
            assert!(allowed.contains("only"), "{allowed}");
        }
        other => panic!("expected an error, got {other:?}"),
    }
    assert_eq!(w.particles.len(), 0, "a failed insertion inserts nothing");
    assert!(w
        .insert_random(
            s,
            0,
            1,
            &Region::HalfSpace {
                point: Vec3::zeros(),
                normal: Vec3::z()
            },
            0,
            10
        )
        .is_err());
    assert!(w.insert_random(5, 0, 1, &region, 0, 10).is_err());
}
