//! The math fast paths against the standard library: `ipow` bit-identical to `f64::powi`,
//! `cbrt` within one ulp of `f64::cbrt`, across the whole range of magnitudes and signs.

use dem_shapes::math::{cbrt, ipow, Power};
use proptest::prelude::*;

fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

proptest! {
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
