//! Superquadric geometry against independent computations: finite differences of the classic
//! shape function, analytic ellipsoid curvatures, and brute-force support points.

use dem_shapes::math::Vec3;
use dem_shapes::shape::Superquadric;
use proptest::prelude::*;

/// The textbook shape function evaluated directly (no scaling), for moderate exponents.
fn f_direct(s: &Superquadric, p: &Vec3) -> f64 {
    let (a, b, c) = (s.half.x, s.half.y, s.half.z);
    ((p.x / a).abs().powf(s.n2) + (p.y / b).abs().powf(s.n2)).powf(s.n1 / s.n2)
        + (p.z / c).abs().powf(s.n1)
        - 1.0
}

#[test]
fn gauge_has_the_same_zero_set_as_f_and_large_n_does_not_overflow() {
    for &(n1, n2) in &[
        (2.0, 2.0),
        (4.0, 4.0),
        (3.0, 7.0),
        (10.0, 10.0),
        (20.0, 20.0),
    ] {
        let s = Superquadric::new(Vec3::new(1.0, 0.7, 0.4), n1, n2).unwrap();
        for k in 0..50 {
            let t = k as f64 * 0.37;
            let d = Vec3::new(
                t.cos() * (1.3 * t).sin(),
                t.sin() * (1.3 * t).sin(),
                (1.3 * t).cos(),
            );
            let x = s.radial_point(&d);
            assert!(s.value(&x).abs() < 1e-14, "g on surface");
            assert!(f_direct(&s, &x).abs() < 1e-11, "f on surface n=({n1},{n2})");
            // Far outside, f overflows in double for large n, the gauge does not.
            let far = x * 1e3;
            let g = s.value(&far);
            assert!(g.is_finite() && (g - 999.0).abs() < 1e-9);
            let e = s.eval(&far);
            assert!(e.grad.iter().chain(e.hess.iter()).all(|v| v.is_finite()));
        }
    }
}

#[test]
fn n20_gauge_matches_direct_formula_near_the_surface() {
    let s = Superquadric::cube(1.0, 20.0).unwrap();
    for &p in &[
        Vec3::new(0.9, 0.3, 0.2),
        Vec3::new(0.95, 0.95, 0.1),
        Vec3::new(0.7, 0.7, 0.7),
    ] {
        let g = s.value(&p);
        let f = f_direct(&s, &p);
        assert!(((g + 1.0).powf(20.0) - 1.0 - f).abs() < 1e-12 * (1.0 + f.abs()));
    }
}

/// Gradient and Hessian of one gauge evaluation `e` at `p` against central finite differences of
/// the gauge's value and gradient.
fn matches_finite_differences(
    s: &Superquadric,
    p: &Vec3,
    e: &dem_shapes::shape::GaugeEval,
) -> Result<(), TestCaseError> {
    let h = 1e-6;
    for k in 0..3 {
        let mut dp = Vec3::zeros();
        dp[k] = h;
        let gfd = (s.value(&(p + dp)) - s.value(&(p - dp))) / (2.0 * h);
        prop_assert!((gfd - e.grad[k]).abs() < 1e-6 * (1.0 + e.grad[k].abs()));
        let (_, gp) = s.value_grad(&(p + dp));
        let (_, gm) = s.value_grad(&(p - dp));
        for l in 0..3 {
            let hfd = (gp[l] - gm[l]) / (2.0 * h);
            prop_assert!(
                (hfd - e.hess[(l, k)]).abs() < 1e-4 * (1.0 + e.hess[(l, k)].abs()),
                "N({}, {}) H[{l},{k}] fd {hfd} analytic {}",
                s.n1,
                s.n2,
                e.hess[(l, k)]
            );
        }
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, .. ProptestConfig::default() })]
    /// Gradient and Hessian of the gauge against central finite differences of the gauge.
    #[test]
    fn gradient_and_hessian_match_finite_differences(
        x in -1.2f64..1.2, y in -1.2f64..1.2, z in -1.2f64..1.2,
        n1 in 2.0f64..12.0, n2 in 2.0f64..12.0,
    ) {
        let p = Vec3::new(x, y, z);
        prop_assume!(p.x.abs() > 0.05 && p.y.abs() > 0.05 && p.z.abs() > 0.05);
        let s = Superquadric::new(Vec3::new(1.0, 0.8, 0.6), n1, n2).unwrap();
        matches_finite_differences(&s, &p, &s.eval(&p))?;
    }

    /// The same for the equal-exponent cubes of the study at their integer blockiness, where
    /// the ellipsoid (N = 2) is closed form and `eval_near` is the single-level Hessian.
    #[test]
    fn integer_n_gauges_match_finite_differences(
        x in -1.2f64..1.2, y in -1.2f64..1.2, z in -1.2f64..1.2,
        k in 0usize..7,
    ) {
        let n = [2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 20.0][k];
        let p = Vec3::new(x, y, z);
        prop_assume!(p.x.abs() > 0.05 && p.y.abs() > 0.05 && p.z.abs() > 0.05);
        let s = Superquadric::new(Vec3::new(1.0, 0.8, 0.6), n, n).unwrap();
        for e in [s.eval(&p), s.eval_near(&p)] {
            prop_assert!((e.value - s.value(&p)).abs() < 1e-14);
            matches_finite_differences(&s, &p, &e)?;
        }
    }

    /// The closed-form support point beats every sampled surface point in its direction.
    #[test]
    fn support_point_is_the_farthest(
        dx in -1.0f64..1.0, dy in -1.0f64..1.0, dz in -1.0f64..1.0,
        n in prop_oneof![Just(4.0), Just(5.0), 2.0f64..10.0], equal in any::<bool>(),
    ) {
        let d = Vec3::new(dx, dy, dz);
        prop_assume!(d.norm() > 1e-3);
        // n1 = n2 takes the one-norm path, n1 ≠ n2 the nested one.
        let n2 = if equal { n } else { 0.5 * n + 1.0 };
        let s = Superquadric::new(Vec3::new(1.0, 0.5, 0.8), n, n2).unwrap();
        let sp = s.support_point(&d);
        prop_assert!(s.value(&sp).abs() < 1e-12);
        let best = d.dot(&sp);
        for i in 0..40 {
            for j in 0..80 {
                let th = std::f64::consts::PI * (i as f64 + 0.5) / 40.0;
                let ph = 2.0 * std::f64::consts::PI * j as f64 / 80.0;
                let u = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                let x = s.radial_point(&u);
                prop_assert!(d.dot(&x) <= best + 1e-12);
            }
        }
    }
}

