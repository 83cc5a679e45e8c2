//! Rescue for the midway solve when the Newton iteration on the 4 × 4 system stalls (it can
//! settle in a local minimum of its merit ½|R|² that is no solution, typically λ → 0 for a thin
//! body deep inside a large one).
//!
//! The midway point minimises max(F_A, F_B); its Lagrange dual is a one-dimensional problem in
//! λ = μ²: for fixed λ > 0, X(λ) minimises the smooth convex Φ_λ = F_A + λ F_B (a damped Newton
//! descent on Φ_λ, globally convergent), and h(λ) = F_A(X(λ)) − F_B(X(λ)) increases with λ
//! (a larger weight on B pulls X into B). The root of h in log λ is bracketed and found by
//! bisection with secant steps. The result starts the ordinary Newton polish.

use super::convex::ConvexGauge;
use crate::math::Vec3;

/// Minimise F_A + λ F_B from `x`: damped Newton (Levenberg) with backtracking on the value.
fn inner_min<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    mut x: Vec3,
    lam: f64,
    l: f64,
) -> Vec3 {
    let phi = |x: &Vec3| a.value(x) + lam * b.value(x);
    let mut v = phi(&x);
    let mut nu = 1e-9;
    for _ in 0..100 {
        let (_, ga, ha) = a.eval(&x);
        let (_, gb, hb) = b.eval(&x);
        let g = (ga + gb * lam) * l;
        if g.norm() <= 1e-14 * (1.0 + lam) {
            break;
        }
        let h = (ha + hb * lam) * (l * l);
        let scale = h.diagonal().amax().max(g.norm()).max(1e-300);
        let mut improved = false;
        for _ in 0..30 {
            let m = h + crate::math::Mat3::identity() * (nu * scale);
            let Some(step) = m.cholesky().map(|c| c.solve(&(-g))) else {
                nu *= 10.0;
                continue;
            };
            let sn = step.norm();
            let step = if sn > 0.5 { step * (0.5 / sn) } else { step };
            let xn = x + step * l;
            let vn = phi(&xn);
            if vn < v {
                x = xn;
                v = vn;
                nu = (nu * 0.1).max(1e-12);
                improved = true;
                break;
            }
            nu *= 10.0;
        }
        if !improved {
            break;
        }
    }
    x
}

/// A start (X, λ) near the midway point by the dual bisection; None if it cannot bracket.
pub(crate) fn dual_start<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    x0: Vec3,
) -> Option<(Vec3, f64)> {
    let l = a.length_scale().min(b.length_scale());
    let mut x = inner_min(a, b, x0, 1.0, l);
    let h = |x: &Vec3| a.value(x) - b.value(x);
    let mut hx = h(&x);
    // Bracket the root of h in s = ln λ.
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    let (mut x_lo, mut x_hi) = (x, x);
    let (mut h_lo, mut h_hi) = (hx, hx);
    let step = if hx < 0.0 { 1.0 } else { -1.0 };
    let mut s = 0.0;
    for k in 0..40 {
        s += step * (1.0 + k as f64);
        x = inner_min(a, b, x, s.exp(), l);
        hx = h(&x);
        if step > 0.0 {
            (hi, x_hi, h_hi) = (s, x, hx);
            if hx >= 0.0 {
                break;
            }
            (lo, x_lo, h_lo) = (s, x, hx);
        } else {
            (lo, x_lo, h_lo) = (s, x, hx);
            if hx <= 0.0 {
                break;
            }
            (hi, x_hi, h_hi) = (s, x, hx);
        }
        if s.abs() > 60.0 {
            return None;
        }
    }
    if !(h_lo <= 0.0 && h_hi >= 0.0) {
        return None;
    }
    for k in 0..80 {
        if hi - lo < 1e-13 || (h_hi - h_lo).abs() < 1e-15 {
            break;
        }
        let mut s = lo - h_lo * (hi - lo) / (h_hi - h_lo);
        if !(s > lo && s < hi) || k % 3 == 2 {
            s = 0.5 * (lo + hi);
        }
        let xs = inner_min(
            a,
            b,
            if h_lo.abs() < h_hi.abs() { x_lo } else { x_hi },
            s.exp(),
            l,
        );
        let hs = h(&xs);
        if hs.abs() < 1e-15 {
            return Some((xs, s.exp()));
        }
        if hs < 0.0 {
            (lo, x_lo, h_lo) = (s, xs, hs);
        } else {
            (hi, x_hi, h_hi) = (s, xs, hs);
        }
    }
    let (s, x) = if h_lo.abs() < h_hi.abs() {
        (lo, x_lo)
    } else {
        (hi, x_hi)
    };
    Some((x, s.exp()))
}
