//! Sphere–plane contact (parry's half-space query).

use super::geometry::ContactGeometry;
use crate::math::Vec3;
use parry3d_f64::math::Isometry;
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, HalfSpace};

/// A ball against a wall half-space, through parry's half-space–support-map contact. The
/// returned geometry has body A = the ball and body B = the wall (normal from the ball into the
/// wall).
///
/// parry3d-f64 0.25 answers `contact(ball, half-space)` with a wrong `dist` (it reports a
/// contact, with dist = −(h + r), even for a separated ball), while the half-space-first order
/// is right; so the query is asked half-space first and the result flipped. A test pins this.
/// The typed query is called directly, as `query::contact` would after its shape dispatch
/// (relative pose, query, result mapped to the world): the same numbers without the dispatch's
/// type tests.
#[inline]
pub fn contact_ball_plane(
    centre: &Vec3,
    radius: f64,
    wall_pose: &Isometry<f64>,
    wall: &HalfSpace,
) -> Option<ContactGeometry> {
    let ball = Ball::new(radius);
    let pos = Isometry::translation(centre.x, centre.y, centre.z);
    let pos12 = wall_pose.inv_mul(&pos);
    let mut c = query::details::contact_halfspace_support_map(&pos12, wall, &ball, 0.0)?;
    c.transform_by_mut(wall_pose, &pos);
    if c.dist >= 0.0 {
        return None;
    }
    let p_wall: Vec3 = c.point1.coords;
    let p_ball: Vec3 = c.point2.coords;
    Some(ContactGeometry {
        point: 0.5 * (p_wall + p_ball),
        normal: c.normal2.into_inner(),
        overlap: -c.dist,
        radius_a: radius,
        radius_b: f64::INFINITY,
    })
}
