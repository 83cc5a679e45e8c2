//! Particle shapes: sphere, superquadric, multi-sphere; their mass properties and geometry.

mod ms_mass;
mod multisphere;
mod obb;
mod sphere;
mod sq_gauge;
mod sq_mass;
mod superquadric;

pub use ms_mass::{union_mass_properties, UnionMassProperties};
pub use multisphere::MultiSphere;
pub use obb::{obb_separation, Obb};
pub use sphere::Sphere;
pub use sq_gauge::GaugeEval;
pub use superquadric::{principal_curvatures_from, Superquadric};

use crate::math::{Mat3, Vec3};

/// A particle shape. Every particle refers to one shape by id; mixtures are allowed.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub enum Shape {
    Sphere(Sphere),
    Superquadric(Superquadric),
    MultiSphere(MultiSphere),
}

impl Shape {
    /// Volume of the solid (for MS: the union of its spheres).
    pub fn volume(&self) -> f64 {
        match self {
            Shape::Sphere(s) => s.volume(),
            Shape::Superquadric(s) => s.volume(),
            Shape::MultiSphere(s) => s.volume(),
        }
    }
    /// Principal moments of inertia per unit density, in the body frame.
    pub fn principal_inertia(&self) -> Vec3 {
        match self {
            Shape::Sphere(s) => s.principal_inertia(),
            Shape::Superquadric(s) => s.principal_inertia(),
            Shape::MultiSphere(s) => s.principal_inertia(),
        }
    }
    /// Radius of the smallest sphere about the centre of mass that contains the shape.
    pub fn bounding_radius(&self) -> f64 {
        match self {
            Shape::Sphere(s) => s.radius,
            Shape::Superquadric(s) => s.bounding_radius(),
            Shape::MultiSphere(s) => s.bounding_radius(),
        }
    }
    /// Radius of the sphere of equal volume.
    pub fn equivalent_radius(&self) -> f64 {
        (3.0 * self.volume() / (4.0 * std::f64::consts::PI)).cbrt()
    }
    /// The length that sets the Rayleigh time: the radius for a sphere, the smallest sub-sphere
    /// for a cluster (its contacts are those of its spheres: EDEM takes the smallest element
    /// sphere too), the smallest half-length for a superquadric.
    pub fn rayleigh_radius(&self) -> f64 {
        match self {
            Shape::Sphere(s) => s.radius,
            Shape::Superquadric(s) => s.half.min(),
            Shape::MultiSphere(s) => s.radii.iter().copied().fold(f64::INFINITY, f64::min),
        }
    }
    /// Half-extents of the body-frame oriented bounding box.
    pub fn obb_half_extents(&self) -> Vec3 {
        match self {
            Shape::Sphere(s) => Vec3::repeat(s.radius),
            Shape::Superquadric(s) => s.half,
            Shape::MultiSphere(s) => s.obb_half_extents(),
        }
    }
    pub fn label(&self) -> String {
        match self {
            Shape::Sphere(_) => "sphere".to_string(),
            Shape::Superquadric(s) => s.label(),
            Shape::MultiSphere(s) => format!("MS({})", s.radii.len()),
        }
    }
}

/// Inertia tensor (per unit density) from principal moments, as a diagonal matrix.
pub fn diag(v: &Vec3) -> Mat3 {
    Mat3::from_diagonal(v)
}
