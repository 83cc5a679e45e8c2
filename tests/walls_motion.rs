//! Moving walls: prescribed translation and rotation (tables), the wall velocity in the contact,
//! a particle carried by a rotating plate, the servo lid, wall loads and switching walls off.

mod common;
use common::*;
use dem_shapes::apparatus::{MotionKey, Servo, Wall, WallMotion};
use dem_shapes::material::{Material, PairSpec};
use dem_shapes::math::{Point3, Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere};
use dem_shapes::world::World;

fn key(t: f64, v: Vec3, om: Vec3) -> MotionKey {
    MotionKey {
        time: t,
        velocity: v,
        omega: om,
    }
}

#[test]
fn table_motion_integrates_the_piecewise_linear_velocity() {
    let dt = 1e-4;
    let mut w = World::new(dt, Vec3::zeros()).unwrap();
    w.add_material(Material::from_shear(1000.0, 1e7, 0.25).unwrap());
    let id = w
        .add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 0))
        .unwrap();
    // v_x: 0 → 2 m/s over [0, 0.01], then 2 → −1 over [0.01, 0.03], then held at −1.
    let table = vec![
        key(0.0, Vec3::zeros(), Vec3::zeros()),
        key(0.01, Vec3::new(2.0, 0.0, 0.0), Vec3::zeros()),
        key(0.03, Vec3::new(-1.0, 0.0, 0.0), Vec3::zeros()),
    ];
    w.set_wall_motion(id, WallMotion::table(table).unwrap(), Vec3::zeros())
        .unwrap();
    w.step(400).unwrap(); // t = 0.04
                          // Trapezoids: 0.01·2/2 + 0.02·(2 − 1)/2 + 0.01·(−1).
    let want = 0.01 + 0.01 - 0.01;
    let x = w.walls[id].reference_point().x;
    assert!((x - want).abs() < 1e-12, "{x} vs {want}");
    assert!((w.walls[id].velocity.x + 1.0).abs() < 1e-12);
    assert!(WallMotion::table(vec![
        key(1.0, Vec3::zeros(), Vec3::zeros()),
        key(1.0, Vec3::zeros(), Vec3::zeros())
    ])
    .is_err());
}

#[test]
fn rotation_about_an_axis_point_is_a_rigid_motion() {
    let mut w = World::new(1e-3, Vec3::zeros()).unwrap();
    w.add_material(Material::from_shear(1000.0, 1e7, 0.25).unwrap());
    let id = w
        .add_wall(
            Wall::cuboid(Vec3::new(1.0, 0.0, 0.0), Vec3::new(2.0, 1.0, 1.0), false, 0).unwrap(),
        )
        .unwrap();
    let axis_point = Vec3::new(0.0, 0.5, 0.0);
    let om = Vec3::new(0.0, 0.0, std::f64::consts::PI); // half a turn per second about z
    w.set_wall_motion(id, WallMotion::constant(Vec3::zeros(), om), axis_point)
        .unwrap();
    w.step(500).unwrap(); // a quarter turn
    let c = w.walls[id].reference_point();
    // Box centre (1.5, 0.5, 0.5) turned 90° about the vertical line through (0, 0.5): (0, 2, 0.5).
    assert!((c - Vec3::new(0.0, 2.0, 0.5)).norm() < 1e-12, "{c:?}");
    let corner = w.walls[id]
        .pose
        .transform_point(&Point3::new(0.5, 0.5, 0.5))
        .coords;
    assert!(
        (corner - Vec3::new(-0.5, 2.5, 1.0)).norm() < 1e-12,
        "{corner:?}"
    );
}

/// The contact force depends only on relative motion: a wall moving at v against a particle at
/// rest equals the particle moving at −v against a fixed wall (normal and tangential parts).
#[test]
fn wall_velocity_enters_the_relative_velocity() {
    let v = Vec3::new(0.03, -0.02, 0.05);
    let run = |wall_moves: bool| {
        let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
        let pv = if wall_moves { Vec3::zeros() } else { -v };
        add(
            &mut w,
            Shape::Sphere(Sphere::new(1e-3).unwrap()),
            Vec3::new(0.0, 0.0, 1e-3 - 4e-6),
            Quat::identity(),
            pv,
        );
        let id = floor(&mut w);
        if wall_moves {
            w.set_wall_motion(id, WallMotion::constant(v, Vec3::zeros()), Vec3::zeros())
                .unwrap();
        }
        w.compute_forces().unwrap();
        w.particles.force[0]
    };
    let (fw, fp) = (run(true), run(false));
    assert!(
        fw.norm() > 0.0 && (fw.x.abs() > 1e-3 * fw.norm()),
        "tangential part present: {fw:?}"
    );
    assert!((fw - fp).norm() < 1e-12 * fp.norm(), "{fw:?} vs {fp:?}");
}

