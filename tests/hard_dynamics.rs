//! Dynamic hard cases: resting contact, elastic collisions (corner and edge first), a stack of
//! five cubes, a 10 m/s impact on a wall. Each prints what it measures (`--nocapture`).

mod common;
use common::*;
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{Shape, Sphere, Superquadric};
use dem_shapes::world::World;

const R: f64 = 1e-3;
const G: f64 = 9.81;

fn rot(axis: Vec3, angle: f64) -> Quat {
    Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
}

fn cube(n: f64) -> Shape {
    Shape::Superquadric(Superquadric::cube(R, n).unwrap())
}

/// Kinetic + gravitational + Hertz elastic energy (8/15) Y* sqrt(R*) δ^(5/2) of the contacts
/// (the study's materials: G = 1e7 Pa particles, 1e10 Pa walls, ν = 0.25).
fn mechanical_energy(w: &World) -> f64 {
    let p = &w.particles;
    let nu: f64 = 0.25;
    let y = |g: f64| 2.0 * g * (1.0 + nu);
    let y_star = |y1: f64, y2: f64| 1.0 / ((1.0 - nu * nu) / y1 + (1.0 - nu * nu) / y2);
    let elastic: f64 = w
        .contacts
        .iter()
        .map(|c| {
            let ys = if c.key.is_wall() {
                y_star(y(1e7), y(1e10))
            } else {
                y_star(y(1e7), y(1e7))
            };
            8.0 / 15.0 * ys * c.geom.effective_radius().sqrt() * c.geom.overlap.powf(2.5)
        })
        .sum();
    w.kinetic_energy()
        + elastic
        + (0..p.len())
            .map(|i| p.mass[i] * G * p.pos[i].z)
            .sum::<f64>()
}

fn max_speeds(w: &World) -> (f64, f64) {
    let p = &w.particles;
    let v = p.vel.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let om = p.omega.iter().map(|v| v.norm()).fold(0.0, f64::max);
    (v, om)
}

/// Equilibrium Hertz overlap of a column: start each cube at the contact with zero overlap and
/// let it settle; drift and energy are measured after the first 0.1 s.
fn column(n_cubes: usize, n: f64, dt: f64, t_end: f64) -> (World, Vec<Vec3>, f64, f64) {
    let mut w = study_world(dt, Vec3::new(0.0, 0.0, -G), 0.5, 0.45, 0.15, 0.56);
    floor(&mut w);
    for k in 0..n_cubes {
        let z = R + 2.0 * R * k as f64;
        add(
            &mut w,
            cube(n),
            Vec3::new(0.0, 0.0, z),
            Quat::identity(),
            Vec3::zeros(),
        );
    }
    let settle = (0.1 / dt).round() as u64;
    w.step(settle).unwrap();
    let p0 = w.particles.pos.clone();
    let e0 = mechanical_energy(&w);
    w.step(((t_end - 0.1) / dt).round() as u64).unwrap();
    (w, p0, e0, settle as f64 * dt)
}

fn check_column(n_cubes: usize, n: f64, dt: f64, energy_tol: f64) {
    let t0 = std::time::Instant::now();
    let (w, p0, e0, _) = column(n_cubes, n, dt, 1.0);
    let secs = t0.elapsed().as_secs_f64();
    let e1 = mechanical_energy(&w);
    let (v, om) = max_speeds(&w);
    let drift = w
        .particles
        .pos
        .iter()
        .zip(&p0)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    let tilt = w
        .particles
        .quat
        .iter()
        .map(|q| q.angle())
        .fold(0.0, f64::max);
    println!(
        "{n_cubes} × SQ(N{n}) column, dt {dt:e}, 1 s ({secs:.1} s wall): drift {drift:.2e} m, \
         tilt {tilt:.2e} rad, energy change {:.2e} J (of m g r = {:.2e}), residual |v| {v:.2e} m/s, \
         |ω| {om:.2e} rad/s",
        e1 - e0,
        w.particles.mass[0] * G * R
    );
    let mgr = w.particles.mass[0] * G * R;
    assert!(e1 - e0 <= energy_tol * mgr, "energy gain {:e}", e1 - e0);
    assert!(drift < 1e-3 * R, "drift {drift:e}");
    assert!(tilt < 1e-3, "tilt {tilt:e}");
    // Resting means at rest: a contact point that wanders over the flat faces keeps a cube
    // jittering (two SQ(N10) cubes: |ω| ≈ 1.5e-2 rad/s with the tracked method at 1e-8, 1e-5
    // at its default 1e-10, 2e-5 with the full solve).
    assert!(v < 1e-4 && om < 1e-3, "residual speeds {v:e} {om:e}");
    // Still standing: each cube above the one below by about one edge.
    for k in 1..n_cubes {
        let dz = w.particles.pos[k].z - w.particles.pos[k - 1].z;
        assert!((dz - 2.0 * R).abs() < 1e-2 * R, "gap {k}: {dz:e}");
    }
}

