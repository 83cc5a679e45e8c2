//! The sphere shape.

use crate::error::{check_positive, DemResult};
use crate::math::Vec3;
use std::f64::consts::PI;

/// A sphere of radius `radius` (the baseline shape, "MS(1)").
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Sphere {
    pub radius: f64,
}

impl Sphere {
    pub fn new(radius: f64) -> DemResult<Self> {
        check_positive("radius", radius)?;
        Ok(Sphere { radius })
    }
    pub fn volume(&self) -> f64 {
        4.0 / 3.0 * PI * self.radius.powi(3)
    }
    /// 2/5 V R² per unit density.
    pub fn principal_inertia(&self) -> Vec3 {
        Vec3::repeat(0.4 * self.volume() * self.radius * self.radius)
    }
}
