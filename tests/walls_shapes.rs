//! Box, cylinder and cone walls against closed forms and independent references.

mod common;
use common::*;
use dem_shapes::apparatus::Wall;
use dem_shapes::contact::{contact_gauge_frustum, CurvatureRule, FrustumSide, SqPose};
use dem_shapes::math::{Quat, Vec3};
use dem_shapes::shape::{Shape, Sphere, Superquadric};
use dem_shapes::world::World;
use parry3d_f64::math::Isometry;
use parry3d_f64::shape::{Ball, Cuboid};

fn world() -> World {
    study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56)
}

fn sphere(w: &mut World, r: f64, pos: Vec3) -> usize {
    add(
        w,
        Shape::Sphere(Sphere::new(r).unwrap()),
        pos,
        Quat::identity(),
        Vec3::zeros(),
    )
}

/// Static Hertz force 4/3 Y* sqrt(R*) δ^1.5 between particle and wall materials.
fn hertz(w: &World, r_eff: f64, d: f64) -> f64 {
    4.0 / 3.0 * w.materials.params(0, 1).y_eff * r_eff.sqrt() * d.powf(1.5)
}

#[test]
fn sphere_inside_cylinder_gets_the_closed_form_force() {
    let (rc, r) = (10e-3, 1e-3);
    let mut w = world();
    // Axis along (1, 1, 1) through (1, 2, 3) mm; the sphere 5 µm into the wall at mid-height.
    let axis = Vec3::new(1.0, 1.0, 1.0).normalize();
    let base = Vec3::new(1e-3, 2e-3, 3e-3);
    let radial = axis.cross(&Vec3::x()).normalize();
    let d = 5e-6;
    sphere(&mut w, r, base + axis * 8e-3 + radial * (rc - r + d));
    w.add_wall(Wall::frustum(base, axis, rc, rc, 20e-3, true, true, 1).unwrap())
        .unwrap();
    w.compute_forces().unwrap();
    assert_eq!(w.contacts.len(), 1);
    let c = &w.contacts[0];
    assert!((c.geom.overlap - d).abs() < 1e-15);
    assert!((c.geom.normal - radial).norm() < 1e-12);
    // Concave wall, mean curvature 1/(2 R_c): 1/R* = 1/r − 1/(2 R_c).
    let r_eff = 1.0 / (1.0 / r - 0.5 / rc);
    let f = w.particles.force[0];
    let want = hertz(&w, r_eff, d);
    assert!((f + radial * want).norm() < 1e-9 * want, "{f:?} vs {want}");
    // Above the top (open), far from the caps: nothing; on the closed bottom: the plane force.
    let mut w2 = world();
    sphere(&mut w2, r, base + axis * (r - d));
    w2.add_wall(Wall::frustum(base, axis, rc, rc, 20e-3, true, false, 1).unwrap())
        .unwrap();
    w2.compute_forces().unwrap();
    assert_eq!(w2.contacts.len(), 1);
    let want = hertz(&w2, r, d);
    assert!((w2.particles.force[0] - axis * want).norm() < 1e-9 * want);
    w2.walls[0].kind = Wall::frustum(base, axis, rc, rc, 20e-3, false, false, 1)
        .unwrap()
        .kind;
    w2.compute_forces().unwrap();
    assert_eq!(w2.contacts.len(), 0, "open end: no cap contact");
}

#[test]
fn sphere_in_a_funnel_touches_the_generator() {
    // Funnel: radius 2 mm at the bottom, 12 mm at 10 mm height (45°).
    let (r0, r1, h, r) = (2e-3, 12e-3, 10e-3, 1e-3);
    let mut w = world();
    let z = 5e-3;
    let rho_wall = r0 + (r1 - r0) * z / h;
    // Normal distance to the 45° generator from (ρ, z): (ρ − r(z)) cos 45°.
    let d = 4e-6;
    let rho = rho_wall - (r - d) * 2f64.sqrt();
    sphere(&mut w, r, Vec3::new(rho, 0.0, z));
    w.add_wall(Wall::frustum(Vec3::zeros(), Vec3::z(), r0, r1, h, false, false, 1).unwrap())
        .unwrap();
    w.compute_forces().unwrap();
    assert_eq!(w.contacts.len(), 1);
    let c = &w.contacts[0];
    assert!((c.geom.overlap - d).abs() < 1e-14, "{}", c.geom.overlap);
    let n = Vec3::new(1.0, 0.0, -1.0).normalize();
    assert!((c.geom.normal - n).norm() < 1e-12, "{:?}", c.geom.normal);
    // Below the orifice the wall does not exist.
    w.particles.pos[0] = Vec3::new(0.0, 0.0, -2e-3);
    w.invalidate();
    w.compute_forces().unwrap();
    assert_eq!(w.contacts.len(), 0);
}

