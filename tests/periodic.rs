//! Periodic boundaries: pairs across the boundary get the forces of the same pair inside the
//! domain (every shape family), a stack sliding through the boundary follows the trajectory of
//! a non-periodic reference (momentum, contact, tangential history), the neighbour list does not
//! rebuild because of wrapping, and the step stays thread-count independent.

mod common;
use common::*;
use dem_shapes::apparatus::Wall;
use dem_shapes::error::DemError;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use dem_shapes::world::World;

const L: f64 = 12e-3;

fn shapes() -> Vec<(&'static str, Shape)> {
    vec![
        ("sphere", Shape::Sphere(Sphere::new(1e-3).unwrap())),
        (
            "sq",
            Shape::Superquadric(Superquadric::cube(1e-3, 6.0).unwrap()),
        ),
        (
            "ms",
            Shape::MultiSphere(MultiSphere::cube(2, 2e-3, false).unwrap()),
        ),
    ]
}

/// A pair with A at `xa` (B at a fixed offset), moving and spinning, in a world periodic in x
/// and y on [0, L) (or not periodic). Returns (forces, torques, overlap sum, contact count).
fn pair_at(shape: &Shape, xa: Vec3, periodic: bool) -> (Vec<Vec3>, Vec<Vec3>, f64, usize) {
    let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
    let s = w.add_shape(shape.clone());
    let offset = Vec3::new(1.75e-3, 0.35e-3, 0.2e-3);
    let qa = Quat::from_scaled_axis(Vec3::new(0.1, 0.2, 0.05));
    let qb = Quat::from_scaled_axis(Vec3::new(-0.15, 0.05, 0.3));
    w.add_particle(
        s,
        0,
        xa,
        qa,
        Vec3::new(0.1, -0.05, 0.02),
        Vec3::new(3.0, -2.0, 5.0),
    )
    .unwrap();
    w.add_particle(
        s,
        0,
        xa + offset,
        qb,
        Vec3::new(-0.08, 0.04, 0.0),
        Vec3::new(-4.0, 1.0, 2.0),
    )
    .unwrap();
    if periodic {
        w.set_periodic(0, 0.0, L).unwrap();
        w.set_periodic(1, 0.0, L).unwrap();
    }
    // A few steps so the tangential springs (history) and SQ warm starts take part.
    w.step(20).unwrap();
    let ov = w.contacts.iter().map(|c| c.geom.overlap).sum();
    (
        w.particles.force.clone(),
        w.particles.torque.clone(),
        ov,
        w.contacts.len(),
    )
}

fn rel(a: &[Vec3], b: &[Vec3]) -> f64 {
    let scale = a.iter().map(|v| v.norm()).fold(0.0, f64::max);
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).norm())
        .fold(0.0, f64::max)
        / scale
}

#[test]
fn pair_across_the_boundary_gets_the_forces_of_the_same_pair_inside() {
    for (name, shape) in shapes() {
        // Inside: a non-periodic world, pair in the middle. Across: A just below x = L and
        // y = L, B's image beyond both (B itself wraps to near 0).
        let inside = pair_at(&shape, Vec3::new(5e-3, 5e-3, 3e-3), false);
        let across = pair_at(&shape, Vec3::new(L - 0.8e-3, L - 0.2e-3, 3e-3), true);
        assert!(inside.3 >= 1, "{name}: the pair must touch");
        assert_eq!(inside.3, across.3, "{name}: contact count");
        let (ef, et) = (rel(&inside.0, &across.0), rel(&inside.1, &across.1));
        eprintln!("{name}: force rel {ef:.2e}, torque rel {et:.2e}");
        assert!(ef < 1e-12, "{name}: forces differ by {ef:e}");
        assert!(et < 1e-12, "{name}: torques differ by {et:e}");
        assert!(((inside.2 - across.2) / inside.2).abs() < 1e-12, "{name}");
        // Newton's third law holds across the boundary.
        assert!((across.0[0] + across.0[1]).norm() < 1e-12 * across.0[0].norm());
    }
}

/// Two stacked cubes on a frictionless floor, sliding in +x at 0.5 m/s; the top one is given a
/// relative velocity so friction sticks it with a loaded tangential spring.
fn stack(periodic: bool) -> World {
    let mut w = study_world(4e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.0, 0.5, 0.56);
    let s = w.add_shape(Shape::Superquadric(Superquadric::cube(1e-3, 6.0).unwrap()));
    let x0 = 8.5e-3;
    w.add_particle(
        s,
        0,
        Vec3::new(x0, 6e-3, 0.999e-3),
        Quat::identity(),
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::zeros(),
    )
    .unwrap();
    w.add_particle(
        s,
        0,
        Vec3::new(x0 + 0.3e-3, 6e-3, 2.997e-3),
        Quat::identity(),
        Vec3::new(0.52, 0.0, 0.0),
        Vec3::zeros(),
    )
    .unwrap();
    floor(&mut w);
    if periodic {
        w.set_periodic(0, 0.0, L).unwrap();
    }
    w
}