proptest! {
    /// The one-norm support function of the n1 = n2 case equals d · (the support point) (the
    /// point is projected onto the surface through the gauge; the farthest-point property of
    /// that point is checked against sampled surface points above).
    #[test]
    fn support_value_is_d_dot_support_point(
        dx in -1.0f64..1.0, dy in -1.0f64..1.0, dz in -1.0f64..1.0,
        n in prop_oneof![Just(2.0), Just(3.0), Just(4.0), Just(5.0), Just(8.0), Just(10.0), 2.0f64..20.0],
    ) {
        let d = Vec3::new(dx, dy, dz);
        prop_assume!(d.norm() > 1e-3);
        let s = Superquadric::new(Vec3::new(1.0, 0.5, 0.8), n, n).unwrap();
        let h = s.support_value(&d);
        let hp = d.dot(&s.support_point(&d));
        prop_assert!((h - hp).abs() <= 1e-12 * d.norm(), "N{n}: {h} vs {hp}");
    }

    /// The root-only support bound is an upper bound of the support function for every
    /// blockiness, and within 5 % of it for the study's integer N (the separation test falls
    /// back to the exact value only for pairs closer than the slack).
    #[test]
    fn support_bound_is_above_and_near_the_support_value(
        dx in -1.0f64..1.0, dy in -1.0f64..1.0, dz in -1.0f64..1.0,
        n in prop_oneof![(2u32..=10).prop_map(f64::from), 2.0f64..50.0],
    ) {
        let d = Vec3::new(dx, dy, dz);
        prop_assume!(d.norm() > 1e-3);
        let s = Superquadric::new(Vec3::new(1.0, 0.5, 0.8), n, n).unwrap();
        let (h, hb) = (s.support_value(&d), s.support_value_bound(&d));
        prop_assert!(hb >= h, "N{n}: bound {hb} below {h}");
        if n.fract() == 0.0 && n <= 10.0 {
            prop_assert!(hb <= 1.05 * h, "N{n}: bound {hb} vs {h}");
        }
    }

    /// The mean-curvature radius from the projected Hessian's trace (the contact pass's path)
    /// equals the one from the two principal curvatures of the 2×2 eigenproblem, at surface
    /// points of elongated SQs of any blockiness, capped and uncapped.
    #[test]
    fn mean_curvature_radius_from_the_trace_matches_the_principal_curvatures(
        dx in -1.0f64..1.0, dy in -1.0f64..1.0, dz in -1.0f64..1.0,
        n1 in 2.0f64..12.0, n2 in 2.0f64..12.0, cap in prop_oneof![Just(1.0), Just(100.0)],
    ) {
        use dem_shapes::contact::{CurvatureMode, CurvatureRule};
        let d = Vec3::new(dx, dy, dz);
        prop_assume!(d.norm() > 1e-3);
        let s = Superquadric::new(Vec3::new(1.0, 0.5, 0.8), n1, n2).unwrap();
        let x = s.radial_point(&d);
        let rule = CurvatureRule { mode: CurvatureMode::Mean, limit_factor: cap };
        let (k1, k2) = s.principal_curvatures(&x);
        let e = s.eval(&x);
        let (r_eig, r_tr) = (rule.radius(k1, k2, 0.7), rule.radius_from_gauge(&e.grad, &e.hess, 0.7));
        prop_assert!((r_eig - r_tr).abs() <= 1e-9 * r_eig, "{r_eig} vs {r_tr}");
    }

    /// Power's sqrt / cbrt paths for exponents k/2, k/3, k/4 agree with powf.
    #[test]
    fn fractional_powers_match_powf(t in 0.0f64..1.0, num in 1i32..40, den in 2u32..5) {
        let e = num as f64 / den as f64;
        let p = dem_shapes::math::Power::new(e);
        prop_assert!((p.pow(t) - t.powf(e)).abs() <= 4e-16 * (1.0 + t.powf(e)) * num as f64);
    }
}

