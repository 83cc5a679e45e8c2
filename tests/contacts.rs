//! Contact geometry and forces checked against symmetry and against equivalent closed forms.

mod common;
use common::*;
use dem_shapes::contact::{contact_ball_plane, contact_sq_plane, CurvatureRule, SqPose};
use dem_shapes::math::{Mat3, Quat, Vec3};
use dem_shapes::shape::{MultiSphere, Shape, Sphere, Superquadric};
use parry3d_f64::math::Isometry;
use parry3d_f64::shape::HalfSpace;

fn rot(axis: Vec3, angle: f64) -> Quat {
    Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
}

/// Two bodies overlapping along an oblique direction, with relative normal and tangential
/// velocity and spin; returns the force on each after one force evaluation and one step.
fn pair_forces(a: Shape, b: Shape) -> Vec<Vec3> {
    let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
    let d = Vec3::new(0.3, -0.5, 0.8).normalize();
    let r = 1e-3;
    let gap = 2.0 * r - 2e-5;
    add(
        &mut w,
        a,
        Vec3::zeros(),
        rot(Vec3::new(1.0, 2.0, 3.0), 0.7),
        Vec3::zeros(),
    );
    add(
        &mut w,
        b,
        d * gap,
        rot(Vec3::new(-1.0, 0.5, 2.0), 1.9),
        Vec3::new(0.01, 0.02, -0.03),
    );
    w.particles.omega[1] = Vec3::new(3.0, -1.0, 2.0);
    let mut out = Vec::new();
    w.compute_forces().unwrap();
    out.extend_from_slice(&w.particles.force);
    out.extend_from_slice(&w.particles.torque);
    w.step(3).unwrap();
    out.extend_from_slice(&w.particles.force);
    out.extend_from_slice(&w.particles.torque);
    out
}

#[test]
fn sq_n2_gives_the_sphere_force() {
    let sq = || Shape::Superquadric(Superquadric::cube(1e-3, 2.0).unwrap());
    let sp = || Shape::Sphere(Sphere::new(1e-3).unwrap());
    let f_sq = pair_forces(sq(), sq());
    let f_sp = pair_forces(sp(), sp());
    let f_mixed = pair_forces(sp(), sq());
    let scale = f_sp[0].norm();
    assert!(scale > 0.0);
    for k in 0..f_sp.len() {
        let tol = 1e-6 * if k % 4 < 2 { scale } else { scale * 1e-3 };
        assert!(
            (f_sq[k] - f_sp[k]).norm() <= tol,
            "entry {k}: {:?} vs {:?}",
            f_sq[k],
            f_sp[k]
        );
        assert!((f_mixed[k] - f_sp[k]).norm() <= tol, "mixed entry {k}");
    }
}

#[test]
fn sq_n2_on_a_wall_gives_the_sphere_force() {
    let run = |s: Shape| {
        let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
        add(
            &mut w,
            s,
            Vec3::new(0.0, 0.0, 1e-3 - 1e-5),
            rot(Vec3::new(1.0, 1.0, 0.0), 0.4),
            Vec3::new(0.01, 0.0, -0.01),
        );
        floor(&mut w);
        w.step(5).unwrap();
        (w.particles.force[0], w.particles.torque[0])
    };
    let (fs, ts) = run(Shape::Sphere(Sphere::new(1e-3).unwrap()));
    let (fq, tq) = run(Shape::Superquadric(Superquadric::cube(1e-3, 2.0).unwrap()));
    assert!((fs - fq).norm() < 1e-6 * fs.norm(), "{fs:?} vs {fq:?}");
    assert!(
        (ts - tq).norm() < 1e-6 * fs.norm() * 1e-3,
        "{ts:?} vs {tq:?}"
    );
}

