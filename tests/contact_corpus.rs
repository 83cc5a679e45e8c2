//! The hard-case corpus for SQ–SQ contact, Rust side (proptest, seeded: failures replay from
//! `proptest-regressions/`). The independent-reference comparison is the Python corpus
//! (tests/python/test_contact_corpus.py); here every case is checked against what holds for the
//! exact solution whatever the method:
//! - the solve converges within the documented bound (60 Newton iterations per solve, at most two
//!   solves), or is flagged `fallback`, and the geometry is finite with overlap > 0;
//! - the normal points from A to B: n·(c_B − c_A) > 0 (both level sets through X0 are scaled
//!   copies of convex bodies about their centres, so n·(X0 − c_A) > 0 and n·(c_B − X0) > 0);
//! - swapping A and B gives the same overlap and the reversed normal;
//! - a rigid motion of the whole pair moves the result with it;
//! - the two surface points point ± n δ/2 lie on the surfaces;
//! - analytic overlaps: face–face (exactly parallel), and edge/corner into a large flat face
//!   where the depth is the cube's edge/corner radial distance.
//!
//! More cases: `PROPTEST_CASES=5000 cargo test --release --test contact_corpus`.

use dem_shapes::contact::{
    contact_convex_convex, ConvexContact, ConvexGauge, CurvatureRule, MidwaySettings, SqPose,
    LOOSE_AFTER,
};
use dem_shapes::math::{Mat3, Quat, Vec3};
use dem_shapes::shape::Superquadric;
use proptest::prelude::*;

const R: f64 = 1e-3;
/// Documented bound: one warm or cold solve of at most 60 iterations, plus a cold retry.
const MAX_ITERATIONS: u32 = 120;

fn rot(axis: Vec3, angle: f64) -> Mat3 {
    *Quat::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle)
        .to_rotation_matrix()
        .matrix()
}

fn r_eq(s: &Superquadric) -> f64 {
    (3.0 * s.volume() / (4.0 * std::f64::consts::PI)).cbrt()
}

fn solve(a: &SqPose, b: &SqPose) -> ConvexContact {
    contact_convex_convex(
        a,
        b,
        (&a.pos, &a.rot),
        None,
        &MidwaySettings::default(),
        &CurvatureRule::default(),
        r_eq(a.shape),
        r_eq(b.shape),
    )
}

/// Touching centre distance along the current line of centres: |c_B − c_A| / (1 + t*), t* the
/// common gauge level at the midway point (the gauges are positively homogeneous).
/// None when the placement solve itself (bodies typically far apart) does not converge; such a
/// draw is rejected, not counted as a contact case.
fn touching_distance(a: &SqPose, b: &SqPose) -> Option<f64> {
    let c = solve(a, b);
    let x = a.pos + a.rot * c.warm.x_body_a;
    c.converged
        .then(|| (b.pos - a.pos).norm() / (1.0 + a.value(&x).max(b.value(&x))))
}

fn unit(v: [f64; 3]) -> Vec3 {
    let v = Vec3::new(v[0], v[1], v[2]);
    if v.norm() < 1e-6 {
        Vec3::z()
    } else {
        v.normalize()
    }
}

/// Everything that must hold for one pair; `r` the smaller body's smallest half-length.
fn check_pair(a: &SqPose, b: &SqPose, depth: f64) -> Result<(), TestCaseError> {
    let r = a.length_scale().min(b.length_scale());
    let r_max = a.bounding_radius().max(b.bounding_radius());
    let c = solve(a, b);
    prop_assert!(
        c.iterations <= MAX_ITERATIONS,
        "iterations {}",
        c.iterations
    );
    prop_assert!(c.converged || c.fallback);
    let Some(g) = c.geometry else {
        // Only a grazing case may be reported apart (the placement is accurate to ~1e-12 r).
        prop_assert!(depth <= 1e-9, "no contact at depth {depth:e} r");
        return Ok(());
    };
    prop_assert!(g.is_finite() && g.overlap > 0.0, "{g:?}");
    prop_assert!(g.radius_a > 0.0 && g.radius_b > 0.0);
    prop_assert!(
        g.normal.dot(&(b.pos - a.pos)) > 0.0,
        "normal points from B to A"
    );
    prop_assert!(g.overlap <= 2.0 * depth * r + 1e-6 * r + 0.05 * r * depth.sqrt());
    if !c.converged {
        return Ok(()); // a flagged fallback only has to be safe
    }
    // The surface points.
    let xa = g.point + g.normal * (0.5 * g.overlap);
    let xb = g.point - g.normal * (0.5 * g.overlap);
    prop_assert!(a.value(&xa).abs() < 1e-9, "x_A off A: {:e}", a.value(&xa));
    prop_assert!(b.value(&xb).abs() < 1e-9, "x_B off B: {:e}", b.value(&xb));
    // Swap symmetry.
    let s = solve(b, a);
    let Some(gs) = s.geometry else {
        // A grazing contact may be seen by one order only, at round-off depth.
        prop_assert!(
            g.overlap <= 1e-9 * r_max,
            "swapped pair apart, overlap {:e}",
            g.overlap
        );
        return Ok(());
    };
    prop_assert!(
        (gs.overlap - g.overlap).abs() <= 1e-9 * r + 1e-12 * r_max,
        "swap overlap {:e} vs {:e}",
        gs.overlap,
        g.overlap
    );
    prop_assert!((gs.normal + g.normal).norm() <= 1e-7, "swap normal");
    // Rigid motion of the pair.
    let m = rot(Vec3::new(0.3, -0.7, 0.2), 2.1);
    let t = Vec3::new(0.01, -0.02, 0.005);
    let a2 = SqPose {
        shape: a.shape,
        pos: m * a.pos + t,
        rot: m * a.rot,
    };
    let b2 = SqPose {
        shape: b.shape,
        pos: m * b.pos + t,
        rot: m * b.rot,
    };
    let Some(g2) = solve(&a2, &b2).geometry else {
        prop_assert!(
            g.overlap <= 1e-9 * r_max,
            "moved pair apart, overlap {:e}",
            g.overlap
        );
        return Ok(());
    };
    prop_assert!((g2.overlap - g.overlap).abs() <= 1e-9 * r + 1e-12 * r_max);
    prop_assert!((g2.normal - m * g.normal).norm() <= 1e-7);
    Ok(())
}

