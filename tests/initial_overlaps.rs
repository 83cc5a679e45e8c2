//! The initial-overlap check: deep placements found with their analytic overlap (spheres, SQ
//! cubes, MS(27) clusters, a wall), touching ones passed, pairs across a periodic boundary
//! seen, the grid agreeing with all pairs, and candidates checked without changing the world.

mod common;
use common::*;
use dem_shapes::apparatus::{InitialOverlap, Partner};
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

fn world() -> World {
    study_world(1e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.3, 0.5, 0.3)
}

fn sphere(r: f64) -> Shape {
    Shape::Sphere(Sphere::new(r).unwrap())
}

fn at(w: &mut World, shape: usize, x: Vec3) -> usize {
    w.add_particle(shape, 0, x, Quat::identity(), Vec3::zeros(), Vec3::zeros())
        .unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs()
}

#[test]
fn deep_sphere_pairs_are_found_with_their_analytic_overlap() {
    let mut w = world();
    let (r1, r2) = (1e-3, 0.5e-3);
    let (big, small) = (w.add_shape(sphere(r1)), w.add_shape(sphere(r2)));
    // 90 % of the radius overlapped: d = 2r − 0.9 r.
    at(&mut w, big, Vec3::zeros());
    at(&mut w, big, Vec3::new(1.1 * r1, 0.0, 0.0));
    // Unequal radii: the ratio is to the smaller one.
    let d = r1 + r2 - 0.3e-3;
    at(&mut w, big, Vec3::new(0.0, 10e-3, 0.0));
    at(&mut w, small, Vec3::new(0.0, 10e-3 + d, 0.0));
    let found = w.initial_overlaps(0, 0.05).unwrap();
    assert_eq!(found.len(), 2, "{found:?}");
    let a = found[0];
    assert_eq!((a.i, a.with), (0, Partner::Particle(1)));
    assert!(close(a.overlap, 2.0 * r1 - 1.1 * r1, 1e-12), "{a:?}");
    assert!(close(a.ratio, 0.9, 1e-12), "{a:?}");
    let b = found[1];
    assert_eq!((b.i, b.with), (2, Partner::Particle(3)));
    assert!(close(b.overlap, r1 + r2 - d, 1e-9), "{b:?}");
    assert!(close(b.ratio, (r1 + r2 - d) / r2, 1e-9), "{b:?}");
    // Above the ratio of the shallower pair only the deeper one is left.
    let deeper = w.initial_overlaps(0, 0.7).unwrap();
    assert_eq!(deeper.len(), 1);
    assert_eq!(deeper[0].i, 0);
}

#[test]
fn touching_spheres_pass_and_are_seen_with_fraction_zero() {
    let mut w = world();
    let r = 1e-3;
    let s = w.add_shape(sphere(r));
    at(&mut w, s, Vec3::zeros());
    at(&mut w, s, Vec3::new(2.0 * r - 1e-4 * r, 0.0, 0.0));
    assert!(w.initial_overlaps(0, 0.05).unwrap().is_empty());
    let all = w.initial_overlaps(0, 0.0).unwrap();
    assert_eq!(all.len(), 1);
    assert!(close(all[0].ratio, 1e-4, 1e-6), "{:?}", all[0]);
}

#[test]
fn coincident_sq_cubes_and_deep_ms27_pairs_are_found() {
    let mut w = world();
    let cube = w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 8.0).unwrap()));
    at(&mut w, cube, Vec3::zeros());
    at(&mut w, cube, Vec3::zeros());
    let e = 2e-3;
    let ms = w.add_shape(Shape::MultiSphere(MultiSphere::cube(3, e, false).unwrap()));
    let req = w.shapes[ms].equivalent_radius;
    at(&mut w, ms, Vec3::new(0.0, 20e-3, 0.0));
    at(&mut w, ms, Vec3::new(e / 10.0, 20e-3, 0.0));
    let found = w.initial_overlaps(0, 0.05).unwrap();
    assert_eq!(found.len(), 2, "{found:?}");
    assert_eq!((found[0].i, found[0].with), (0, Partner::Particle(1)));
    // Coincident cubes overlap by at least a half-length.
    assert!(found[0].ratio > 0.5, "{:?}", found[0]);
    // Sub-spheres of radius e/4 shifted by e/10 onto their twins: the deepest overlaps by
    // e/2 − e/10.
    assert_eq!((found[1].i, found[1].with), (2, Partner::Particle(3)));
    assert!(close(found[1].overlap, 0.4 * e, 1e-9), "{:?}", found[1]);
    assert!(close(found[1].ratio, 0.4 * e / req, 1e-9), "{:?}", found[1]);
}

#[test]
fn a_particle_deep_in_a_wall_is_found_and_inactive_walls_are_not() {
    let mut w = world();
    let r = 1e-3;
    let s = w.add_shape(sphere(r));
    let fl = floor(&mut w);
    at(&mut w, s, Vec3::new(0.0, 0.0, 0.3 * r));
    at(&mut w, s, Vec3::new(5e-3, 0.0, r * (1.0 - 1e-4)));
    let found = w.initial_overlaps(0, 0.05).unwrap();
    assert_eq!(found.len(), 1, "{found:?}");
    assert_eq!((found[0].i, found[0].with), (0, Partner::Wall(fl)));
    assert!(close(found[0].overlap, 0.7 * r, 1e-12), "{:?}", found[0]);
    assert!(close(found[0].ratio, 0.7, 1e-12));
    w.walls[fl].active = false;
    assert!(w.initial_overlaps(0, 0.05).unwrap().is_empty());
}

