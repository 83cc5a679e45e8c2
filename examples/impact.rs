//! Scene 1 of the study, Rust-native: one particle hits a flat wall face-first at 0.01 m/s with
//! no gravity and no friction; prints the rebound ratio v_post / v_pre for each shape.
//!
//!     cargo run --release --example impact

use dem_shapes::apparatus::Wall;
use dem_shapes::force::MsRule;
use dem_shapes::material::{Material, PairSpec};
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

const EDGE: f64 = 2e-3;
const V0: f64 = 0.01;

/// Returns the rebound ratio of one impact.
pub fn impact(shape: Shape, rule: MsRule) -> f64 {
    let mut w = World::new(2e-6, Vec3::zeros()).unwrap();
    w.settings.ms_rule = rule;
    let mp = w.add_material(Material::from_shear(4100.0, 1e7, 0.25).unwrap());
    let mw = w.add_material(Material::from_shear(4100.0, 1e10, 0.25).unwrap());
    w.set_pair(mp, mw, PairSpec::new(0.5, 0.0).unwrap())
        .unwrap();
    let lowest = match &shape {
        Shape::Sphere(s) => s.radius,
        Shape::Superquadric(s) => s.half.z,
        Shape::MultiSphere(_) => EDGE / 2.0,
    };
    let sid = w.add_shape(shape);
    let z0 = lowest + 1e-6;
    w.add_particle(
        sid,
        mp,
        Vec3::new(0.0, 0.0, z0),
        Quat::identity(),
        Vec3::new(0.0, 0.0, -V0),
        Vec3::zeros(),
    )
    .unwrap();
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), mw as u32))
        .unwrap();
    let mut touched = false;
    for _ in 0..200_000 {
        w.step(1).unwrap();
        let c = !w.contacts.is_empty();
        if c {
            touched = true;
        } else if touched {
            break;
        }
    }
    w.particles.vel[0].z / V0
}

/// The rebound ratio of every shape of the study's impact test, in the order printed.
pub fn run() -> Vec<(String, f64)> {
    let r = EDGE / 2.0;
    let cube = Superquadric::cube(r, 2.0).unwrap();
    let r_sphere =
        cube.volume().powf(1.0 / 3.0) * (3.0 / (4.0 * std::f64::consts::PI)).powf(1.0 / 3.0);
    let mut rows: Vec<(String, f64)> = Vec::new();
    rows.push((
        "sphere".into(),
        impact(
            Shape::Sphere(Sphere::new(r_sphere).unwrap()),
            MsRule::Standard,
        ),
    ));
    for n in [2, 4, 6, 8, 10] {
        let sq = Superquadric::cube(r, n as f64).unwrap();
        rows.push((
            format!("SQ(N{n})"),
            impact(Shape::Superquadric(sq), MsRule::Standard),
        ));
    }
    for k in [2, 3, 4, 5] {
        for (rule, tag) in [(MsRule::Standard, ""), (MsRule::Advanced, " adv")] {
            let ms = MultiSphere::cube(k, EDGE, false).unwrap();
            rows.push((
                format!("MS({}){tag}", k * k * k),
                impact(Shape::MultiSphere(ms), rule),
            ));
        }
    }
    rows
}

fn main() {
    let rows = run();
    for (label, e) in &rows {
        println!("{label:<12} rebound_ratio = {e:.4}");
    }
    let summary: Vec<String> = rows.iter().map(|(l, e)| format!("{l}={e:.4}")).collect();
    println!("impact: {}", summary.join(" "));
}
