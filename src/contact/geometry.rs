//! The geometry of one contact, as every pair function returns it.

use crate::math::Vec3;

/// Geometry of one contact, world frame.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactGeometry {
    /// Contact point: midway between the two surface points on the normal line.
    pub point: Vec3,
    /// Unit normal from A to B.
    pub normal: Vec3,
    /// Overlap depth (> 0 in contact).
    pub overlap: f64,
    /// Radii of curvature at the contact used by the force law (∞ for a flat wall).
    pub radius_a: f64,
    pub radius_b: f64,
}

impl ContactGeometry {
    /// R* with 1/R* = 1/R_a + 1/R_b.
    #[inline]
    pub fn effective_radius(&self) -> f64 {
        crate::force::reduced(self.radius_a, self.radius_b)
    }
    pub fn is_finite(&self) -> bool {
        self.point.iter().all(|x| x.is_finite())
            && self.normal.iter().all(|x| x.is_finite())
            && self.overlap.is_finite()
            && !self.radius_a.is_nan()
            && !self.radius_b.is_nan()
    }
}
