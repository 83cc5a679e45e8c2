// placeholder until the union mass-properties module lands
use crate::math::{Mat3, Vec3};
#[derive(Clone, Debug)]
pub struct UnionMassProperties { pub volume: f64, pub centroid: Vec3, pub inertia: Mat3, pub rel_error_estimate: f64 }
pub fn union_mass_properties(centres: &[Vec3], radii: &[f64], _order: usize) -> UnionMassProperties {
    let mut v = 0.0; let mut c = Vec3::zeros(); let mut i = Mat3::zeros();
    for (x, r) in centres.iter().zip(radii) { let vi = 4.0/3.0*std::f64::consts::PI*r.powi(3); v += vi; c += x*vi; i += Mat3::identity()*(0.4*vi*r*r) + (Mat3::identity()*x.norm_squared() - x*x.transpose())*vi; }
    UnionMassProperties { volume: v, centroid: c / v, inertia: i - (Mat3::identity()*(c/v).norm_squared() - (c/v)*(c/v).transpose())*v, rel_error_estimate: 1.0 }
}
