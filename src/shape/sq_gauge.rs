//! The superquadric's scaled shape function ("gauge").
//!
//! Instead of f = (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 − 1, whose powers overflow for large
//! exponents, the engine works with the gauge g = f_+^(1/n1) − 1 where f_+ = f + 1, i.e.
//! g(p) = ‖(‖(u, v)‖_n2, w)‖_n1 − 1 with u = |x|/a, v = |y/b|, w = |z|/c. Both vanish on the same
//! surface and share the sign. g is convex and positively homogeneous of degree 1 (plus the −1),
//! and is evaluated here as nested p-norms with the largest argument factored out, so every power
//! is taken of a ratio in [0, 1]: nothing over- or underflows for any exponent.

use crate::math::{cbrt, ipow, Mat3, Power, Vec3};

/// Value, gradient and Hessian of the gauge in the body frame.
#[derive(Clone, Copy, Debug)]
pub struct GaugeEval {
    /// g(p) = ‖p‖_SQ − 1 (negative inside).
    pub value: f64,
    pub grad: Vec3,
    pub hess: Mat3,
}

impl GaugeEval {
    /// At the centre the gauge is not differentiable: a safe value, zero derivatives.
    const AT_CENTRE: GaugeEval = GaugeEval {
        value: -1.0,
        grad: Vec3::new(0.0, 0.0, 0.0),
        hess: Mat3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };
}

/// Exponent data of one nesting level of the gauge.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub(crate) struct Level {
    pub n: f64,
    /// t ↦ t^n
    pub p_n: Power,
    /// t ↦ t^(n−2)
    pub p_n2: Power,
    /// s ↦ s^(1/n), s ∈ [1, 2]
    pub inv_n: f64,
}

impl Level {
    pub fn new(n: f64) -> Self {
        Level {
            n,
            p_n: Power::new(n),
            p_n2: Power::new(n - 2.0),
            inv_n: 1.0 / n,
        }
    }
    /// s^(1/n), with root fast paths for the common integer exponents.
    #[inline]
    pub(crate) fn root(&self, s: f64) -> f64 {
        match self.p_n.int() {
            Some(2) => s.sqrt(),
            Some(3) => cbrt(s),
            Some(4) => s.sqrt().sqrt(),
            Some(6) => cbrt(s).sqrt(),
            Some(8) => s.sqrt().sqrt().sqrt(),
            Some(16) => s.sqrt().sqrt().sqrt().sqrt(),
            _ => s.powf(self.inv_n),
        }
    }
}

/// h = ‖(t1, t2)‖_n with d_i = ∂h/∂t_i = (t_i/h)^(n−1) and e_i = (t_i/h)^(n−2).
#[derive(Clone, Copy, Debug, Default)]
struct Norm2 {
    h: f64,
    d1: f64,
    d2: f64,
    e1: f64,
    e2: f64,
}

#[inline]
fn norm2(t1: f64, t2: f64, lv: &Level) -> Norm2 {
    let m = t1.max(t2);
    if m <= 0.0 {
        return Norm2::default();
    }
    let (r1, r2) = (t1 / m, t2 / m);
    let s = lv.p_n.pow(r1) + lv.p_n.pow(r2);
    let root = lv.root(s);
    let h = m * root;
    let (q1, q2) = (r1 / root, r2 / root);
    let (e1, e2) = (lv.p_n2.pow(q1), lv.p_n2.pow(q2));
    Norm2 {
        h,
        d1: e1 * q1,
        d2: e2 * q2,
        e1,
        e2,
    }
}

/// The single-level norm ‖(t1, t2, t3)‖_n of the n1 = n2 case (every cube of the study): one
/// root instead of two. Returns h, d_i = (t_i/h)^(n−1), e_i = (t_i/h)^(n−2). The study's even
/// N run a copy specialised to their exponent ([`norm3_int`]): the same arithmetic, with the
/// powers and the root inlined instead of chosen per call (the gauge is the contact solve's
/// innermost loop).
#[inline]
fn norm3(t: &Vec3, lv: &Level) -> (f64, Vec3, Vec3) {
    match lv.p_n.int() {
        Some(4) => norm3_int::<4>(t),
        Some(6) => norm3_int::<6>(t),
        Some(8) => norm3_int::<8>(t),
        _ => norm3_with(t, |x| lv.p_n2.pow(x), |x| lv.root(x)),
    }
}