/// The deepest depth ρ − rc of the posed SQ beyond a cylinder of radius `rc` about the z axis,
/// from a fine sampling of its surface refined around the best sample (independent of the
/// contact's iteration).
fn sampled_depth(sq: &Superquadric, r: &nalgebra::Matrix3<f64>, pos: &Vec3, rc: f64) -> f64 {
    let rho_at = |th: f64, ph: f64| {
        let u = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
        let x = pos + r * sq.radial_point(&u);
        (x.x * x.x + x.y * x.y).sqrt()
    };
    let (mut best, mut bt, mut bp) = (0.0, 0.0, 0.0);
    let m = 400;
    let pi = std::f64::consts::PI;
    for i in 0..=m {
        for j in 0..2 * m {
            let (th, ph) = (pi * i as f64 / m as f64, pi * j as f64 / m as f64);
            let v = rho_at(th, ph);
            if v > best {
                (best, bt, bp) = (v, th, ph);
            }
        }
    }
    for k in 0..6 {
        let s = pi / m as f64 * 2.0 * 0.1f64.powi(k);
        let (ct, cp) = (bt, bp);
        for i in 0..=60 {
            for j in 0..=60 {
                let th = ct - s + 2.0 * s * i as f64 / 60.0;
                let ph = cp - s + 2.0 * s * j as f64 / 60.0;
                let v = rho_at(th, ph);
                if v > best {
                    (best, bt, bp) = (v, th, ph);
                }
            }
        }
    }
    best - rc
}

fn cylinder(rc: f64) -> FrustumSide {
    FrustumSide {
        base: Vec3::zeros(),
        axis: Vec3::z(),
        r0: rc,
        r1: rc,
        height: 5e-3,
        rim_bottom: false,
        rim_top: false,
    }
}

#[test]
fn sq_inside_cylinder_matches_sampled_deepest_point() {
    let sq = Superquadric::new(Vec3::new(1e-3, 0.6e-3, 0.8e-3), 6.0, 4.0).unwrap();
    let q = Quat::from_axis_angle(
        &nalgebra::Unit::new_normalize(Vec3::new(1.0, -2.0, 0.5)),
        0.9,
    );
    let r = *q.to_rotation_matrix().matrix();
    let rc = 6e-3;
    let pos = Vec3::new(rc - 0.9e-3, 0.3e-3, 2e-3);
    let pose = SqPose {
        shape: &sq,
        pos,
        rot: r,
    };
    let c = contact_gauge_frustum(&pose, &cylinder(rc), &CurvatureRule::default(), 1e-3).unwrap();
    let want = sampled_depth(&sq, &r, &pos, rc);
    assert!(want > 0.0);
    assert!(
        (c.overlap - want).abs() < 1e-10 * 1e-3,
        "{} vs sampled {}",
        c.overlap,
        want
    );
    assert!(
        c.overlap >= want - 1e-15,
        "the deepest point found is at least as deep as any sample"
    );
}

/// Blocky cubes at a ring wall (the Jenike cell's case), where the support point runs along an
/// edge as the direction turns: the contact's normal must be the radial direction through its
/// deepest point (the point lies in its own meridian plane), and its depth the sampled deepest
/// depth.
#[test]
fn blocky_cube_inside_cylinder_finds_its_deepest_point() {
    let rc = 6e-3;
    for (n, axis, angle) in [
        (4.0, Vec3::new(0.3, 1.0, -0.2), 0.7),
        (8.0, Vec3::new(1.0, 0.4, 0.9), 0.5),
        (10.0, Vec3::new(-0.5, 0.2, 1.0), 0.35),
    ] {
        let sq = Superquadric::new(Vec3::new(1e-3, 1e-3, 1e-3), n, n).unwrap();
        let q = Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle);
        let r = *q.to_rotation_matrix().matrix();
        let pos = Vec3::new(rc - 1.1e-3, 0.4e-3, 2e-3);
        let pose = SqPose {
            shape: &sq,
            pos,
            rot: r,
        };
        let c = contact_gauge_frustum(&pose, &cylinder(rc), &CurvatureRule::default(), 1e-3)
            .expect("the cube reaches beyond the wall");
        let deepest = c.point + c.normal * (0.5 * c.overlap);
        let radial = Vec3::new(deepest.x, deepest.y, 0.0).normalize();
        assert!(
            (c.normal - radial).norm() < 1e-10,
            "N{n}: normal {:?} off the radial direction {:?}",
            c.normal,
            radial
        );
        let want = sampled_depth(&sq, &r, &pos, rc);
        assert!(
            (c.overlap - want).abs() < 1e-9 * 1e-3 && c.overlap >= want - 1e-15,
            "N{n}: {} vs sampled {}",
            c.overlap,
            want
        );
    }
}

