//! Time `World::insert_random` for 20 000 particles (the silo's count) of each shape family in a
//! box at ~25 % solid fraction: `cargo run --release --example insertion_speed`.

use dem_shapes::apparatus::Region;
use dem_shapes::material::Material;
use dem_shapes::math::Vec3;
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;
use std::time::Instant;

/// (shape, particles inserted, contacts right after insertion, seconds) for `n` of each family.
pub fn run(n: usize) -> Vec<(String, usize, usize, f64)> {
    let mut rows = Vec::new();
    let shapes = [
        ("sphere", Shape::Sphere(Sphere::new(1e-3).unwrap())),
        (
            "sq N=4",
            Shape::Superquadric(Superquadric::cube(1e-3, 4.0).unwrap()),
        ),
        (
            "ms k=3",
            Shape::MultiSphere(MultiSphere::cube(3, 2e-3, false).unwrap()),
        ),
    ];
    for (name, shape) in shapes {
        let mut w = World::new(1e-6, Vec3::zeros()).unwrap();
        let m = w.add_material(Material::from_shear(4100.0, 1e7, 0.25).unwrap());
        let s = w.add_shape(shape);
        let v = w.shapes[s].volume;
        // Box side for ~25 % solid fraction over the volume the centres may occupy.
        let side = (n as f64 * v / 0.25).cbrt() + 2.0 * w.shapes[s].bounding_radius;
        let region = Region::Box {
            lo: Vec3::zeros(),
            hi: Vec3::new(side, side, side),
        };
        let t = Instant::now();
        w.insert_random(s, m, n, &region, 1, 10_000).unwrap();
        let dt = t.elapsed().as_secs_f64();
        w.compute_forces().unwrap();
        rows.push((name.to_string(), w.particles.len(), w.contacts.len(), dt));
    }
    rows
}

fn main() {
    for (name, n, contacts, dt) in run(20_000) {
        println!("{name}: {n} particles in {dt:.2} s, contacts after insertion: {contacts}");
    }
}
