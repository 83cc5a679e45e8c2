//! The math fast paths against the standard library: `ipow` bit-identical to `f64::powi`,
//! `cbrt` within one ulp of `f64::cbrt`, across the whole range of magnitudes and signs.

use dem_shapes::dynamics::rotation_quat;
use dem_shapes::math::{cbrt, ipow, solve4, Matrix4, Power, Quat, Vec3, Vector4};
use proptest::prelude::*;

fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

proptest! {
    /// `solve4` against nalgebra's LU solve (an independent implementation), on random systems
    /// and on ones whose 3×3 block is nearly flat (1e-9), as at a blocky face centre where the
    /// Newton matrix is a tiny Hessian bordered by O(1) gradients.
    #[test]
    fn solve4_agrees_with_an_lu_solve(
        m in proptest::collection::vec(-0.5f64..0.5, 16),
        b in proptest::collection::vec(-0.5f64..0.5, 4),
        flat in any::<bool>()
    ) {
        let mut m = Matrix4::from_row_slice(&m);
        if flat {
            for r in 0..3 {
                for c in 0..3 {
                    m[(r, c)] *= 1e-9;
                }
            }
        }
        let b = Vector4::from_row_slice(&b);
        let lu = m.lu();
        let y = lu.solve(&b);
        prop_assume!(y.is_some() && lu.determinant().abs() > 1e-30);
        let y = y.unwrap();
        let x = solve4(&m, &b).expect("a regular system");
        prop_assert!((m * x - b).amax() <= 1e-9 * (1.0 + y.amax()));
        prop_assert!((x - y).amax() <= 1e-6 * (1.0 + y.amax()), "{x} vs {y}");
    }

    /// The series quaternion of a small turn against nalgebra's sincos one, on both sides of
    /// the 0.01 rad switch and down to turns of 1e-12 rad.
    #[test]
    fn rotation_quat_is_the_exact_rotation(
        x in -1.0f64..1.0, y in -1.0f64..1.0, z in -1.0f64..1.0, e in -12i32..-1
    ) {
        let v = Vec3::new(x, y, z) * 10f64.powi(e);
        let (a, b) = (rotation_quat(&v), Quat::from_scaled_axis(v));
        prop_assert!((a.coords - b.coords).amax() <= 4e-16, "{:?} vs {:?}", a, b);
        prop_assert!((a.norm() - 1.0).abs() <= 4e-16);
    }

    #[test]
    fn ipow_is_powi(m in 0.0f64..2.0, e in -300i32..300, k in -3i32..12) {
        let t = m * 2f64.powi(e);
        prop_assert_eq!(ipow(t, k).to_bits(), t.powi(k).to_bits());
    }

    #[test]
    fn cbrt_within_one_ulp(m in 1.0f64..2.0, e in -1020i32..1020, neg in any::<bool>()) {
        let x = if neg { -m * 2f64.powi(e) } else { m * 2f64.powi(e) };
        let (a, b) = (cbrt(x), x.cbrt());
        prop_assert!(ulps(a, b) <= 1, "cbrt({x:e}) = {a:e}, std {b:e}");
    }
}

#[test]
fn solve4_refuses_a_singular_system() {
    let mut s = Matrix4::identity();
    s.set_row(3, &s.row(2).clone_owned());
    assert!(solve4(&s, &Vector4::repeat(1.0)).is_none());
}

#[test]
fn cbrt_special_values() {
    for x in [
        0.0,
        -0.0,
        f64::INFINITY,
        f64::NEG_INFINITY,
        5e-324,
        -1e-310,
        8.0,
        -27.0,
    ] {
        let (a, b) = (cbrt(x), x.cbrt());
        assert!(a == b || ulps(a, b) <= 1, "cbrt({x:e}) = {a:e}, std {b:e}");
        assert_eq!(a.is_sign_negative(), b.is_sign_negative());
    }
    assert!(cbrt(f64::NAN).is_nan());
    assert_eq!(cbrt(8.0), 2.0);
    assert_eq!(cbrt(-27.0), -3.0);
}

#[test]
fn fractional_powers_match_powf() {
    // t^(k/3) by the cube root path against powf, relative 4 ulp-ish.
    for k in [1, 2, 4, 5, 7] {
        let p = Power::new(k as f64 / 3.0);
        for i in 1..2000 {
            let t = i as f64 * 1.7e-3;
            let (a, b) = (p.pow(t), t.powf(k as f64 / 3.0));
            assert!(((a - b) / b).abs() < 2e-15, "t = {t}, k = {k}: {a} vs {b}");
        }
    }
}
