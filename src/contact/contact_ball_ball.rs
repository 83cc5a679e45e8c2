//! Sphere–sphere contact in closed form.

use super::geometry::ContactGeometry;
use crate::math::Vec3;

/// Two balls (spheres or MS sub-spheres), closed form.
#[inline]
pub fn contact_ball_ball(ca: &Vec3, ra: f64, cb: &Vec3, rb: f64) -> Option<ContactGeometry> {
    let d = cb - ca;
    let dist2 = d.norm_squared();
    let sum = ra + rb;
    if dist2 >= sum * sum {
        return None;
    }
    let dist = dist2.sqrt();
    let normal = if dist > 0.0 { d / dist } else { Vec3::z() };
    let overlap = sum - dist;
    // Midway between the two surface points on the line of centres.
    let xa = ca + normal * ra;
    let xb = cb - normal * rb;
    Some(ContactGeometry {
        point: 0.5 * (xa + xb),
        normal,
        overlap,
        radius_a: ra,
        radius_b: rb,
    })
}