#[test]
fn stack_sliding_through_the_boundary_keeps_momentum_contact_and_history() {
    let (mut a, mut b) = (stack(true), stack(false));
    let momentum = |w: &World| -> f64 {
        (0..2)
            .map(|i| w.particles.mass[i] * w.particles.vel[i].x)
            .sum()
    };
    let spring = |w: &World| -> Option<Vec3> {
        w.history
            .tangential()
            .iter()
            .find(|(k, _)| !k.is_wall())
            .map(|h| h.1)
    };
    a.compute_forces().unwrap();
    b.compute_forces().unwrap();
    let p0 = momentum(&a);
    let mut prev_u = a.unwrapped_positions();
    let mut crossed = [false; 2];
    for _ in 0..2500 {
        a.step(1).unwrap();
        b.step(1).unwrap();
        let u = a.unwrapped_positions();
        for i in 0..2 {
            let x = a.particles.pos[i].x;
            assert!((0.0..L).contains(&x), "wrapped x = {x}");
            if a.particles.image[i][0] != 0 {
                crossed[i] = true;
            }
            // Unwrapped positions are continuous and follow the reference.
            assert!((u[i] - prev_u[i]).norm() < 1e-5, "unwrapped jump");
            assert!(
                (u[i] - b.particles.pos[i]).norm() < 1e-12,
                "trajectory differs"
            );
        }
        prev_u = u;
        let pp = |w: &World| w.contacts.iter().filter(|c| !c.key.is_wall()).count();
        // After the first landing has settled (~1 ms), the stack keeps its one contact.
        if a.steps > 400 {
            assert_eq!(
                pp(&a),
                1,
                "the stack keeps its one contact (step {})",
                a.steps
            );
        }
        if let (Some(sa), Some(sb)) = (spring(&a), spring(&b)) {
            assert!(
                (sa - sb).norm() <= 1e-9 * sb.norm() + 1e-18,
                "history differs"
            );
        } else {
            assert_eq!(spring(&a).is_some(), spring(&b).is_some());
        }
        assert!(
            ((momentum(&a) - p0) / p0).abs() < 1e-12,
            "x momentum changed on a frictionless floor"
        );
    }
    assert!(crossed[0] && crossed[1], "both cubes must cross x = L");
    assert!(
        spring(&a).unwrap().norm() > 0.0,
        "the top cube sticks with a loaded spring"
    );
    assert_eq!(
        a.neighbours.builds, b.neighbours.builds,
        "wrapping must not rebuild the neighbour list"
    );
}

#[test]
fn a_period_too_short_for_the_particles_is_refused() {
    let mut w = study_world(1e-6, Vec3::zeros(), 0.5, 0.45, 0.3, 0.56);
    add(
        &mut w,
        Shape::Sphere(Sphere::new(1e-3).unwrap()),
        Vec3::zeros(),
        Quat::identity(),
        Vec3::zeros(),
    );
    // 2 (2 r + skin) = 2 (2 + 0.3) mm = 4.6 mm.
    match w.set_periodic(0, 0.0, 4.5e-3) {
        Err(DemError::InvalidParameter { name, .. }) => assert_eq!(name, "period"),
        other => panic!("expected an InvalidParameter error, got {other:?}"),
    }
    assert!(w.periodic.axes[0].is_none(), "a refused period is not kept");
    w.set_periodic(0, 0.0, 4.7e-3).unwrap();
    // A larger particle added later makes the next force evaluation refuse.
    add(
        &mut w,
        Shape::Sphere(Sphere::new(2e-3).unwrap()),
        Vec3::new(0.0, 0.0, 5e-3),
        Quat::identity(),
        Vec3::zeros(),
    );
    assert!(matches!(
        w.compute_forces(),
        Err(DemError::InvalidParameter { .. })
    ));
    assert!(w.set_periodic(3, 0.0, 1.0).is_err());
    assert!(w.set_periodic(0, 1.0, 1.0).is_err());
}

fn periodic_bed() -> World {
    let mut w = study_world(2e-6, Vec3::new(0.0, 0.0, -9.81), 0.5, 0.45, 0.15, 0.56);
    let sh: Vec<usize> = shapes().into_iter().map(|(_, s)| w.add_shape(s)).collect();
    let mut k = 0u32;
    for i in 0..4 {
        for j in 0..3 {
            for l in 0..3 {
                let h = |s: u32| ((k * 7919 + s * 104729) % 1000) as f64 / 1000.0 - 0.5;
                // The bed straddles x = 0 (= L) and y = 0 (= L).
                let pos = Vec3::new(
                    i as f64 * 2.2e-3 - 4e-3,
                    j as f64 * 2.2e-3 - 2e-3,
                    l as f64 * 2.2e-3 + 1.5e-3,
                ) + Vec3::new(h(1), h(2), h(3)) * 2e-4;
                let q = Quat::from_scaled_axis(Vec3::new(h(4), h(5), h(6)) * 3.0);
                w.add_particle(
                    sh[(k % 3) as usize],
                    0,
                    pos,
                    q,
                    Vec3::new(0.3, 0.1, 0.0),
                    Vec3::zeros(),
                )
                .unwrap();
                k += 1;
            }
        }
    }
    w.add_wall(Wall::plane(Vec3::zeros(), Vec3::z(), 1))
        .unwrap();
    w.set_periodic(0, 0.0, 10e-3).unwrap();
    w.set_periodic(1, 0.0, 8e-3).unwrap();
    w
}

#[test]
fn periodic_step_is_thread_count_independent() {
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut w = periodic_bed();
            w.step(300).unwrap();
            let pos = &w.particles.pos;
            let cross = w
                .contacts
                .iter()
                .filter(|c| !c.key.is_wall())
                .filter(|c| {
                    let d = pos[c.key.b as usize] - pos[c.key.a as usize];
                    w.periodic.shift(&d).norm() > 0.0
                })
                .count();
            (
                w.particles.pos.clone(),
                w.particles.quat.clone(),
                w.particles.image.clone(),
                w.contacts.len(),
                cross,
            )
        })
    };
    let (a, b) = (run(1), run(2));
    assert!(a.4 > 0, "some contacts must cross the boundary");
    assert_eq!(a, b, "1 vs 2 threads");
}