/// [`norm3`] for the integer exponent N ∈ {4, 6, 8}: bit for bit the general form (`ipow`
/// and `Level::root` do the same operations in the same order for these N).
#[inline(always)]
fn norm3_int<const N: i32>(t: &Vec3) -> (f64, Vec3, Vec3) {
    norm3_with(
        t,
        |x| ipow(x, N - 2),
        |x| match N {
            4 => x.sqrt().sqrt(),
            6 => cbrt(x).sqrt(),
            _ => x.sqrt().sqrt().sqrt(),
        },
    )
}

/// The single-level norm with t ↦ t^(n−2) and s ↦ s^(1/n) given.
#[inline(always)]
fn norm3_with(
    t: &Vec3,
    pow_n2: impl Fn(f64) -> f64,
    root_n: impl Fn(f64) -> f64,
) -> (f64, Vec3, Vec3) {
    let m = t.x.max(t.y).max(t.z);
    if m <= 0.0 {
        return (0.0, Vec3::zeros(), Vec3::zeros());
    }
    // Two divides (the reciprocals of m and of the root) where a vector over a scalar takes
    // three each.
    let r = t * (1.0 / m);
    let e0 = Vec3::new(pow_n2(r.x), pow_n2(r.y), pow_n2(r.z));
    let s = e0.x * r.x * r.x + e0.y * r.y * r.y + e0.z * r.z * r.z;
    let root = root_n(s);
    let inv_root = 1.0 / root;
    let q = r * inv_root;
    let e = e0 * pow_n2(inv_root);
    let d = e.component_mul(&q);
    (m * root, d, e)
}

#[inline]
fn scaled_abs(p: &Vec3, inv_half: &Vec3) -> Vec3 {
    Vec3::new(
        p.x.abs() * inv_half.x,
        p.y.abs() * inv_half.y,
        p.z.abs() * inv_half.z,
    )
}

/// The ellipsoid (n1 = n2 = 2): the gauge is the Euclidean norm of u = (x/a, y/b, z/c), in
/// closed form.
#[inline]
fn is_ellipsoid(l1: &Level, l2: &Level) -> bool {
    l1.n == 2.0 && l2.n == 2.0
}

/// Value only (cheap path for line searches).
#[inline]
pub(crate) fn gauge_value(p: &Vec3, inv_half: &Vec3, l1: &Level, l2: &Level) -> f64 {
    if is_ellipsoid(l1, l2) {
        return p.component_mul(inv_half).norm() - 1.0;
    }
    if l1.n == l2.n {
        return norm3(&scaled_abs(p, inv_half), l1).0 - 1.0;
    }
    let u = p.x.abs() * inv_half.x;
    let v = p.y.abs() * inv_half.y;
    let w = p.z.abs() * inv_half.z;
    let q = norm2(u, v, l2).h;
    norm2(q, w, l1).h - 1.0
}

/// Value and gradient.
#[inline]
pub(crate) fn gauge_grad(p: &Vec3, inv_half: &Vec3, l1: &Level, l2: &Level) -> (f64, Vec3) {
    if is_ellipsoid(l1, l2) {
        let u = p.component_mul(inv_half);
        let h = u.norm();
        if h <= 0.0 {
            return (-1.0, Vec3::zeros());
        }
        return (h - 1.0, (u / h).component_mul(inv_half));
    }
    if l1.n == l2.n {
        let (h, d, _) = norm3(&scaled_abs(p, inv_half), l1);
        let grad = Vec3::new(
            p.x.signum() * d.x * inv_half.x,
            p.y.signum() * d.y * inv_half.y,
            p.z.signum() * d.z * inv_half.z,
        );
        return (h - 1.0, grad);
    }
    let u = p.x.abs() * inv_half.x;
    let v = p.y.abs() * inv_half.y;
    let w = p.z.abs() * inv_half.z;
    let nq = norm2(u, v, l2);
    let ng = norm2(nq.h, w, l1);
    let gu = ng.d1 * nq.d1;
    let gv = ng.d1 * nq.d2;
    let gw = ng.d2;
    let grad = Vec3::new(
        p.x.signum() * gu * inv_half.x,
        p.y.signum() * gv * inv_half.y,
        p.z.signum() * gw * inv_half.z,
    );
    (ng.h - 1.0, grad)
}