/// An MS(8) cube on a plate tilting about a horizontal axis 24 mm away moves with the plate
/// while the tilt is below the friction angle, and slides once it exceeds it.
#[test]
fn particle_sticks_to_a_rotating_plate_below_the_friction_angle() {
    let mu = 0.45f64; // friction angle 24.2°
    let dt = 1e-5;
    let mut w = study_world(dt, Vec3::new(0.0, 0.0, -9.81), 0.3, mu, 0.3, 0.5);
    let ms = Shape::MultiSphere(MultiSphere::cube(2, 2e-3, false).unwrap());
    let i = add(
        &mut w,
        ms,
        Vec3::new(0.0, 0.0, 1e-3),
        Quat::identity(),
        Vec3::zeros(),
    );
    let plate = floor(&mut w);
    w.step(3000).unwrap(); // settle
                           // Spin up over 0.05 s (the plate under the particle accelerates at ~1 m/s² < g, so it never
                           // leaves the plate), then turn at 2 rad/s about the y axis through (−24 mm, 0, 0).
    let omega = 2.0;
    let axis_point = Vec3::new(-24e-3, 0.0, 0.0);
    let t0 = w.time;
    let table = vec![
        key(t0, Vec3::zeros(), Vec3::zeros()),
        key(t0 + 0.05, Vec3::zeros(), Vec3::new(0.0, omega, 0.0)),
    ];
    w.set_wall_motion(plate, WallMotion::table(table).unwrap(), axis_point)
        .unwrap();
    let local = |w: &World| {
        w.walls[plate]
            .pose
            .inverse_transform_point(&Point3::from(w.particles.pos[i]))
            .coords
    };
    let x0 = local(&w);
    // To a tilt of 0.35 rad (20°): the particle travels ~8 mm with the plate.
    w.step(20_000).unwrap();
    let slip = (local(&w) - x0).norm();
    let travelled = (w.particles.pos[i] - Vec3::new(x0.x, x0.y, x0.z)).norm();
    assert!(travelled > 5e-3, "the plate carried it {travelled}");
    assert!(
        slip < 1e-6,
        "slipped {slip:.3e} m on the plate below the friction angle"
    );
    let vp = w.walls[plate].velocity_at(&w.particles.pos[i]);
    assert!(
        (w.particles.vel[i] - vp).norm() < 1e-3 * vp.norm(),
        "moves with the plate"
    );
    // Beyond 24.2° (to 0.55 rad = 32°) it must slide.
    w.step(10_000).unwrap();
    let slip = (local(&w) - x0).norm();
    assert!(
        slip > 1e-4,
        "no slide above the friction angle ({slip:.3e})"
    );
}

