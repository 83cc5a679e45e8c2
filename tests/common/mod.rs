//! Shared builders for the integration tests.
#![allow(dead_code)]

use dem_shapes::apparatus::Wall;
use dem_shapes::material::{Material, PairSpec};
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

/// A world with the study's particle and wall materials (ids 0 and 1).
pub fn study_world(dt: f64, gravity: Vec3, e_pw: f64, mu_pw: f64, e_pp: f64, mu_pp: f64) -> World {
    let mut w = World::new(dt, gravity).unwrap();
    let mp = w.add_material(Material::from_shear(4100.0, 1e7, 0.25).unwrap());
    let mw = w.add_material(Material::from_shear(4100.0, 1e10, 0.25).unwrap());
    w.set_pair(mp, mw, PairSpec::new(e_pw, mu_pw).unwrap())
        .unwrap();
    w.set_pair(mp, mp, PairSpec::new(e_pp, mu_pp).unwrap())
        .unwrap();
    w
}

pub fn add(w: &mut World, shape: Shape, pos: Vec3, q: Quat, v: Vec3) -> usize {
    let s = w.add_shape(shape);
    w.add_particle(s, 0, pos, q, v, Vec3::zeros()).unwrap()
}

pub fn floor(w: &mut World) -> usize {
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1))
        .unwrap()
}

/// Step until a contact has begun and ended (or `max` steps); returns (steps in contact,
/// peak overlap).
pub fn run_through_contact(w: &mut World, max: usize) -> (usize, f64) {
    let (mut touched, mut n, mut peak) = (false, 0, 0.0f64);
    for _ in 0..max {
        w.step(1).unwrap();
        if let Some(m) = w.contacts.iter().map(|c| c.geom.overlap).reduce(f64::max) {
            touched = true;
            n += 1;
            peak = peak.max(m);
        } else if touched {
            break;
        }
    }
    (n, peak)
}

/// An n × n × n lattice of SQ(N6) cubes, MS(8) cubes and spheres in turn (half-size 1 mm),
/// x and y spacing 2.2 mm from 2 mm, z spacing `dz` from `z0`, with deterministic pseudo-random
/// offsets (±0.1 mm) and orientations; particle material 0.
pub fn mixed_lattice(w: &mut World, n: u32, dz: f64, z0: f64) {
    let shapes = [
        w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 6.0).unwrap())),
        w.add_shape(Shape::MultiSphere(
            MultiSphere::cube(2, 2e-3, false).unwrap(),
        )),
        w.add_shape(Shape::Sphere(Sphere::new(1e-3).unwrap())),
    ];
    let mut k = 0u32;
    for i in 0..n {
        for j in 0..n {
            for l in 0..n {
                let h = |s: u32| ((k * 7919 + s * 104729) % 1000) as f64 / 1000.0 - 0.5;
                let pos = Vec3::new(
                    i as f64 * 2.2e-3 + 2e-3,
                    j as f64 * 2.2e-3 + 2e-3,
                    l as f64 * dz + z0,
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
}

/// A fixed sequence of numbers in [-0.5, 0.5) (a 64-bit LCG from 0), for reproducible jitter.
pub fn uniform_sequence() -> impl FnMut() -> f64 {
    let mut k = 0u64;
    move || {
        k = k
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (k >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}