/// Value, gradient and Hessian of the n1 = n2 gauge from the single-level norm (one root, where
/// the nested form takes two): h = ‖t‖_n, ∂h/∂t_i = d_i, ∂²h/∂t_i∂t_j = (n − 1)(δ_ij e_i − d_i d_j)/h.
/// Equal to [`gauge_full`] to round-off; used where the point is already near the solution (the
/// tracked contact method), not by the full solve (see [`gauge_full`]).
pub(crate) fn gauge_full_single(p: &Vec3, inv_half: &Vec3, l: &Level) -> GaugeEval {
    let (h, d, e) = norm3(&scaled_abs(p, inv_half), l);
    if h <= 0.0 {
        return GaugeEval::AT_CENTRE;
    }
    let s = Vec3::new(
        p.x.signum() * inv_half.x,
        p.y.signum() * inv_half.y,
        p.z.signum() * inv_half.z,
    );
    let c = (l.n - 1.0) / h;
    let sd = s.component_mul(&d);
    let mut hess = sd * sd.transpose() * (-c);
    for k in 0..3 {
        hess[(k, k)] += c * e[k] * s[k] * s[k];
    }
    GaugeEval {
        value: h - 1.0,
        grad: sd,
        hess,
    }
}

/// Value, gradient and Hessian together (one pass). This keeps the nested two-level form even
/// for n1 = n2: a single-level Hessian (equal to round-off) left some flat-face-on-flat-face N8
/// solves of the hard-case corpus unconverged, the nested one converges them all.
pub(crate) fn gauge_full(p: &Vec3, inv_half: &Vec3, l1: &Level, l2: &Level) -> GaugeEval {
    if is_ellipsoid(l1, l2) {
        // ∇h = D n and ∇²h = D (I − n nᵀ) D / h, with n = u / h and D = diag(1/a, 1/b, 1/c).
        let u = p.component_mul(inv_half);
        let h = u.norm();
        if h <= 0.0 {
            return GaugeEval::AT_CENTRE;
        }
        let n = u / h;
        let d = Mat3::from_diagonal(inv_half);
        return GaugeEval {
            value: h - 1.0,
            grad: n.component_mul(inv_half),
            hess: d * (Mat3::identity() - n * n.transpose()) * d / h,
        };
    }
    let mut u = p.x.abs() * inv_half.x;
    let mut v = p.y.abs() * inv_half.y;
    let w = p.z.abs() * inv_half.z;
    let scale = u.max(v).max(w);
    if scale <= 0.0 {
        // The centre: the gauge is not differentiable there; return a safe value.
        return GaugeEval::AT_CENTRE;
    }
    // On the z axis the xy-level Hessian is a 0/0 limit; evaluate it along a diagonal instead
    // (exact for n2 = 2, and a measure-zero set otherwise).
    let tiny = 1e-13 * scale;
    if u.max(v) < tiny {
        u = tiny;
        v = tiny;
    }
    let nq = norm2(u, v, l2);
    let ng = norm2(nq.h, w, l1);
    let (q, g) = (nq.h, ng.h);
    let (qu, qv) = (nq.d1, nq.d2);
    let (gq, gw) = (ng.d1, ng.d2);
    let c1 = (l1.n - 1.0) / g;
    let c2 = (l2.n - 1.0) / q;
    let g_qq = c1 * (ng.e1 - gq * gq);
    let g_ww = c1 * (ng.e2 - gw * gw);
    let g_qw = -c1 * gq * gw;
    let q_uu = c2 * (nq.e1 - qu * qu);
    let q_vv = c2 * (nq.e2 - qv * qv);
    let q_uv = -c2 * qu * qv;
    let h_uu = g_qq * qu * qu + gq * q_uu;
    let h_vv = g_qq * qv * qv + gq * q_vv;
    let h_uv = g_qq * qu * qv + gq * q_uv;
    let h_uw = g_qw * qu;
    let h_vw = g_qw * qv;
    let h_ww = g_ww;
    let s = Vec3::new(
        p.x.signum() * inv_half.x,
        p.y.signum() * inv_half.y,
        p.z.signum() * inv_half.z,
    );
    let grad = Vec3::new(s.x * gq * qu, s.y * gq * qv, s.z * gw);
    let hess = Mat3::new(
        s.x * s.x * h_uu,
        s.x * s.y * h_uv,
        s.x * s.z * h_uw,
        s.y * s.x * h_uv,
        s.y * s.y * h_vv,
        s.y * s.z * h_vw,
        s.z * s.x * h_uw,
        s.z * s.y * h_vw,
        s.z * s.z * h_ww,
    );
    GaugeEval {
        value: g - 1.0,
        grad,
        hess,
    }
}