#[test]
fn mirror_symmetric_sqs_touch_on_the_mirror_plane() {
    // B is A reflected in the plane x = 0: position (−x, y, z), rotation M R M, M = diag(−1, 1, 1).
    let m = Mat3::from_diagonal(&Vec3::new(-1.0, 1.0, 1.0));
    for (n, angle) in [(4.0, 0.3), (6.0, 1.1), (10.0, 2.0), (3.0, 0.8)] {
        let qa = rot(Vec3::new(0.4, -1.0, 0.7), angle);
        let rb = m * qa.to_rotation_matrix().matrix() * m;
        let qb = Quat::from_matrix(&rb);
        let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
        let sq = Superquadric::new(Vec3::new(1e-3, 0.7e-3, 0.5e-3), n, n + 1.0).unwrap();
        let x = 0.5e-3;
        add(
            &mut w,
            Shape::Superquadric(sq.clone()),
            Vec3::new(-x, 1e-4, 0.0),
            qa,
            Vec3::zeros(),
        );
        add(
            &mut w,
            Shape::Superquadric(sq),
            Vec3::new(x, 1e-4, 0.0),
            qb,
            Vec3::zeros(),
        );
        w.compute_forces().unwrap();
        assert_eq!(w.contacts.len(), 1, "N{n}: expected one contact");
        let c = &w.contacts[0];
        assert!(
            c.point().x.abs() < 1e-12,
            "N{n}: contact point off the mirror plane: {:?}",
            c.geom.point
        );
        assert!(
            (c.geom.normal.x.abs() - 1.0).abs() < 1e-9,
            "normal {:?}",
            c.geom.normal
        );
        // Equal and opposite forces, mirror images of each other.
        let (fa, fb) = (w.particles.force[0], w.particles.force[1]);
        assert!((fa + fb).norm() < 1e-12 * fa.norm());
        assert!(
            (m * fa - fb).norm() < 1e-9 * fa.norm() + 1e-15,
            "mirror of force {fa:?} {fb:?}"
        );
    }
}

trait PointOf {
    fn point(&self) -> Vec3;
}
impl PointOf for dem_shapes::world::ContactRecord {
    fn point(&self) -> Vec3 {
        self.geom.point
    }
}

#[test]
fn parry_half_space_query_order_is_pinned() {
    // Separated ball: no contact; penetrating ball: the exact depth.
    let hs = HalfSpace::new(nalgebra::Unit::new_normalize(Vec3::z()));
    let pose = Isometry::identity();
    assert!(contact_ball_plane(&Vec3::new(0.0, 0.0, 1.1), 1.0, &pose, &hs).is_none());
    let c = contact_ball_plane(&Vec3::new(0.0, 0.0, 0.9), 1.0, &pose, &hs).unwrap();
    assert!((c.overlap - 0.1).abs() < 1e-12);
    assert!((c.normal - (-Vec3::z())).norm() < 1e-12);
    assert!((c.point - Vec3::new(0.0, 0.0, -0.05)).norm() < 1e-12);
}

#[test]
fn sq_plane_depth_equals_the_lowest_surface_point() {
    for n in [2.0, 4.0, 8.0, 10.0] {
        let sq = Superquadric::cube(1.0, n).unwrap();
        let q = rot(Vec3::new(1.0, 0.3, -0.2), 0.6);
        let r = *q.to_rotation_matrix().matrix();
        let pose = SqPose {
            shape: &sq,
            pos: Vec3::new(0.0, 0.0, 0.9),
            rot: r,
        };
        let c = contact_sq_plane(
            &pose,
            &Vec3::zeros(),
            &Vec3::z(),
            &CurvatureRule::default(),
            1.0,
        )
        .unwrap();
        // Independent: sample the surface, then refine around the lowest sample.
        let z_at = |th: f64, ph: f64| {
            let u = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            (pose.pos + r * sq.radial_point(&u)).z
        };
        let (mut low, mut bt, mut bp) = (f64::INFINITY, 0.0, 0.0);
        let (ni, nj) = (300, 600);
        let (dth, dph) = (
            std::f64::consts::PI / ni as f64,
            2.0 * std::f64::consts::PI / nj as f64,
        );
        for i in 0..=ni {
            for j in 0..nj {
                let (th, ph) = (i as f64 * dth, j as f64 * dph);
                let z = z_at(th, ph);
                if z < low {
                    (low, bt, bp) = (z, th, ph);
                }
            }
        }
        for k in 0..6 {
            let (ct, cp) = (bt, bp);
            let shrink = 0.1f64.powi(k);
            let (st, sp) = (2.0 * dth * shrink, 2.0 * dph * shrink);
            for i in 0..=100 {
                for j in 0..=100 {
                    let th = ct - st + 2.0 * st * i as f64 / 100.0;
                    let ph = cp - sp + 2.0 * sp * j as f64 / 100.0;
                    let z = z_at(th, ph);
                    if z < low {
                        (low, bt, bp) = (z, th, ph);
                    }
                }
            }
        }
        assert!(
            (c.overlap - (-low)).abs() < 1e-10,
            "N{n}: overlap {} vs sampled {}",
            c.overlap,
            -low
        );
        assert!(
            c.overlap >= -low - 1e-12,
            "the support point must be at least as deep as any sample"
        );
    }
}