/// An SQ(N10) cube resting face-down on another (which rests on the floor), 1 s at the study's
/// dt = 2e-6.
#[test]
fn sq_n10_cube_rests_on_another_for_one_second() {
    check_column(2, 10.0, 2e-6, 1e-6);
}

/// Five SQ(N8) cubes stacked for 1 s. dt = 1e-5 (0.14 of the Rayleigh time, 6.9e-5 s) keeps the
/// test fast (about 1.3 s; at 2e-6 five times that); the two-cube case above runs at the study's
/// 2e-6. Measured at 1e-5: the stack rocks at |ω| ~ 0.4 rad/s and gains ~2e-5 m g r of energy
/// over 0.9 s, so the energy bound here is 1e-4 m g r (the two-cube case at 2e-6 holds 1e-6).
#[test]
fn stack_of_five_sq_n8_cubes_stays_standing() {
    check_column(5, 8.0, 1e-5, 1e-4);
}

/// Two SQ(N6) cubes collide head-on, frictionless, e = 1: kinetic energy (translational +
/// rotational) after separation equals the energy before to 1e-3.
fn elastic_collision(qa: Quat, label: &str, v: f64) -> f64 {
    let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.0, 1.0, 0.0);
    // Apart at the start: A's farthest point reaches r √3 < 1.8 r above its centre, B's lowest
    // at most 1.8 r below its centre.
    let a = add(
        &mut w,
        cube(6.0),
        Vec3::new(0.0, 0.0, -3.7 * R),
        qa,
        Vec3::new(0.0, 0.0, v),
    );
    let b = add(
        &mut w,
        cube(6.0),
        Vec3::new(0.3 * R, 0.2 * R, 0.0),
        rot(Vec3::new(1.0, 0.5, 0.2), 0.3),
        Vec3::new(0.0, 0.0, -v),
    );
    let _ = (a, b);
    let e0 = w.kinetic_energy();
    let (steps, peak) = run_through_contact(&mut w, 2_000_000);
    assert!(steps > 10, "{label}: no collision");
    assert!(w.contacts.is_empty(), "{label}: still in contact");
    let e1 = w.kinetic_energy();
    let spin = w.particles.omega[0].norm().max(w.particles.omega[1].norm());
    println!(
        "elastic {label} at {v} m/s: {steps} contact steps, peak overlap {:.2e} r, |ΔE|/E {:.2e}, spin-up \
         {spin:.2e} rad/s",
        peak / R,
        (e1 - e0).abs() / e0
    );
    (e1 - e0).abs() / e0
}

/// The time integration is not what limits energy conservation here (the error does not change
/// from dt = 2e-6 to 1e-7): the midway-point overlap, normal and point are not exactly the
/// gradient of one potential when the contact point moves over a curved corner, which costs
/// O(δ / r) of the energy (measured: 4.8e-4 at 0.01 m/s with δ = 3e-3 r, 2.8e-3 at 0.1 m/s with
/// δ = 2e-2 r). At the study's impact speed 0.01 m/s this is within 1e-3.
fn elastic_pair(qa: Quat, label: &str) {
    let slow = elastic_collision(qa, label, 0.01);
    let fast = elastic_collision(qa, label, 0.1);
    assert!(slow <= 1e-3, "{label}: |ΔE|/E = {slow:e} at 0.01 m/s");
    assert!(fast <= 5e-3, "{label}: |ΔE|/E = {fast:e} at 0.1 m/s");
}

#[test]
fn elastic_corner_first_collision_conserves_kinetic_energy() {
    // A's body diagonal (1,1,1) along +z, towards B.
    let d = Vec3::repeat(1.0).normalize();
    let qa = Quat::rotation_between(&d, &Vec3::z()).unwrap();
    elastic_pair(qa, "corner first");
}

#[test]
fn elastic_edge_first_collision_conserves_kinetic_energy() {
    elastic_pair(rot(Vec3::x(), std::f64::consts::FRAC_PI_4), "edge first");
}

#[test]
fn elastic_face_first_collision_conserves_kinetic_energy() {
    let e = elastic_collision(Quat::identity(), "face first", 0.1);
    assert!(e <= 1e-3, "face first: |ΔE|/E = {e:e}");
}

