//! A convex body inside the curved surface of a frustum (a cylinder when the radii are equal, a
//! funnel otherwise): the inner wall r(z) = r0 + (r1 − r0) z / h, 0 ≤ z ≤ h about an axis.

use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use super::support_gauge::{feature_point_contact, SupportGauge};
use crate::math::{tangent_basis, Vec3};

/// The frustum's side in world coordinates: base centre, unit axis, radii at z = 0 and z = h.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrustumSide {
    pub base: Vec3,
    pub axis: Vec3,
    pub r0: f64,
    pub r1: f64,
    pub height: f64,
    /// Open ends have a convex rim (an orifice lip) particles can touch; closed ends meet their
    /// cap in a concave corner and have none.
    pub rim_bottom: bool,
    pub rim_top: bool,
}

impl FrustumSide {
    /// (radial, axial) components of the wall's outward unit normal in a meridian plane.
    pub fn meridian_normal(&self) -> (f64, f64) {
        let dr = self.r1 - self.r0;
        let l = (self.height * self.height + dr * dr).sqrt();
        (self.height / l, -dr / l)
    }
    /// Radial unit vector and (ρ, z) of a point.
    pub fn cylindrical(&self, x: &Vec3) -> (Vec3, f64, f64) {
        let d = x - self.base;
        let z = d.dot(&self.axis);
        let radial = d - self.axis * z;
        let rho = radial.norm();
        let e = if rho > 0.0 {
            radial / rho
        } else {
            tangent_basis(&self.axis).0
        };
        (e, rho, z)
    }
    /// Signed depth of a point beyond the wall (> 0 outside the domain).
    pub fn depth(&self, x: &Vec3) -> f64 {
        let (nr, na) = self.meridian_normal();
        let (_, rho, z) = self.cylindrical(x);
        (rho - self.r0) * nr + z * na
    }
}

/// Contact of `b` with the inside of the frustum side. The deepest point of the body beyond the
/// wall maximises the convex depth D(x) = (ρ − r0) n_ρ + z n_z; at the maximum the body's normal
/// is ∇D = n_ρ e_ρ(x) + n_z e_z: the point is the support point in that direction whose own
/// radial direction is e_ρ, found by a safeguarded secant iteration on the turn of e_ρ
/// ([`deepest_turn`]; one step for a ball). Only the wall between z = 0 and z = h
/// exists (an open rim or orifice beyond); a body whose centre is outside the wall gets none.
///
/// Curvature: the wall is concave with principal curvatures 0 (generator) and n_ρ/ρ (hoop). In
/// the mean-curvature convention of the SQ contact radius, R_wall = 2ρ/n_ρ enters as a negative
/// radius, 1/R* = 1/R_a − 1/R_wall, capped so that R* ≤ 11 R_a (a wall tighter than the body).
pub fn contact_gauge_frustum<B: SupportGauge + ?Sized>(
    b: &B,
    side: &FrustumSide,
    rule: &CurvatureRule,
    r_eq: f64,
) -> Option<ContactGeometry> {
    let c = b.centre();
    let depth_c = side.depth(&c);
    if depth_c >= 0.0 {
        return None;
    }
    let (nr, na) = side.meridian_normal();
    let (mut e, rho_c, _) = side.cylindrical(&c);
    // Apart without the secant steps (most wall candidates are): for x in the body, with u, w its
    // offsets from c along e_ρ(c) and the axis and v its hoop offset, ρ(x) ≤ ρ_c + u +
    // v² / 2(ρ_c + u), so D(x) ≤ D(c) + h(n_ρ e_ρ + n_z e_z) + n_ρ r_b² / 2(ρ_c − r_b), with h
    // the body's reach bound and r_b its bounding radius (for ρ_c > r_b).
    let r_b = b.bounding_radius();
    if rho_c > 2.0 * r_b {
        let reach = b.reach_bound(&(e * nr + side.axis * na));
        if depth_c + reach + nr * r_b * r_b / (2.0 * (rho_c - r_b)) <= 0.0 {
            return None;
        }
    }
    let (s, turn) = deepest_turn(b, side, &e, nr, na);
    e = turned(&e, &side.axis.cross(&e), turn);
    let dir = e * nr + side.axis * na;
    let (_, rho, z) = side.cylindrical(&s);
    let overlap = (rho - side.r0) * nr + z * na;
    if overlap.is_nan() || overlap <= 0.0 {
        return None;
    }
    // The wall point below s, in s's meridian plane; it must lie on the generator segment,
    // else the body is at an end: at an open end's rim, or nothing.
    let (rho_w, z_w) = (rho - overlap * nr, z - overlap * na);
    if z_w < 0.0 {
        return if side.rim_bottom {
            rim_contact(b, &side.base, &side.axis, side.r0, rule, r_eq)
        } else {
            None
        };
    }
    if z_w > side.height {
        return if side.rim_top {
            rim_contact(
                b,
                &(side.base + side.axis * side.height),
                &side.axis,
                side.r1,
                rule,
                r_eq,
            )
        } else {
            None
        };
    }
    if rho_w <= 0.0 {
        return None;
    }
    let radius_a = b.contact_radius(&s, rule, r_eq);
    let r_wall = (2.0 * rho_w / nr).max(1.1 * radius_a);
    let geom = ContactGeometry {
        point: s - dir * (0.5 * overlap),
        normal: dir,
        overlap,
        radius_a,
        radius_b: -r_wall,
    };
    geom.is_finite().then_some(geom)
}