/// A servo lid on a bed of 36 spheres in a box holds the target stress.
#[test]
fn servo_lid_holds_its_target_stress() {
    let dt = 1e-5;
    let mut w = World::new(dt, Vec3::new(0.0, 0.0, -9.81)).unwrap();
    let mp = w.add_material(Material::from_shear(4100.0, 1e7, 0.25).unwrap());
    let mw = w.add_material(Material::from_shear(4100.0, 1e10, 0.25).unwrap());
    w.set_pair(mp, mp, PairSpec::new(0.3, 0.3).unwrap())
        .unwrap();
    w.set_pair(mp, mw, PairSpec::new(0.3, 0.3).unwrap())
        .unwrap();
    let s = w.add_shape(Shape::Sphere(Sphere::new(0.9e-3).unwrap()));
    let mut k = 0u32;
    for iz in 0..4 {
        for iy in 0..3 {
            for ix in 0..3 {
                let jitter = 1e-4 * (((k * 7919) % 13) as f64 / 13.0 - 0.5);
                let p = Vec3::new(
                    -2e-3 + 2e-3 * ix as f64 + jitter,
                    -2e-3 + 2e-3 * iy as f64 - jitter,
                    1e-3 + 2e-3 * iz as f64,
                );
                w.add_particle(s, mp, p, Quat::identity(), Vec3::zeros(), Vec3::zeros())
                    .unwrap();
                k += 1;
            }
        }
    }
    w.add_wall(
        Wall::cuboid(
            Vec3::new(-3e-3, -3e-3, 0.0),
            Vec3::new(3e-3, 3e-3, 30e-3),
            true,
            mw as u32,
        )
        .unwrap(),
    )
    .unwrap();
    let lid = w
        .add_wall(Wall::plane(
            Vec3::new(0.0, 0.0, 8.5e-3),
            -Vec3::z(),
            mw as u32,
        ))
        .unwrap();
    let (area, stress) = (36e-6, 10e3);
    let target = stress * area;
    let servo = Servo::new(-Vec3::z(), target, 0.1, 0.5, 0.0, 0.02).unwrap();
    w.set_wall_servo(lid, Some(servo)).unwrap();
    w.step(12_000).unwrap();
    let mut loads = Vec::new();
    for _ in 0..3000 {
        w.step(1).unwrap();
        loads.push(w.walls[lid].force.z / area);
    }
    let mean = loads.iter().sum::<f64>() / loads.len() as f64;
    let worst = loads.iter().map(|l| (l - stress).abs()).fold(0.0, f64::max);
    assert!(
        (mean - stress).abs() < 0.02 * stress,
        "mean stress {mean} vs {stress}"
    );
    assert!(worst < 0.02 * stress, "stress strays {worst} from {stress}");
    let st = w.walls[lid].servo.unwrap();
    assert!(st.speed.abs() <= 0.02 && st.integral.is_finite());
}

#[test]
fn wall_torque_about_any_point_follows_the_moment_transport_rule() {
    let run = |point: Option<Vec3>| {
        let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
        for (k, x) in [-2e-3, 1e-3, 3e-3].iter().enumerate() {
            add(
                &mut w,
                Shape::Sphere(Sphere::new(1e-3).unwrap()),
                Vec3::new(*x, 0.5e-3 * k as f64, 1e-3 - 2e-6 * (k + 1) as f64),
                Quat::identity(),
                Vec3::new(0.01, 0.0, 0.0),
            );
        }
        let id = floor(&mut w);
        if let Some(p) = point {
            w.set_wall_torque_point(id, p).unwrap();
        }
        w.step(5).unwrap();
        // By hand from the contacts, about the point (default: the plane's point, the origin).
        let p = point.unwrap_or_default();
        let by_hand: Vec3 = w
            .contacts
            .iter()
            .map(|c| (c.geom.point - p).cross(&c.force))
            .sum();
        (w.walls[id].force, w.walls[id].torque, by_hand)
    };
    let (f, t0, h0) = run(None);
    assert!(f.x.abs() > 0.0 && t0.norm() > 0.0);
    assert!((t0 - h0).norm() < 1e-15);
    let p = Vec3::new(5e-3, -2e-3, 1e-3);
    let (fp, tp, hp) = run(Some(p));
    assert_eq!(f, fp);
    assert!((tp - hp).norm() < 1e-15);
    assert!((tp - (t0 - p.cross(&f))).norm() < 1e-12 * t0.norm());
}

#[test]
fn a_wall_switched_off_at_a_time_lets_the_particle_fall() {
    let dt = 1e-5;
    let mut w = study_world(dt, Vec3::new(0.0, 0.0, -9.81), 0.3, 0.45, 0.3, 0.5);
    add(
        &mut w,
        Shape::Sphere(Sphere::new(1e-3).unwrap()),
        Vec3::new(0.0, 0.0, 1e-3),
        Quat::identity(),
        Vec3::zeros(),
    );
    let id = floor(&mut w);
    w.set_wall_active(id, false, Some(0.02)).unwrap();
    w.step(2000).unwrap();
    assert!(
        w.particles.vel[0].norm() < 1e-3,
        "resting before the switch"
    );
    assert!(w.walls[id].active);
    w.step(1000).unwrap();
    assert!(!w.walls[id].active);
    assert!(w.contacts.is_empty());
    // Free fall for 0.01 s: v = −g t (the wall went off at the first step ending after 0.02).
    assert!(
        (w.particles.vel[0].z + 9.81 * 0.01).abs() < 9.81 * dt * 1.5,
        "{}",
        w.particles.vel[0].z
    );
}