fn depth_strategy() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(1e-9),
        Just(1e-6),
        Just(1e-3),
        Just(0.05),
        Just(0.2),
        1e-9..0.2f64
    ]
}

fn blockiness() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(2.0),
        Just(4.0),
        Just(8.0),
        Just(10.0),
        Just(20.0),
        2.0..20.0f64
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// Random orientations, blockiness 2…20 with n1 ≠ n2, aspect ratios to 1:5, size ratio to 10.
    #[test]
    fn random_pairs_are_safe_and_consistent(
        na in (blockiness(), blockiness()),
        nb in (blockiness(), blockiness()),
        ha in (0.2..1.0f64, 0.2..1.0f64),
        hb in (0.2..1.0f64, 0.2..1.0f64),
        size in prop_oneof![Just(1.0), Just(0.1), Just(10.0), 0.1..10.0f64],
        qa in (proptest::array::uniform3(-1.0..1.0f64), 0.0..std::f64::consts::PI),
        qb in (proptest::array::uniform3(-1.0..1.0f64), 0.0..std::f64::consts::PI),
        dir in proptest::array::uniform3(-1.0..1.0f64),
        depth in depth_strategy(),
    ) {
        let sa = Superquadric::new(Vec3::new(R, R * ha.0, R * ha.1), na.0, na.1).unwrap();
        let sb = Superquadric::new(Vec3::new(R * hb.0, R, R * hb.1) * size, nb.0, nb.1).unwrap();
        let a = SqPose { shape: &sa, pos: Vec3::zeros(), rot: rot(unit(qa.0), qa.1) };
        let u = unit(dir);
        let mut b = SqPose { shape: &sb, pos: u * (R + size * R), rot: rot(unit(qb.0), qb.1) };
        let s0 = touching_distance(&a, &b);
        prop_assume!(s0.is_some(), "placement solve failed");
        let s0 = s0.unwrap();
        let r = sa.half.min().min(sb.half.min());
        b.pos = u * (s0 - depth * r);
        check_pair(&a, &b, depth)?;
    }

    /// Face–face, exactly parallel and 1e-9 rad off: the overlap is the analytic one.
    #[test]
    fn face_face_overlap_is_exact(
        n in prop_oneof![Just(4.0), Just(10.0), Just(20.0), 2.0..20.0f64],
        q in (proptest::array::uniform3(-1.0..1.0f64), 0.0..std::f64::consts::PI),
        depth in depth_strategy(),
        tilted in any::<bool>(),
    ) {
        let s = Superquadric::cube(R, n).unwrap();
        let ra = rot(unit(q.0), q.1);
        let rb = if tilted { ra * rot(Vec3::new(1.0, 0.3, 0.0), 1e-9) } else { ra };
        let a = SqPose { shape: &s, pos: Vec3::zeros(), rot: ra };
        let b = SqPose { shape: &s, pos: ra * Vec3::z() * (2.0 * R - depth * R), rot: rb };
        check_pair(&a, &b, depth)?;
        let g = solve(&a, &b).geometry.expect("face-face in contact");
        // Tilting by 1e-9 rad moves the faces by at most 1e-9 r at the face's edge.
        let tol = if tilted { 2e-9 * R } else { 1e-12 * R };
        prop_assert!((g.overlap - depth * R).abs() <= tol, "overlap {:e} vs {:e}", g.overlap, depth * R);
        let ang = (g.normal - ra * Vec3::z()).norm();
        prop_assert!(ang <= if tilted { 2e-9 } else { 1e-12 }, "normal off by {ang:e}");
    }

    /// An edge or a corner of a cube pressed into the middle of a large flat face (a 10:1 plate):
    /// by the mirror symmetries (edge) or the flatness of the plate there (corner, the face
    /// deviates from its plane by (s/a)^N / N), the overlap is the cube's radial distance to the
    /// edge, r √2 · 2^(−1/N), or corner, r √3 · 3^(−1/N), minus the centre's height.
    #[test]
    fn edge_and_corner_into_a_face_match_the_radial_depth(
        n in prop_oneof![Just(4.0), Just(8.0), Just(20.0), 4.0..20.0f64],
        nb in prop_oneof![Just(4.0), Just(10.0), 4.0..20.0f64],
        corner in any::<bool>(),
        depth in depth_strategy(),
        spin in 0.0..std::f64::consts::PI,
    ) {
        let cube = Superquadric::cube(R, n).unwrap();
        let plate = Superquadric::new(Vec3::new(10.0 * R, 10.0 * R, R), nb, nb).unwrap();
        let (ra, reach) = if corner {
            // diagonal (1,1,1) to −z
            let d = Vec3::repeat(1.0).normalize();
            let axis = d.cross(&(-Vec3::z()));
            let ang = d.dot(&(-Vec3::z())).acos();
            (rot(Vec3::z(), spin) * rot(axis, ang), R * 3f64.sqrt() * 3f64.powf(-1.0 / n))
        } else {
            (rot(Vec3::z(), spin) * rot(Vec3::x(), std::f64::consts::FRAC_PI_4),
             R * 2f64.sqrt() * 2f64.powf(-1.0 / n))
        };
        let b = SqPose { shape: &plate, pos: Vec3::zeros(), rot: Mat3::identity() };
        let a = SqPose { shape: &cube, pos: Vec3::z() * (R + reach - depth * R), rot: ra };
        check_pair(&a, &b, depth)?;
        let c = solve(&a, &b);
        let g = c.geometry.expect("in contact");
        prop_assert!((g.overlap - depth * R).abs() <= overlap_tolerance(c.iterations),
            "overlap {:e} vs {:e} after {} iterations", g.overlap, depth * R, c.iterations);
        // A corner on the flat middle of a blocky plate is a slowly converging (flat) case: the
        // solver may stop on the loose criterion, which holds the normal to √tol (1e-5).
        prop_assert!((g.normal + Vec3::z()).norm() <= 2e-5, "normal {:?}", g.normal);
    }
}

