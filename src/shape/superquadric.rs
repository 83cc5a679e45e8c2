//! The superquadric shape: half-lengths and exponent, its gauge function, support map,
//! curvatures and exact mass properties.

use super::sq_gauge::{gauge_full, gauge_full_single, gauge_grad, gauge_value, GaugeEval, Level};
use super::sq_mass::{sq_inertia, sq_volume};
use crate::error::{check_positive, check_range, DemResult};
use crate::math::{cbrt, tangent_basis, Power, Vec3};

/// Largest blockiness accepted. The scaled evaluation is exact far beyond this; the limit keeps
/// the Newton solve's conditioning within what the tests cover.
pub const MAX_BLOCKINESS: f64 = 50.0;

/// Superquadric SQ(a, b, c, n1, n2):
/// f = (|x/a|^n2 + |y/b|^n2)^(n1/n2) + |z/c|^n1 − 1, evaluated through its gauge (see sq_gauge).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct Superquadric {
    pub half: Vec3,
    pub n1: f64,
    pub n2: f64,
    pub(crate) inv_half: Vec3,
    pub(crate) l1: Level,
    pub(crate) l2: Level,
    /// The dual exponent n/(n−1) of the n1 = n2 support function, and its inverse.
    dual: Power,
    dual_inv: Power,
    /// 1/(n−1) = dual − 1: the support point's exponent.
    dual_m1: Power,
    volume: f64,
    inertia: Vec3,
    bounding_radius: f64,
}

impl Superquadric {
    pub fn new(half: Vec3, n1: f64, n2: f64) -> DemResult<Self> {
        check_positive("half_lengths[0]", half.x)?;
        check_positive("half_lengths[1]", half.y)?;
        check_positive("half_lengths[2]", half.z)?;
        check_range("blockiness[0] (n1)", n1, 2.0, MAX_BLOCKINESS)?;
        check_range("blockiness[1] (n2)", n2, 2.0, MAX_BLOCKINESS)?;
        let mut sq = Superquadric {
            half,
            n1,
            n2,
            inv_half: Vec3::new(1.0 / half.x, 1.0 / half.y, 1.0 / half.z),
            l1: Level::new(n1),
            l2: Level::new(n2),
            dual: Power::new(n1 / (n1 - 1.0)),
            dual_inv: Power::new((n1 - 1.0) / n1),
            dual_m1: Power::new(1.0 / (n1 - 1.0)),
            volume: sq_volume(&half, n1, n2),
            inertia: sq_inertia(&half, n1, n2),
            bounding_radius: 0.0,
        };
        sq.bounding_radius = sq.compute_bounding_radius();
        Ok(sq)
    }

    /// A cube-like SQ of half-edge `r` and blockiness `n` (the study's SQ(Nn)).
    pub fn cube(r: f64, n: f64) -> DemResult<Self> {
        Self::new(Vec3::repeat(r), n, n)
    }

    pub fn label(&self) -> String {
        if self.n1 == self.n2 && self.half.x == self.half.y && self.half.y == self.half.z {
            if self.n1.fract() == 0.0 {
                format!("SQ(N{})", self.n1 as i64)
            } else {
                format!("SQ(N{})", self.n1)
            }
        } else {
            format!(
                "SQ({:.3e},{:.3e},{:.3e},{},{})",
                self.half.x, self.half.y, self.half.z, self.n1, self.n2
            )
        }
    }

