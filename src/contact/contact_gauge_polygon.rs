//! A convex body (SQ, sphere, MS sub-sphere) against a flat convex polygon (a mesh triangle, a
//! box face): face, edge and vertex regions.

use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use super::support_gauge::{
    feature_point_contact, segment_gauge_min, support_plane_contact, SupportGauge,
};
use crate::math::Vec3;

/// Which part of the polygon the contact is with (indices into the polygon's vertex list; edge
/// k runs from vertex k to vertex k + 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolygonFeature {
    Face,
    Edge(usize),
    Vertex(usize),
}

/// Contact of `b` with the convex planar polygon `verts` (either winding). The polygon is
/// two-sided: its normal is taken towards the body's centre.
///
/// Face region: the gauge's minimiser over the polygon's plane is where the ray from the centre
/// through the support point s(−n) meets the plane; when that point lies in the polygon the
/// contact is the plane contact (support point, closed form), bit-for-bit the analytic plane's.
/// Otherwise the minimiser over the polygon lies on its boundary: F is minimised on each edge
/// (a convex 1-D problem), the smallest wins, and [`feature_point_contact`] builds the contact
/// (equal to the face contact where the regions meet).
pub fn contact_gauge_polygon<B: SupportGauge + ?Sized>(
    b: &B,
    verts: &[Vec3],
    normal: &Vec3,
    rule: &CurvatureRule,
    r_eq: f64,
) -> Option<(ContactGeometry, PolygonFeature)> {
    let c = b.centre();
    let sd0 = (c - verts[0]).dot(normal);
    let (n, sd) = if sd0 < 0.0 {
        (-normal, -sd0)
    } else {
        (*normal, sd0)
    };
    if sd >= b.bounding_radius() {
        return None;
    }
    let s = b.support(&(-n));
    let depth = (verts[0] - s).dot(&n);
    if depth.is_nan() || depth <= 0.0 {
        return None;
    }
    // Where the ray centre → s meets the plane: the gauge's minimiser over the plane.
    let denom = (c - s).dot(&n);
    let x_p = if denom > 0.0 {
        c + (s - c) * (sd / denom)
    } else {
        s
    };
    if inside_polygon(verts, &n, &x_p) {
        return support_plane_contact(b, &verts[0], &n, rule, r_eq)
            .map(|g| (g, PolygonFeature::Face));
    }
    let m = verts.len();
    let mut best: Option<(f64, Vec3, PolygonFeature)> = None;
    for k in 0..m {
        let (a, e) = (verts[k], verts[(k + 1) % m]);
        // An edge farther from the centre than the bounding radius cannot penetrate.
        let ae = e - a;
        let tc = ((c - a).dot(&ae) / ae.norm_squared()).clamp(0.0, 1.0);
        if (a + ae * tc - c).norm() >= b.bounding_radius() {
            continue;
        }
        let (t, f) = segment_gauge_min(b, &a, &e);
        if best.is_none_or(|(bf, _, _)| f < bf) {
            let feat = if t <= 1e-12 {
                PolygonFeature::Vertex(k)
            } else if t >= 1.0 - 1e-12 {
                PolygonFeature::Vertex((k + 1) % m)
            } else {
                PolygonFeature::Edge(k)
            };
            best = Some((f, a + (e - a) * t, feat));
        }
    }
    let (f, x, feat) = best?;
    if f.is_nan() || f >= 0.0 {
        return None;
    }
    feature_point_contact(b, &x, rule, r_eq, f64::INFINITY).map(|g| (g, feat))
}

/// Is `x` (in the polygon's plane) inside the convex polygon, with a round-off margin?
pub fn inside_polygon(verts: &[Vec3], n: &Vec3, x: &Vec3) -> bool {
    let m = verts.len();
    let mut sign = 0.0f64;
    for k in 0..m {
        let (a, e) = (verts[k], verts[(k + 1) % m]);
        let edge = e - a;
        let s = edge.cross(&(x - a)).dot(n);
        let tol = 1e-12 * edge.norm_squared();
        if s.abs() <= tol {
            continue;
        }
        if sign == 0.0 {
            sign = s.signum();
        } else if s.signum() != sign {
            return false;
        }
    }
    true
}