#[test]
fn ms8_face_on_face_has_four_sub_contacts() {
    let mut w = study_world(2e-6, Vec3::zeros(), 0.5, 0.45, 0.15, 0.56);
    let ms = || Shape::MultiSphere(MultiSphere::cube(2, 2e-3, false).unwrap());
    add(&mut w, ms(), Vec3::zeros(), Quat::identity(), Vec3::zeros());
    add(
        &mut w,
        ms(),
        Vec3::new(2e-3 - 1e-5, 0.0, 0.0),
        Quat::identity(),
        Vec3::zeros(),
    );
    w.compute_forces().unwrap();
    assert_eq!(w.contacts.len(), 4);
    let f = w.particles.force[1];
    // Four equal sphere contacts of overlap 1e-5 between radius-0.5 mm spheres.
    let p = *w.materials.params(0, 0);
    let r_eff: f64 = 0.25e-3;
    let one = 4.0 / 3.0 * p.y_eff * r_eff.sqrt() * (1e-5f64).powf(1.5);
    assert!(
        (f.x - 4.0 * one).abs() < 1e-9 * one,
        "{} vs {}",
        f.x,
        4.0 * one
    );
    w.settings.ms_rule = dem_shapes::force::MsRule::Advanced;
    w.compute_forces().unwrap();
    assert!((w.particles.force[1].x - one).abs() < 1e-9 * one);
}

/// The tracked correction (`solve_tracked`) between two overlapping SQ(N4) cubes: from the
/// converged midway point it settles in one Newton step; from a point moved along the contact by
/// a few hundredths of the size it either settles within its Newton and chord steps or hands the
/// full solve a point whose residual is no larger than the start's; from a point a whole size off
/// (a Newton step longer than a tenth of the length scale) it takes no step and hands back the
/// start.
#[test]
fn tracked_correction_settles_or_hands_back_its_best_point() {
    use dem_shapes::contact::{
        solve_midway, solve_tracked, ConvexGauge, MidwaySettings, TRACKED_TOLERANCE,
    };
    let sq = Superquadric::new(Vec3::new(1e-3, 1e-3, 1e-3), 4.0, 4.0).unwrap();
    let ra = *rot(Vec3::new(1.0, 2.0, 3.0), 0.7)
        .to_rotation_matrix()
        .matrix();
    let rb = *rot(Vec3::new(-1.0, 0.5, 2.0), 1.9)
        .to_rotation_matrix()
        .matrix();
    let d = Vec3::new(0.3, -0.5, 0.8).normalize();
    let reach = sq.support_value(&ra.tr_mul(&d)) + sq.support_value(&rb.tr_mul(&(-d)));
    let a = SqPose {
        shape: &sq,
        pos: Vec3::zeros(),
        rot: ra,
    };
    let b = SqPose {
        shape: &sq,
        pos: d * (reach - 2e-5),
        rot: rb,
    };
    let l = a.length_scale().min(b.length_scale());
    let residual = |x: &Vec3, lam: f64| {
        let (fa, ga) = a.value_grad(x);
        let (fb, gb) = b.value_grad(x);
        ((ga + gb * lam) * l).amax().max((fa - fb).abs())
    };
    let full = solve_midway(&a, &b, 0.5 * b.pos, 1.0, &MidwaySettings::default());
    assert!(full.converged);
    let at_solution = solve_tracked(&a, &b, full.x, full.lambda, TRACKED_TOLERANCE)
        .expect("the converged point settles");
    assert_eq!(at_solution.sol.iterations, 1);
    assert!((at_solution.sol.x - full.x).norm() < 1e-9 * l);
    let t = d.cross(&Vec3::z()).normalize();
    for k in 1..=5 {
        let x0 = full.x + t * (0.01 * k as f64 * l);
        match solve_tracked(&a, &b, x0, full.lambda, TRACKED_TOLERANCE) {
            Ok(s) => {
                assert!(s.sol.iterations <= 4 && s.sol.residual <= TRACKED_TOLERANCE);
                assert!((s.sol.x - full.x).norm() < 1e-6 * l, "k = {k}");
            }
            Err(miss) => {
                assert!(miss.steps <= 4);
                assert!(
                    residual(&miss.x, miss.lambda) <= residual(&x0, full.lambda),
                    "k = {k}: the point handed on is worse than the start"
                );
            }
        }
    }
    let far = full.x + t * (2.0 * l);
    match solve_tracked(&a, &b, far, full.lambda, TRACKED_TOLERANCE) {
        Ok(s) => panic!("a point a size off settled: {s:?}"),
        Err(miss) => {
            assert_eq!(miss.steps, 0);
            assert_eq!(miss.x, far);
        }
    }
}