#[test]
fn ellipsoid_curvatures_are_analytic() {
    // At the tip (a, 0, 0) of an ellipsoid the principal curvatures are a/b² and a/c².
    let (a, b, c) = (1.0, 0.6, 0.3);
    let s = Superquadric::new(Vec3::new(a, b, c), 2.0, 2.0).unwrap();
    let (k1, k2) = s.principal_curvatures(&Vec3::new(a, 0.0, 0.0));
    assert!((k1 - a / (c * c)).abs() < 1e-9 * k1, "k1 {k1}");
    assert!((k2 - a / (b * b)).abs() < 1e-9 * k2, "k2 {k2}");
    // A sphere: 1/R everywhere, including the poles (the 0/0 limit of the nested form).
    let sp = Superquadric::cube(2.0, 2.0).unwrap();
    for p in [
        Vec3::new(0.0, 0.0, 2.0),
        Vec3::new(2.0, 0.0, 0.0),
        Vec3::new(1.0, 1.0, 2f64.sqrt()),
    ] {
        let (k1, k2) = sp.principal_curvatures(&p);
        assert!(
            (k1 - 0.5).abs() < 1e-9 && (k2 - 0.5).abs() < 1e-9,
            "{p:?}: {k1} {k2}"
        );
    }
}

#[test]
fn bounding_radius_is_the_farthest_surface_point() {
    for &(h, n1, n2) in &[
        (Vec3::repeat(1.0), 4.0, 4.0),
        (Vec3::repeat(1.0), 10.0, 10.0),
        (Vec3::new(1.0, 0.5, 0.3), 3.0, 6.0),
        (Vec3::repeat(1.0), 3.0, 8.0),
    ] {
        let s = Superquadric::new(h, n1, n2).unwrap();
        let mut far: f64 = 0.0;
        for i in 0..=200 {
            for j in 0..=200 {
                let th = std::f64::consts::FRAC_PI_2 * i as f64 / 200.0;
                let ph = std::f64::consts::FRAC_PI_2 * j as f64 / 200.0;
                let u = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
                far = far.max(s.radial_point(&u).norm());
            }
        }
        let r = s.bounding_radius();
        assert!(
            r >= far * (1.0 - 1e-12),
            "bounding radius {r} below sampled {far}"
        );
        assert!(
            r <= far * (1.0 + 1e-4),
            "bounding radius {r} far above sampled {far}"
        );
    }
}

#[test]
fn bad_parameters_are_refused_with_their_names() {
    let e = Superquadric::new(Vec3::new(1.0, -1.0, 1.0), 4.0, 4.0).unwrap_err();
    assert!(e.to_string().contains("half_lengths[1]"));
    let e = Superquadric::new(Vec3::repeat(1.0), 1.5, 4.0).unwrap_err();
    assert!(e.to_string().contains("n1") && e.to_string().contains("[2, 50]"));
    let e = Superquadric::new(Vec3::repeat(1.0), 4.0, f64::NAN).unwrap_err();
    assert!(e.to_string().contains("n2"));
}

/// The single-root fast path of n1 = n2 (all the study's cubes) against finite differences and
/// against the nested two-level evaluation (n2 nudged by 1e-9, which takes the general path).
#[test]
fn equal_exponent_fast_path_matches_the_general_form() {
    for n in [2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 16.0, 20.0] {
        let fast = Superquadric::new(Vec3::new(1.0, 0.8, 0.6), n, n).unwrap();
        let general = Superquadric::new(Vec3::new(1.0, 0.8, 0.6), n, n + 1e-9).unwrap();
        for k in 0..40 {
            let t = 0.31 * k as f64 + 0.1;
            let p = Vec3::new(
                0.9 * t.cos() * (1.7 * t).sin(),
                0.7 * t.sin() * (1.7 * t).sin(),
                0.5 * (1.7 * t).cos(),
            );
            let (a, b) = (fast.eval(&p), general.eval(&p));
            assert!((a.value - b.value).abs() < 1e-8, "n{n} value");
            assert!(
                (a.grad - b.grad).norm() < 1e-7 * (1.0 + a.grad.norm()),
                "n{n} grad"
            );
            assert!(
                (a.hess - b.hess).norm() < 1e-6 * (1.0 + a.hess.norm()),
                "n{n} hess {} vs {}",
                a.hess,
                b.hess
            );
            let h = 1e-6;
            for i in 0..3 {
                let mut dp = Vec3::zeros();
                dp[i] = h;
                let fd = (fast.value(&(p + dp)) - fast.value(&(p - dp))) / (2.0 * h);
                assert!(
                    (fd - a.grad[i]).abs() < 1e-6 * (1.0 + a.grad[i].abs()),
                    "n{n} fd grad"
                );
            }
        }
    }
}
