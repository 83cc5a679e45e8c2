//! Results do not depend on the number of threads, and a rerun is bit-identical.

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::{Wall, World};

fn bed() -> World {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.45, 0.15, 0.56);
    let shapes = [
        w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 6.0).unwrap())),
        w.add_shape(Shape::MultiSphere(
            MultiSphere::cube(2, 2e-3, false).unwrap(),
        )),
        w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap())),
    ];
    let mut k = 0;
    for i in 0..4 {
        for j in 0..4 {
            for l in 0..4 {
                // Deterministic pseudo-random offsets and orientations; spacing < 2 bounding radii
                // so that neighbours overlap and push apart from the first step on.
                let h = |s: u32| ((k * 7919 + s * 104729) % 1000) as f64 / 1000.0 - 0.5;
                let pos = Vec3::new(
                    i as f64 * 2.2e-3 + 2e-3,
                    j as f64 * 2.2e-3 + 2e-3,
                    l as f64 * 2.2e-3 + 1.5e-3,
                ) + Vec3::new(h(1), h(2), h(3)) * 2e-4;
                let q = Quat::from_scaled_axis(Vec3::new(h(4), h(5), h(6)) * 3.0);
                w.add_particle(
                    shapes[(k % 3) as usize],
                    0,
                    pos,
                    q,
                    Vec3::zeros(),
                    Vec3::zeros(),
                )
                .unwrap();
                k += 1;
            }
        }
    }
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1))
        .unwrap();
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::x(), 1))
        .unwrap();
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::y(), 1))
        .unwrap();
    w.add_wall(Wall::plane(Vec3::repeat(10e-3), -Vec3::x(), 1))
        .unwrap();
    w.add_wall(Wall::plane(Vec3::repeat(10e-3), -Vec3::y(), 1))
        .unwrap();
    w
}

fn run(threads: usize) -> (Vec<Vec3>, Vec<Quat>, Vec<Vec3>, usize) {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        let mut w = bed();
        w.step(400).unwrap();
        (
            w.particles.pos.clone(),
            w.particles.quat.clone(),
            w.particles.omega.clone(),
            w.contacts.len(),
        )
    })
}

#[test]
fn one_and_two_threads_and_reruns_are_bit_identical() {
    let a = run(1);
    let b = run(2);
    let c = run(2);
    assert!(a.3 > 20, "the bed should be in contact ({} contacts)", a.3);
    assert_eq!(a, b, "1 vs 2 threads");
    assert_eq!(b, c, "rerun");
}

/// The separating-axis cache only skips solves of SQ pairs it proves apart: the mixed bed evolves
/// bit for bit the same with and without it, with fewer midway solves.
#[test]
fn separation_cache_changes_no_result_and_saves_solves() {
    let run = |cache: bool| {
        let mut w = bed();
        w.settings.separation_cache = cache;
        let mut solves = 0;
        for _ in 0..1500 {
            w.step(1).unwrap();
            solves += w.stats.newton_solves;
        }
        (
            w.particles.pos.clone(),
            w.particles.quat.clone(),
            w.contacts.len(),
            solves,
        )
    };
    let (with, without) = (run(true), run(false));
    assert!(with.2 > 20, "{} contacts", with.2);
    assert_eq!(
        (&with.0, &with.1, with.2),
        (&without.0, &without.1, without.2)
    );
    assert!(
        with.3 < without.3,
        "solves {} with the cache, {} without",
        with.3,
        without.3
    );
    println!(
        "midway solves: {} with the cache, {} without",
        with.3, without.3
    );
}
