//! The distance along a line to a convex body's surface (a start of the midway solve).

use super::convex::ConvexGauge;
use crate::math::Vec3;

/// Distance t ≥ 0 along the unit direction `d` from an interior point `x0` (F(x0) ≤ 0) to the
/// surface F = 0. F restricted to the line is convex and F(x0) ≤ 0, so the root is unique; it is
/// found by Newton's method safeguarded by bisection on a bracket [0, |x0 − c| + R_bound].
/// Returns the distance and the iteration count.
pub fn line_surface_distance<B: ConvexGauge + ?Sized>(body: &B, x0: &Vec3, d: &Vec3) -> (f64, u32) {
    let (f0, g0) = body.value_grad(x0);
    line_surface_distance_from(body, x0, d, f0, &g0)
}

/// [`line_surface_distance`] with F(x0) and ∇F(x0) already known (the midway solve ends with
/// both bodies' values and gradients at its point).
pub fn line_surface_distance_from<B: ConvexGauge + ?Sized>(
    body: &B,
    x0: &Vec3,
    d: &Vec3,
    f0: f64,
    g0: &Vec3,
) -> (f64, u32) {
    if f0 >= 0.0 {
        return (0.0, 0);
    }
    let mut lo = 0.0;
    let mut hi = (x0 - body.centre()).norm() + body.bounding_radius();
    let scale = body.length_scale();
    let tol = 1e-14 * scale;
    let slope0 = g0.dot(d);
    let mut t = if slope0 > 0.0 {
        (-f0 / slope0).min(hi)
    } else {
        0.5 * hi
    };
    let mut it = 0;
    while it < 100 {
        it += 1;
        let (f, g) = body.value_grad(&(x0 + d * t));
        if f.abs() < 1e-15 {
            return (t, it);
        }
        if f < 0.0 {
            lo = t;
        } else {
            hi = t;
        }
        let slope = g.dot(d);
        let mut next = if slope > 0.0 { t - f / slope } else { f64::NAN };
        if !(next > lo && next < hi && next.is_finite()) {
            next = 0.5 * (lo + hi);
        }
        if (next - t).abs() < tol || hi - lo < tol {
            return (next, it);
        }
        t = next;
    }
    (t, it)
}

/// Two Newton steps from the interior point `x0` along the unit direction `d` towards the root of
/// F (the tracked contact method's overlap): F along the line is convex, so the first step lands
/// beyond the root and the second between it and the first. The error after the second step is
/// about κ s² for a second step of length s and curvature κ ~ 1 / L: it is accepted when
/// s ≤ 1e-5 L (an error ≲ 1e-10 L; a bed's overlaps of ~1e-3 L give s ~ 1e-6 L). Deeper
/// overlaps, a slope that is not positive or a step that leaves that bracket go on to
/// [`line_surface_distance_from`].
pub fn line_surface_newton2<B: ConvexGauge + ?Sized>(
    body: &B,
    x0: &Vec3,
    d: &Vec3,
    f0: f64,
    g0: &Vec3,
) -> f64 {
    if f0 >= 0.0 {
        return 0.0;
    }
    let s0 = g0.dot(d);
    if s0 > 0.0 {
        let t0 = -f0 / s0;
        let (f1, g1) = body.value_grad(&(x0 + d * t0));
        let s1 = g1.dot(d);
        if s1 > 0.0 {
            let t1 = t0 - f1 / s1;
            if t1 >= 0.0 && t1 <= t0 * (1.0 + 1e-9) && t0 - t1 <= 1e-5 * body.length_scale() {
                return t1;
            }
        }
    }
    line_surface_distance_from(body, x0, d, f0, g0).0
}