#[test]
fn box_inside_corner_gives_three_face_contacts() {
    let mut w = world();
    let (lo, hi) = (Vec3::new(-5e-3, -4e-3, 0.0), Vec3::new(5e-3, 4e-3, 6e-3));
    let (r, d) = (1e-3, [1e-6, 2e-6, 3e-6]);
    sphere(
        &mut w,
        r,
        Vec3::new(hi.x - r + d[0], lo.y + r - d[1], lo.z + r - d[2]),
    );
    w.add_wall(Wall::cuboid(lo, hi, true, 1).unwrap()).unwrap();
    w.compute_forces().unwrap();
    assert_eq!(w.contacts.len(), 3);
    let f = w.particles.force[0];
    let want = Vec3::new(-hertz(&w, r, d[0]), hertz(&w, r, d[1]), hertz(&w, r, d[2]));
    assert!((f - want).norm() < 1e-9 * want.norm(), "{f:?} vs {want:?}");
}

#[test]
fn sphere_outside_a_solid_box_matches_parry_at_faces_edges_and_corners() {
    let (lo, hi) = (Vec3::new(-2e-3, -3e-3, -1e-3), Vec3::new(2e-3, 3e-3, 1e-3));
    let r = 1e-3;
    let cub = Cuboid::new(0.5 * (hi - lo));
    for dir in [
        Vec3::new(0.0, 0.0, 1.0),
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(1.0, -1.0, 1.0),
        Vec3::new(0.3, 1.0, 0.0),
    ] {
        let dir = dir.normalize();
        // Start from the surface point nearest the direction and back off to 3 µm overlap.
        let mut x = Vec3::new(
            (dir.x.signum() * hi.x).clamp(lo.x, hi.x) * (dir.x != 0.0) as i32 as f64,
            (dir.y.signum() * hi.y).clamp(lo.y, hi.y) * (dir.y != 0.0) as i32 as f64,
            (dir.z.signum() * hi.z).clamp(lo.z, hi.z) * (dir.z != 0.0) as i32 as f64,
        );
        if dir.y != 0.0 && dir.x != 0.0 && dir.z == 0.0 {
            x = Vec3::new(0.3e-3, hi.y, 0.0); // a face point
        }
        let c = x + dir * (r - 3e-6);
        let mut w = world();
        sphere(&mut w, r, c);
        w.add_wall(Wall::cuboid(lo, hi, false, 1).unwrap()).unwrap();
        w.compute_forces().unwrap();
        let reference = parry3d_f64::query::contact(
            &Isometry::identity(),
            &cub,
            &Isometry::translation(c.x, c.y, c.z),
            &Ball::new(r),
            0.0,
        )
        .unwrap()
        .unwrap();
        assert_eq!(w.contacts.len(), 1, "{dir:?}");
        let g = &w.contacts[0].geom;
        assert!(
            (g.overlap + reference.dist).abs() < 1e-13,
            "{dir:?}: {} vs {}",
            g.overlap,
            -reference.dist
        );
        assert!(
            (g.normal + reference.normal1.into_inner()).norm() < 1e-9,
            "{dir:?}"
        );
    }
}

#[test]
fn sq_on_a_closed_cylinder_bottom_and_a_box_floor_equals_the_plane() {
    let sq = Superquadric::cube(1e-3, 5.0).unwrap();
    let q = Quat::from_axis_angle(
        &nalgebra::Unit::new_normalize(Vec3::new(1.0, 0.4, 0.0)),
        0.4,
    );
    let run = |wall: Wall| {
        let mut w = world();
        add(
            &mut w,
            Shape::Superquadric(sq.clone()),
            Vec3::new(0.1e-3, 0.0, 1.0e-3),
            q,
            Vec3::new(0.01, 0.0, -0.01),
        );
        w.add_wall(wall).unwrap();
        w.step(3).unwrap();
        (w.particles.force[0], w.particles.torque[0])
    };
    let (fp, tp) = run(Wall::plane(Vec3::zeros(), Vec3::z(), 1));
    assert!(fp.norm() > 0.0);
    for wall in [
        Wall::frustum(Vec3::zeros(), Vec3::z(), 8e-3, 8e-3, 10e-3, true, false, 1).unwrap(),
        Wall::cuboid(
            Vec3::new(-5e-3, -5e-3, 0.0),
            Vec3::new(5e-3, 5e-3, 10e-3),
            true,
            1,
        )
        .unwrap(),
        Wall::cuboid(
            Vec3::new(-5e-3, -5e-3, -2e-3),
            Vec3::new(5e-3, 5e-3, 0.0),
            false,
            1,
        )
        .unwrap(),
    ] {
        let (f, t) = run(wall);
        assert!((f - fp).norm() < 1e-9 * fp.norm(), "{f:?} vs {fp:?}");
        assert!(
            (t - tp).norm() < 1e-9 * tp.norm() + 1e-18,
            "{t:?} vs {tp:?}"
        );
    }
}