/// The radial direction e0 turned towards e1 (= axis × e0) by the angle whose tangent is `t`.
#[inline]
fn turned(e0: &Vec3, e1: &Vec3, t: f64) -> Vec3 {
    (e0 + e1 * t) / (1.0 + t * t).sqrt()
}

/// The turn of the radial direction e(t) = (e0 + t e1) / √(1 + t²), e1 = axis × e0 (t the
/// tangent of the angle turned), at which the body's support point s(t) in the direction
/// N(t) = n_ρ e(t) + n_z axis lies in the meridian plane of e(t), and that support point. There
/// the depth max_x D(x) = max_t [h(N(t)) − N(t)·base] − r0 n_ρ is reached: its derivative in
/// the angle is n_ρ T with T = (s − base)·(axis × e), the support point's offset across the
/// meridian plane, so the turn is the root of T.
///
/// The root by secant steps on T from the centre's radial direction (t = 0) and the turn of the
/// support point found there (the fixed-point step), each secant step bounded by four times the
/// last one (else that fixed-point step again). The plain fixed-point iteration
/// e ← e_ρ(s(N(e))) contracts at about body size / wall radius on round bodies only: for the
/// blocky SQ(N4) of a Jenike packing, whose support point runs along an edge as the direction
/// turns, most ring contacts took all 12 iterations allowed short of a 1e-13 step; the secant
/// steps take 4 to 6 support points for most (the packing steps in 0.86 of the time).
fn deepest_turn<B: SupportGauge + ?Sized>(
    b: &B,
    side: &FrustumSide,
    e0: &Vec3,
    nr: f64,
    na: f64,
) -> (Vec3, f64) {
    let e1 = side.axis.cross(e0);
    let at = |t: f64| {
        let e = turned(e0, &e1, t);
        let s = b.support(&(e * nr + side.axis * na));
        let d = s - side.base;
        // T, and the turn of the support point's own radial direction.
        let off = d.dot(&side.axis.cross(&e));
        let turn = d.dot(&e1) / d.dot(e0);
        (s, off, turn)
    };
    let (mut s, mut f, turn) = at(0.0);
    if !turn.is_finite() || turn.abs() < 1e-13 {
        // Already in its meridian plane (a ball), or not in front of the axis at all.
        return (s, 0.0);
    }
    let (mut t, mut next) = (0.0, turn);
    for _ in 0..12 {
        let step = next - t;
        let (s1, f1, turn1) = at(next);
        if !(f1.is_finite() && turn1.is_finite()) {
            // The support point fell behind the axis (or the direction failed): keep the last
            // point found.
            break;
        }
        let (t_old, f_old) = (t, f);
        (s, f, t) = (s1, f1, next);
        if step.abs() < 1e-13 || f == 0.0 {
            break;
        }
        let secant = if f != f_old {
            t - f * (t - t_old) / (f - f_old)
        } else {
            turn1
        };
        next = if (secant - t).abs() <= 4.0 * step.abs() && secant.is_finite() {
            secant
        } else {
            turn1
        };
    }
    (s, t)
}

/// Contact with the rim circle (centre `c`, axis `axis`, radius `r`) of an open end: the gauge
/// minimised over the circle (golden-section search in the angle about the body's azimuth; the
/// circle is a curve, so there is no closed form for an SQ), then [`feature_point_contact`]
/// with the rim treated as a sharp edge (R_wall = ∞).
fn rim_contact<B: SupportGauge + ?Sized>(
    b: &B,
    c: &Vec3,
    axis: &Vec3,
    r: f64,
    rule: &CurvatureRule,
    r_eq: f64,
) -> Option<ContactGeometry> {
    if r <= 0.0 {
        return None;
    }
    let d = b.centre() - c;
    let radial = d - axis * d.dot(axis);
    let e1 = if radial.norm() > 0.0 {
        radial.normalize()
    } else {
        tangent_basis(axis).0
    };
    let e2 = axis.cross(&e1);
    let at = |phi: f64| c + (e1 * phi.cos() + e2 * phi.sin()) * r;
    let half = (2.0 * b.bounding_radius() / r).min(std::f64::consts::PI);
    let gr = 0.5 * (5f64.sqrt() - 1.0);
    let (mut lo, mut hi) = (-half, half);
    let (mut x1, mut x2) = (hi - gr * (hi - lo), lo + gr * (hi - lo));
    let (mut f1, mut f2) = (b.value(&at(x1)), b.value(&at(x2)));
    for _ in 0..80 {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - gr * (hi - lo);
            f1 = b.value(&at(x1));
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + gr * (hi - lo);
            f2 = b.value(&at(x2));
        }
    }
    // Polish with safeguarded Newton steps on dF/dφ (golden section gives φ to ~sqrt(eps)).
    let mut phi = 0.5 * (lo + hi);
    let (blo, bhi) = (lo - 1e-6, hi + 1e-6);
    for _ in 0..6 {
        let (u, v) = (phi.cos(), phi.sin());
        let (d1, d2) = ((e2 * u - e1 * v) * r, -(e1 * u + e2 * v) * r);
        let (_, g, h) = b.eval(&at(phi));
        let (s1, s2) = (g.dot(&d1), d1.dot(&(h * d1)) + g.dot(&d2));
        if s2 <= 0.0 || s1 == 0.0 {
            break;
        }
        let next = (phi - s1 / s2).clamp(blo, bhi);
        if (next - phi).abs() < 1e-16 {
            break;
        }
        phi = next;
    }
    let x = at(phi);
    feature_point_contact(b, &x, rule, r_eq, f64::INFINITY)
}