/// 10 m/s into a wall at the study's dt = 2e-6: the particle comes back, its peak overlap stays a
/// small fraction of its size (it does not tunnel), and the rebound ratio is near e = 0.5.
#[test]
fn ten_metres_per_second_into_a_wall_does_not_pass_through() {
    for (label, shape, q) in [
        (
            "sphere",
            Shape::Sphere(Sphere::new(R).unwrap()),
            Quat::identity(),
        ),
        ("SQ(N8) face", cube(8.0), Quat::identity()),
        (
            "SQ(N8) corner",
            cube(8.0),
            Quat::rotation_between(&Vec3::repeat(-1.0).normalize(), &(-Vec3::z())).unwrap(),
        ),
    ] {
        let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.0, 0.15, 0.0);
        floor(&mut w);
        add(
            &mut w,
            shape,
            Vec3::new(0.0, 0.0, 2.0 * R),
            q,
            Vec3::new(0.0, 0.0, -10.0),
        );
        let (steps, peak) = run_through_contact(&mut w, 100_000);
        let vz = w.particles.vel[0].z;
        println!(
            "10 m/s {label}: {steps} contact steps, peak overlap {:.3} r, v_after {vz:.3} m/s",
            peak / R
        );
        assert!(
            steps >= 20,
            "{label}: contact resolved in {steps} steps only"
        );
        // Undamped Hertz peak for the sphere, (15 m v² / (16 Y* sqrt(R)))^(2/5) = 0.33 r; the
        // soft study material (G = 1e7 Pa) makes it large, but far from passing through.
        assert!(peak < 0.5 * R, "{label}: overlap {peak:e}");
        assert!(
            w.particles.pos[0].z > 0.0 && vz > 0.0,
            "{label}: passed through or stuck"
        );
        assert!(vz < 10.0, "{label}: energy gain, v_after {vz}");
    }
}

/// An SQ(N4) cube dropped tilted onto a plane (e = 0.5, μ = 0.45, no rolling resistance) rocks
/// on its rounded faces and edges on one contact point for a long time: the slow decay of
/// resting SQ packings (ARCHITECTURE.md, on their slow decay). Rocking is allowed; gaining energy is
/// not: after the drop, kinetic + gravitational + elastic energy must never rise above its
/// running minimum by more than 1e-4 m g r, sampled every 0.5 ms for 0.4 s.
#[test]
fn rocking_sq_cube_on_a_plane_never_gains_energy() {
    let dt = 1e-5;
    let mut w = study_world(dt, Vec3::new(0.0, 0.0, -G), 0.5, 0.45, 0.15, 0.56);
    floor(&mut w);
    let q = rot(Vec3::z(), 0.3) * rot(Vec3::new(1.0, 1.0, 0.0), 0.5);
    let rb = cube(4.0).bounding_radius();
    add(
        &mut w,
        cube(4.0),
        Vec3::new(0.0, 0.0, 1.05 * rb),
        q,
        Vec3::zeros(),
    );
    w.step((0.05 / dt) as u64).unwrap();
    let mgr = w.particles.mass[0] * G * R;
    let (mut e_min, mut worst_rise, mut om_max) = (mechanical_energy(&w), 0.0f64, 0.0f64);
    let (e_start, mut om_late, mut most_contacts) = (e_min, 0.0f64, 0);
    for k in 0..800 {
        w.step(50).unwrap();
        let e = mechanical_energy(&w);
        assert!(e.is_finite());
        worst_rise = worst_rise.max(e - e_min);
        e_min = e_min.min(e);
        let om = max_speeds(&w).1;
        om_max = om_max.max(om);
        if k >= 600 {
            om_late = om_late.max(om);
        }
        most_contacts = most_contacts.max(w.contacts.len());
    }
    println!(
        "rocking SQ(N4) cube: |ω| up to {om_max:.1} rad/s ({om_late:.1} in the last 0.1 s), energy {:.4e} → {:.4e} J, worst rise \
         {worst_rise:.2e} J ({:.2e} m g r)",
        e_start,
        e_min,
        worst_rise / mgr
    );
    // The case must rock to the end, on one contact point: a long resting contact over
    // rounded faces and edges, not a cube that lies flat after the first bounce.
    assert!(
        om_late > 5.0,
        "still rocking in the last 0.1 s: |ω| max {om_late}"
    );
    assert_eq!(most_contacts, 1, "one contact point with the plane");
    assert!(e_min < e_start, "it dissipates");
    assert!(worst_rise < 1e-4 * mgr, "energy rose by {worst_rise:e} J");
}