#[test]
fn only_pairs_with_a_particle_from_first_on_are_reported() {
    let mut w = world();
    let r = 1e-3;
    let s = w.add_shape(sphere(r));
    at(&mut w, s, Vec3::zeros());
    at(&mut w, s, Vec3::new(r, 0.0, 0.0)); // old–old: not looked at
    at(&mut w, s, Vec3::new(0.0, r, 0.0)); // new, overlapping 0 and 1
    at(&mut w, s, Vec3::new(0.0, 20e-3, 0.0)); // new, alone
    let found = w.initial_overlaps(2, 0.05).unwrap();
    let pairs: Vec<_> = found.iter().map(|o| (o.i, o.with)).collect();
    assert_eq!(
        pairs,
        vec![(0, Partner::Particle(2)), (1, Partner::Particle(2))]
    );
    assert!(w.initial_overlaps(4, 0.05).unwrap().is_empty());
    assert!(w.initial_overlaps(5, 0.05).is_err());
    assert!(w.initial_overlaps(0, f64::NAN).is_err());
}

#[test]
fn pairs_across_a_periodic_boundary_are_found() {
    let mut w = world();
    let r = 1e-3;
    let s = w.add_shape(sphere(r));
    w.set_periodic(0, 0.0, 20e-3).unwrap();
    at(&mut w, s, Vec3::new(0.2 * r, 5e-3, 5e-3));
    at(&mut w, s, Vec3::new(20e-3 - 0.8 * r, 5e-3, 5e-3));
    let found = w.initial_overlaps(0, 0.05).unwrap();
    assert_eq!(found.len(), 1, "{found:?}");
    // d = r across the boundary: overlap 2r − r.
    assert!(close(found[0].overlap, r, 1e-9), "{:?}", found[0]);
}

#[test]
fn the_grid_finds_every_pair_that_all_pairs_find() {
    let mut w = world();
    let radii = [0.4e-3, 0.7e-3, 1e-3];
    let ids: Vec<usize> = radii.iter().map(|&r| w.add_shape(sphere(r))).collect();
    let mut u = uniform_sequence();
    let n = 1500;
    for k in 0..n {
        let x = Vec3::new(u(), u(), u()) * 25e-3;
        at(&mut w, ids[k % 3], x);
    }
    let first = 600;
    let fraction = 0.05;
    let found = w.initial_overlaps(first, fraction).unwrap();
    let mut brute: Vec<InitialOverlap> = Vec::new();
    let rad = |k: usize| radii[k % 3];
    for m in first..n {
        for k in 0..m {
            let ov = rad(k) + rad(m) - (w.particles.pos[m] - w.particles.pos[k]).norm();
            let ratio = ov / rad(k).min(rad(m));
            if ratio > fraction {
                brute.push(InitialOverlap {
                    i: k,
                    with: Partner::Particle(m),
                    overlap: ov,
                    ratio,
                });
            }
        }
    }
    brute.sort_by_key(|o| (o.i, o.with));
    assert!(brute.len() > 50, "a dense enough fill: {}", brute.len());
    assert_eq!(found.len(), brute.len());
    for (a, b) in found.iter().zip(&brute) {
        assert_eq!((a.i, a.with), (b.i, b.with));
        assert!(close(a.overlap, b.overlap, 1e-12));
    }
}

#[test]
fn candidates_are_checked_without_changing_the_world() {
    let mut w = world();
    let r = 1e-3;
    let s = w.add_shape(sphere(r));
    floor(&mut w);
    at(&mut w, s, Vec3::new(0.0, 0.0, 5e-3));
    w.compute_forces().unwrap();
    let before = postcard::to_stdvec(&w).unwrap();
    let poses = [
        (Vec3::new(0.5 * r, 0.0, 5e-3), Quat::identity()),
        (Vec3::new(9e-3, 0.0, 0.5 * r), Quat::identity()),
    ];
    let found = w.candidate_overlaps(s, 0, &poses, 0.05).unwrap();
    assert_eq!(postcard::to_stdvec(&w).unwrap(), before);
    let pairs: Vec<_> = found.iter().map(|o| (o.i, o.with)).collect();
    assert_eq!(
        pairs,
        vec![(0, Partner::Particle(1)), (2, Partner::Wall(0))]
    );
    assert!(close(found[0].overlap, 1.5 * r, 1e-12));
    assert!(close(found[1].overlap, 0.5 * r, 1e-12));
    // A bad argument is refused and leaves the world as it was too.
    assert!(w.candidate_overlaps(s, 7, &poses, 0.05).is_err());
    assert_eq!(postcard::to_stdvec(&w).unwrap(), before);
    // The same overlaps once added.
    for (x, q) in poses {
        w.add_particle(s, 0, x, q, Vec3::zeros(), Vec3::zeros())
            .unwrap();
    }
    assert_eq!(w.initial_overlaps(1, 0.05).unwrap(), found);
}
