//! Convex gauge bodies with a support map, and the two contact constructions every wall kind
//! is built from: a body against a flat face (support point, closed form) and a body against a
//! wall *feature point* (an edge or vertex point, or a curved-wall point) found by minimising
//! the gauge over the feature.

use super::convex::{BallPose, ConvexGauge, SqPose};
use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use crate::math::Vec3;

/// A convex gauge body that also has a closed-form support map.
pub trait SupportGauge: ConvexGauge {
    /// World-frame surface point farthest along the (non-zero) direction `d`.
    fn support(&self, d: &Vec3) -> Vec3;
    /// The surface point on the ray from the centre through `x` (`x` ≠ centre). The gauge
    /// F + 1 is positively homogeneous about the centre, so this is exact.
    fn radial_point(&self, x: &Vec3) -> Vec3 {
        let c = self.centre();
        c + (x - c) / (self.value(x) + 1.0)
    }
    /// An upper bound of the body's reach max (x − c)·d along the unit direction `d` (its
    /// support value about the centre), cheaper than the support point.
    fn reach_bound(&self, _d: &Vec3) -> f64 {
        self.bounding_radius()
    }
}

impl SupportGauge for SqPose<'_> {
    #[inline]
    fn support(&self, d: &Vec3) -> Vec3 {
        self.pos + self.rot * self.shape.support_point(&self.rot.tr_mul(d))
    }
    #[inline]
    fn reach_bound(&self, d: &Vec3) -> f64 {
        self.shape.support_value_bound(&self.rot.tr_mul(d))
    }
}

impl SupportGauge for BallPose {
    #[inline]
    fn support(&self, d: &Vec3) -> Vec3 {
        self.centre + d.normalize() * self.radius
    }
    #[inline]
    fn reach_bound(&self, _d: &Vec3) -> f64 {
        self.radius
    }
    fn radial_point(&self, x: &Vec3) -> Vec3 {
        self.centre + (x - self.centre).normalize() * self.radius
    }
}

/// A body against the plane through `p0` with unit normal `n` pointing towards the body: the
/// deepest point is the support point in −n. Body B = the wall (normal from the body into it).
/// A body whose reach bound along −n does not get to the plane is apart without its support
/// point (most of a bed's wall candidates: the support point takes fractional powers).
pub fn support_plane_contact<B: SupportGauge + ?Sized>(
    b: &B,
    p0: &Vec3,
    n: &Vec3,
    rule: &CurvatureRule,
    r_eq: f64,
) -> Option<ContactGeometry> {
    if (p0 - b.centre()).dot(n) + b.reach_bound(&(-n)) <= 0.0 {
        return None;
    }
    let s = b.support(&(-n));
    let overlap = (p0 - s).dot(n);
    if overlap.is_nan() || overlap <= 0.0 {
        return None;
    }
    Some(ContactGeometry {
        point: s + n * (0.5 * overlap),
        normal: -n,
        overlap,
        radius_a: b.contact_radius(&s, rule, r_eq),
        radius_b: f64::INFINITY,
    })
}

/// A body against a wall point `x_w` that minimises the gauge F over a wall feature (an edge,
/// a vertex). With ν = ∇F(x_w)/|∇F| and s the surface point on the ray through x_w (where the
/// outward normal is ν, since ∇F is constant along rays), the overlap is the depth of x_w
/// below the tangent plane at s, δ = (s − x_w)·ν, and the contact point is s − ν δ/2. At a face
/// boundary x_w is the face's own minimiser and this equals the face (support point) contact,
/// so the geometry is continuous across face, edge and vertex regions.
pub fn feature_point_contact<B: SupportGauge + ?Sized>(
    b: &B,
    x_w: &Vec3,
    rule: &CurvatureRule,
    r_eq: f64,
    radius_b: f64,
) -> Option<ContactGeometry> {
    let (f, g) = b.value_grad(x_w);
    let gn = g.norm();
    if f.is_nan() || f >= 0.0 || gn.is_nan() || gn <= 0.0 || !gn.is_finite() {
        return None;
    }
    let nu = g / gn;
    let s = b.radial_point(x_w);
    let overlap = (s - x_w).dot(&nu);
    if overlap.is_nan() || overlap <= 0.0 {
        return None;
    }
    let geom = ContactGeometry {
        point: s - nu * (0.5 * overlap),
        normal: nu,
        overlap,
        radius_a: b.contact_radius(&s, rule, r_eq),
        radius_b,
    };
    geom.is_finite().then_some(geom)
}

/// The minimiser of the convex gauge F on the segment [a, b]: t ∈ [0, 1] where dF/dt (monotone
/// along a line) changes sign, by Newton's method on dF/dt safeguarded by bisection on the
/// bracket; returns t and F there.
pub fn segment_gauge_min<B: ConvexGauge + ?Sized>(body: &B, a: &Vec3, b: &Vec3) -> (f64, f64) {
    let d = b - a;
    let slope = |t: f64| body.value_grad(&(a + d * t)).1.dot(&d);
    let t = if slope(0.0) >= 0.0 {
        0.0
    } else if slope(1.0) <= 0.0 {
        1.0
    } else {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        let mut t = 0.5;
        for _ in 0..100 {
            let (_, g, h) = body.eval(&(a + d * t));
            let (s1, s2) = (g.dot(&d), d.dot(&(h * d)));
            if s1 < 0.0 {
                lo = t;
            } else {
                hi = t;
            }
            if s1 == 0.0 || hi - lo < 1e-15 {
                break;
            }
            let newton = t - s1 / s2;
            let next = if s2 > 0.0 && newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - t).abs() < 1e-15 {
                t = next;
                break;
            }
            t = next;
        }
        t
    };
    (t, body.value(&(a + d * t)))
}
