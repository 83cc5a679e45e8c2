//! Superquadric–plane contact.

use super::convex::{ConvexGauge, SqPose};
use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use crate::math::Vec3;

/// A superquadric against a plane through `point` with unit normal `n_wall` pointing into the
/// domain. The deepest point is the SQ's support point in direction −n_wall (closed form). Body
/// A = the SQ, body B = the wall.
pub fn contact_sq_plane(
    sq: &SqPose,
    point: &Vec3,
    n_wall: &Vec3,
    rule: &CurvatureRule,
    r_eq: f64,
) -> Option<ContactGeometry> {
    let d_body = sq.rot.tr_mul(&(-n_wall));
    let s_body = sq.shape.support_point(&d_body);
    let s = sq.pos + sq.rot * s_body;
    let overlap = (point - s).dot(n_wall);
    if overlap.is_nan() || overlap <= 0.0 {
        return None;
    }
    Some(ContactGeometry {
        point: s + n_wall * (0.5 * overlap),
        normal: -n_wall,
        overlap,
        radius_a: sq.contact_radius(&s, rule, r_eq),
        radius_b: f64::INFINITY,
    })
}
