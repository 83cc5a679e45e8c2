//! Rigid-body integration: conservation laws and exact solutions.

mod common;
use common::*;
use dem_shapes::dynamics::DofLocks;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{Shape, Sphere, Superquadric};

fn spin(dt: f64, t_end: f64) -> (f64, f64) {
    let mut w = study_world(dt, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
    let sq = Superquadric::new(Vec3::new(1e-3, 0.6e-3, 0.3e-3), 4.0, 3.0).unwrap();
    add(
        &mut w,
        Shape::Superquadric(sq),
        Vec3::zeros(),
        Quat::identity(),
        Vec3::zeros(),
    );
    // Near the unstable intermediate axis: the body tumbles, a demanding case.
    w.particles.omega[0] = Vec3::new(0.5, 30.0, 2.0);
    let l = |w: &dem_shapes::world::World| {
        let q = w.particles.quat[0];
        q.transform_vector(
            &q.inverse_transform_vector(&w.particles.omega[0])
                .component_mul(&w.particles.inertia[0]),
        )
    };
    let (l0, e0) = (l(&w), w.kinetic_energy());
    let n = (t_end / dt).round() as u64;
    w.step(n).unwrap();
    let (l1, e1) = (l(&w), w.kinetic_energy());
    ((l1 - l0).norm() / l0.norm(), (e1 - e0).abs() / e0)
}

#[test]
fn torque_free_asymmetric_body_conserves_l_and_energy_to_second_order() {
    let (dl1, de1) = spin(2e-4, 0.4);
    let (dl2, de2) = spin(1e-4, 0.4);
    assert!(
        dl1 < 1e-10 && dl2 < 1e-10,
        "angular momentum drift {dl1:e} {dl2:e}"
    );
    assert!(de1 < 1e-3, "energy error {de1:e}");
    let order = (de1 / de2).log2();
    assert!(
        order > 1.7 && order < 2.3,
        "energy error order {order} ({de1:e} → {de2:e})"
    );
}

#[test]
fn free_fall_is_exact_for_velocity_verlet() {
    let g = Vec3::new(0.0, 0.0, -9.81);
    let mut w = study_world(1e-4, g, 0.5, 0.45, 0.15, 0.56);
    add(
        &mut w,
        Shape::Sphere(Sphere::new(1e-3).unwrap()),
        Vec3::new(0.0, 0.0, 1.0),
        Quat::identity(),
        Vec3::new(0.1, 0.0, 0.0),
    );
    w.step(1000).unwrap();
    let t = w.time;
    let z = 1.0 - 0.5 * 9.81 * t * t;
    assert!((w.particles.pos[0].z - z).abs() < 1e-12);
    assert!((w.particles.pos[0].x - 0.1 * t).abs() < 1e-12);
}

#[test]
fn locked_dofs_keep_their_prescribed_velocity() {
    let g = Vec3::new(0.0, 0.0, -9.81);
    let mut w = study_world(1e-4, g, 0.5, 0.45, 0.15, 0.56);
    add(
        &mut w,
        Shape::Superquadric(Superquadric::cube(1e-3, 4.0).unwrap()),
        Vec3::new(0.0, 0.0, 1.0),
        Quat::identity(),
        Vec3::new(1e-3, 0.0, 0.0),
    );
    w.particles.omega[0] = Vec3::new(0.0, 0.0, 2.0);
    w.set_locks(0, DofLocks(DofLocks::X | DofLocks::Y | DofLocks::ROT))
        .unwrap();
    w.step(500).unwrap();
    let t = w.time;
    let p = &w.particles;
    assert!((p.vel[0].x - 1e-3).abs() < 1e-15 && p.vel[0].y == 0.0);
    assert!(
        (p.pos[0].z - (1.0 - 0.5 * 9.81 * t * t)).abs() < 1e-12,
        "z stays free"
    );
    // Prescribed spin: the orientation turns at exactly 2 rad/s about z.
    let angle = p.quat[0].angle();
    assert!((angle - 2.0 * t).abs() < 1e-9, "{angle} vs {}", 2.0 * t);
}