    pub fn volume(&self) -> f64 {
        self.volume
    }
    pub fn principal_inertia(&self) -> Vec3 {
        self.inertia
    }
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }

    /// Gauge g = ‖p‖_SQ − 1 at a body-frame point.
    #[inline]
    pub fn value(&self, p: &Vec3) -> f64 {
        gauge_value(p, &self.inv_half, &self.l1, &self.l2)
    }
    #[inline]
    pub fn value_grad(&self, p: &Vec3) -> (f64, Vec3) {
        gauge_grad(p, &self.inv_half, &self.l1, &self.l2)
    }
    #[inline]
    pub fn eval(&self, p: &Vec3) -> GaugeEval {
        gauge_full(p, &self.inv_half, &self.l1, &self.l2)
    }
    /// [`Self::eval`] for a point near a converged contact (single-level Hessian for n1 = n2;
    /// see `sq_gauge::gauge_full_single`).
    #[inline]
    pub fn eval_near(&self, p: &Vec3) -> GaugeEval {
        if self.n1 == self.n2 && self.n1 != 2.0 {
            gauge_full_single(p, &self.inv_half, &self.l1)
        } else {
            self.eval(p)
        }
    }

    /// The classic shape function f (overflow-free: f = (g + 1)^n1 − 1).
    pub fn shape_function(&self, p: &Vec3) -> f64 {
        (self.value(p) + 1.0).powf(self.n1) - 1.0
    }

    /// Outward unit normal at a body-frame point (any point but the centre).
    pub fn normal(&self, p: &Vec3) -> Vec3 {
        let (_, g) = self.value_grad(p);
        g.normalize()
    }

    /// Principal curvatures (κ1 ≥ κ2 ≥ 0) of the surface at a body-frame surface point.
    pub fn principal_curvatures(&self, p: &Vec3) -> (f64, f64) {
        let e = self.eval(p);
        principal_curvatures_from(&e.grad, &e.hess)
    }

    /// The surface point along the body-frame direction `dir` from the centre.
    pub fn radial_point(&self, dir: &Vec3) -> Vec3 {
        let g1 = self.value(dir) + 1.0;
        dir / g1
    }

    /// t = (a |d_x|, b |d_y|, c |d_z|), whose dual norm is the support function h(d).
    #[inline(always)]
    fn dual_argument(&self, d: &Vec3) -> Vec3 {
        self.half.component_mul(&d.abs())
    }

    /// Support function h(d) = max over the surface of d · x (body frame): the dual norm of
    /// (a d_x, b d_y, c d_z). For n1 = n2 one p-norm with p = n/(n−1) (sqrt / cbrt fast paths
    /// for N = 2, 3, 4, 5 …), else through the support point.
    pub fn support_value(&self, d: &Vec3) -> f64 {
        if self.n1 != self.n2 {
            return d.dot(&self.support_point(d));
        }
        let t = self.dual_argument(d);
        let m = t.x.max(t.y).max(t.z);
        if m <= 0.0 {
            return 0.0;
        }
        let s = self.dual.pow(t.x / m) + self.dual.pow(t.y / m) + self.dual.pow(t.z / m);
        m * self.dual_inv.pow(s)
    }

    /// Whether [`Self::support_value_bound`] is the support value itself: exactly for n1 ≠ n2,
    /// up to its 1e-12 relative rounding margin for n = 2 (nothing is gained by the exact pass).
    #[inline]
    pub fn support_bound_is_exact(&self) -> bool {
        self.n1 != self.n2 || self.n1 == 2.0
    }

    /// An upper bound of the support function h(d), with square and cube roots only (no
    /// fractional powers). For n1 = n2 = n, h is the dual norm ‖t‖_p of t = (a|d_x|, b|d_y|,
    /// c|d_z|) with p = n/(n−1) ∈ (1, 2], and Lyapunov's interpolation between the 1- and
    /// 2-norms gives ‖t‖_p ≤ ‖t‖_1 ρ^θ with ρ = ‖t‖_2/‖t‖_1 ≤ 1 and θ = 2/n; then ρ^θ ≤ ρ^(1/m)
    /// for the first m ≥ n/2 of 1, 3/2, 2, 3, 4, 6, 8, 12, 16 … (roots by sqrt and cbrt). Equal
    /// to h for n = 2 and, for n = 3, 4, 6, 8, along directions with equal |t_i|; within 5 % for
    /// the integer n up to 10 (tests/sq_geometry.rs). For n1 ≠ n2: h itself.
    #[inline]
    pub fn support_value_bound(&self, d: &Vec3) -> f64 {
        if self.n1 != self.n2 {
            return self.support_value(d);
        }
        let t = self.dual_argument(d);
        let l1 = t.x + t.y + t.z;
        if l1 == 0.0 {
            return 0.0;
        }
        let rho = t.norm() / l1;
        let half_n = 0.5 * self.n1;
        let f = if half_n <= 1.0 {
            rho
        } else if half_n <= 1.5 {
            let c = cbrt(rho);
            c * c
        } else if half_n <= 2.0 {
            rho.sqrt()
        } else if half_n <= 3.0 {
            cbrt(rho)
        } else if half_n <= 4.0 {
            rho.sqrt().sqrt()
        } else if half_n <= 6.0 {
            cbrt(rho).sqrt()
        } else if half_n <= 8.0 {
            rho.sqrt().sqrt().sqrt()
        } else if half_n <= 12.0 {
            cbrt(rho).sqrt().sqrt()
        } else {
            let (mut f, mut m) = (rho.sqrt().sqrt().sqrt().sqrt(), 16.0);
            while m < half_n {
                f = f.sqrt();
                m *= 2.0;
            }
            f
        };
        // The margin covers the rounding of both evaluations where the bound is tight.
        l1 * f * (1.0 + 1e-12)
    }

    /// Support point: the surface point farthest along body-frame direction `d` (closed form
    /// from the dual norm; exponents p = n/(n−1)).
    pub fn support_point(&self, d: &Vec3) -> Vec3 {
        if self.n1 == self.n2 {
            // One p-norm: x_i = sign(d_i) half_i (t_i / h)^(1/(n−1)), t_i = half_i |d_i|, with
            // h = ‖t‖_p, p = n/(n−1). With r_i = t_i / max t and c_i = r_i^(1/(n−1)),
            // h = max t · s^(1/p) for s = Σ r_i c_i (= Σ r_i^p), and (t_i / h)^(1/(n−1)) =
            // c_i s^(−1/n): one fractional power per component and one n-th root, where going
            // through h took two powers per component (three cube roots more for N = 4).
            let t = self.dual_argument(d);
            let m = t.x.max(t.y).max(t.z);
            // (`max` passes a NaN component over: every component is checked.)
            if m.is_nan() || m <= 0.0 || !t.iter().all(|v| v.is_finite()) {
                return Vec3::zeros();
            }
            let r = t * (1.0 / m);
            let c = Vec3::new(
                self.dual_m1.pow(r.x),
                self.dual_m1.pow(r.y),
                self.dual_m1.pow(r.z),
            );
            let k = 1.0 / self.l1.root(r.dot(&c));
            let s = Vec3::new(
                d.x.signum() * self.half.x * c.x * k,
                d.y.signum() * self.half.y * c.y * k,
                d.z.signum() * self.half.z * c.z * k,
            );
            return self.radial_point(&s);
        }
        let (p1, p2) = (self.n1 / (self.n1 - 1.0), self.n2 / (self.n2 - 1.0));
        let al = self.half.x * d.x.abs();
        let be = self.half.y * d.y.abs();
        let ga = self.half.z * d.z.abs();
        let pnorm = |t1: f64, t2: f64, p: f64| -> f64 {
            let m = t1.max(t2);
            if m <= 0.0 {
                return 0.0;
            }
            m * ((t1 / m).powf(p) + (t2 / m).powf(p)).powf(1.0 / p)
        };
        let ratio = |t: f64, h: f64, e: f64| -> f64 {
            if h <= 0.0 || t <= 0.0 {
                0.0
            } else {
                (t / h).powf(e)
            }
        };
        let q = pnorm(al, be, p2);
        let h = pnorm(q, ga, p1);
        let wq = ratio(q, h, p1 - 1.0);
        let u = wq * ratio(al, q, p2 - 1.0);
        let v = wq * ratio(be, q, p2 - 1.0);
        let w = ratio(ga, h, p1 - 1.0);
        let s = Vec3::new(
            d.x.signum() * u * self.half.x,
            d.y.signum() * v * self.half.y,
            d.z.signum() * w * self.half.z,
        );
        // Project exactly onto the surface (removes round-off of the nested powers).
        if s.norm() > 0.0 {
            self.radial_point(&s)
        } else {
            s
        }
    }

    /// max |p| over the surface = 1 / min over unit directions of ‖û‖_SQ. Closed form for the
    /// symmetric cube-like case, else a bounded 2-D minimisation over the first octant
    /// (the shape is symmetric in each coordinate plane), refined by golden-section search.
    fn compute_bounding_radius(&self) -> f64 {
        let h = self.half;
        let box_radius = h.norm();
        if h.x == h.y && h.y == h.z && self.n1 == self.n2 {
            // The farthest point lies on the diagonal (‖·‖_2 ≤ 3^(1/2−1/n)‖·‖_n, equality there).
            let t = 3f64.powf(-1.0 / self.n1);
            let r = t * h.x * 3f64.sqrt();
            return r.max(h.x).min(box_radius);
        }
        let radius_at = |th: f64, ph: f64| -> f64 {
            let d = Vec3::new(th.sin() * ph.cos(), th.sin() * ph.sin(), th.cos());
            1.0 / (self.value(&d) + 1.0)
        };
        let half_pi = std::f64::consts::FRAC_PI_2;
        let m = 64;
        let (mut best, mut bt, mut bp) = (0.0, 0.0, 0.0);
        for i in 0..=m {
            for j in 0..=m {
                let (th, ph) = (half_pi * i as f64 / m as f64, half_pi * j as f64 / m as f64);
                let r = radius_at(th, ph);
                if r > best {
                    best = r;
                    bt = th;
                    bp = ph;
                }
            }
        }
        // Coordinate-wise golden-section refinement inside the best grid cell.
        let step = half_pi / m as f64;
        for _ in 0..6 {
            bt = golden_max(
                |t| radius_at(t, bp),
                (bt - step).max(0.0),
                (bt + step).min(half_pi),
            );
            bp = golden_max(
                |p| radius_at(bt, p),
                (bp - step).max(0.0),
                (bp + step).min(half_pi),
            );
        }
        best = best.max(radius_at(bt, bp));
        // Guard against the grid having missed a sharper maximum: never exceed the box.
        (best * (1.0 + 1e-9)).min(box_radius)
    }
}

fn golden_max(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    let mut c = b - gr * (b - a);
    let mut d = a + gr * (b - a);
    for _ in 0..60 {
        if f(c) > f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - gr * (b - a);
        d = a + gr * (b - a);
    }
    0.5 * (a + b)
}

/// Principal curvatures of a level set from the gradient and Hessian of its function.
pub fn principal_curvatures_from(grad: &Vec3, hess: &crate::math::Mat3) -> (f64, f64) {
    let gn = grad.norm();
    if gn <= 0.0 || !gn.is_finite() {
        return (0.0, 0.0);
    }
    let n = grad / gn;
    let (t1, t2) = tangent_basis(&n);
    let m11 = t1.dot(&(hess * t1)) / gn;
    let m22 = t2.dot(&(hess * t2)) / gn;
    let m12 = t1.dot(&(hess * t2)) / gn;
    let tr = 0.5 * (m11 + m22);
    let disc = (0.25 * (m11 - m22).powi(2) + m12 * m12).sqrt();
    ((tr + disc).max(0.0), (tr - disc).max(0.0))
}
