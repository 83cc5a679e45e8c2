//! Results do not depend on the number of threads, and a rerun is bit-identical.

mod common;
use common::*;
use dem_shapes::apparatus::Wall;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::world::World;

fn bed() -> World {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.45, 0.15, 0.56);
    // Spacing < 2 bounding radii: neighbours overlap and push apart from the first step on.
    mixed_lattice(&mut w, 4, 2.2e-3, 1.5e-3);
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

/// The separating-axis cache (with its odometer budgets) only skips solves of SQ pairs it proves
/// apart: the mixed bed evolves bit for bit the same with and without it, with fewer midway
/// solves; and the budgets hold across neighbour-list rebuilds (skips in rebuilding steps).
#[test]
fn separation_cache_changes_no_result_and_saves_solves() {
    let run = |cache: bool| {
        let mut w = bed();
        w.settings.separation_cache = cache;
        let (mut solves, mut skips, mut skips_rebuilding) = (0, 0, 0);
        for _ in 0..1500 {
            w.step(1).unwrap();
            solves += w.stats.newton_solves;
            skips += w.stats.separation_budget_skips;
            if w.stats.neighbour_rebuild {
                skips_rebuilding += w.stats.separation_budget_skips;
            }
        }
        (
            w.particles.pos.clone(),
            w.particles.quat.clone(),
            w.contacts.len(),
            solves,
            skips,
            skips_rebuilding,
        )
    };
    let (with, without) = (run(true), run(false));
    assert!(with.5 > 0, "no budget skip in a rebuilding step");
    assert!(with.2 > 10, "{} contacts", with.2);
    // The budgets (contact/separation.rs) were used, and skipped no contact (the runs are equal).
    assert!(with.4 > 100, "{} budget skips", with.4);
    assert_eq!(without.4, 0);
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