/// The overlap accuracy of the edge/corner-into-a-face cases: 1e-10 r under the strict
/// criterion; from `LOOSE_AFTER` (8) iterations on the solver checks the loose one (normal to
/// ~2e-5), which leaves an overlap error of second order in the tilt: reach θ² / 2
/// ≈ 1.6 r (2e-5)² / 2 ≈ 3.2e-10 r.
fn overlap_tolerance(iterations: u32) -> f64 {
    if iterations < LOOSE_AFTER {
        1e-10 * R
    } else {
        5e-10 * R
    }
}

/// Cases proptest found (an N8 edge into an N4 plate, stopped on the loose criterion after 9
/// and after 8 iterations with overlap errors of 1.44e-10 r and 1.06e-10 r): pinned.
#[test]
fn edge_n8_into_n4_plate_stopped_on_the_loose_criterion() {
    edge_n8_into_n4_plate(0.05, 1.3685187017006497);
    edge_n8_into_n4_plate(0.14852599511405998, 1.8218003559632752);
}

fn edge_n8_into_n4_plate(depth: f64, spin: f64) {
    let n = 8.0;
    let cube = Superquadric::cube(R, n).unwrap();
    let plate = Superquadric::new(Vec3::new(10.0 * R, 10.0 * R, R), 4.0, 4.0).unwrap();
    let reach = R * 2f64.sqrt() * 2f64.powf(-1.0 / n);
    let ra = rot(Vec3::z(), spin) * rot(Vec3::x(), std::f64::consts::FRAC_PI_4);
    let b = SqPose {
        shape: &plate,
        pos: Vec3::zeros(),
        rot: Mat3::identity(),
    };
    let a = SqPose {
        shape: &cube,
        pos: Vec3::z() * (R + reach - depth * R),
        rot: ra,
    };
    let c = solve(&a, &b);
    let g = c.geometry.expect("in contact");
    assert!((g.overlap - depth * R).abs() <= overlap_tolerance(c.iterations));
    assert!((g.normal + Vec3::z()).norm() <= 2e-5);
}
