//! Rigid-body rotation: the splitting integrator of the free rigid body and degree-of-freedom
//! locks.

use crate::math::{Quat, Unit, Vec3};
use nalgebra::Quaternion;

/// Per-particle degree-of-freedom locks: translation along each world axis, and all rotation.
/// A locked component keeps its current (prescribed) velocity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct DofLocks(pub u8);

impl DofLocks {
    pub const X: u8 = 1;
    pub const Y: u8 = 2;
    pub const Z: u8 = 4;
    pub const ROT: u8 = 8;
    pub const ALL: u8 = 15;
    #[inline]
    pub fn translation(&self, axis: usize) -> bool {
        self.0 & (1 << axis) != 0
    }
    #[inline]
    pub fn rotation(&self) -> bool {
        self.0 & Self::ROT != 0
    }
}

/// The unit quaternion of the rotation vector `v` (angle |v| about v / |v|). A step's turn is
/// far below 0.01 rad in any stable run: there the half-angle sine and cosine come from their
/// series (truncation below 1e-20), not from a `sincos` call per particle and step.
#[inline]
pub fn rotation_quat(v: &Vec3) -> Quat {
    let t2 = v.norm_squared();
    if t2 >= 1e-4 {
        return Quat::from_scaled_axis(*v);
    }
    // The series' coefficients as constants: written as divisions they cost five divides per
    // turn, the integration pass's slowest arithmetic.
    const C4: f64 = 1.0 / 24.0;
    const C6: f64 = 1.0 / 720.0;
    const S2: f64 = 1.0 / 6.0;
    const S4: f64 = 1.0 / 120.0;
    const S6: f64 = 1.0 / 5040.0;
    let p2 = 0.25 * t2; // (θ/2)²
    let c = 1.0 - p2 * (0.5 - p2 * (C4 - p2 * C6));
    let s = 0.5 * (1.0 - p2 * (S2 - p2 * (S4 - p2 * S6))); // sin(θ/2) / θ
    Unit::new_unchecked(Quaternion::new(c, s * v.x, s * v.y, s * v.z))
}

/// Whether the principal moments are equal (to 1e-12): a sphere, a cube-like SQ or MS. Then
/// L = I ω in any frame, and ω is constant between kicks.
#[inline]
pub fn is_isotropic(inertia: &Vec3) -> bool {
    (inertia.x - inertia.y).abs() <= 1e-12 * inertia.x
        && (inertia.y - inertia.z).abs() <= 1e-12 * inertia.x
}

/// Advance the orientation `q` (body→world) of a free rigid body with body-frame principal
/// moments `inertia` and world angular momentum `l_world` over `h`. Returns the new
/// orientation; `l_world` is unchanged by construction.
pub fn free_rotation(q: &Quat, inertia: &Vec3, l_world: &Vec3, h: f64) -> Quat {
    if is_isotropic(inertia) {
        // Isotropic body: ω = L / I is constant; exact rotation.
        let w = l_world / inertia.x;
        return rotation_quat(&(w * h)) * q;
    }
    let mut q = *q;
    let mut lb = q.inverse_transform_vector(l_world);
    let seq: [(usize, f64); 5] = [(0, 0.5), (1, 0.5), (2, 1.0), (1, 0.5), (0, 0.5)];
    for (axis, frac) in seq {
        let theta = lb[axis] / inertia[axis] * h * frac;
        let ax = match axis {
            0 => Vec3::x_axis(),
            1 => Vec3::y_axis(),
            _ => Vec3::z_axis(),
        };
        let r = Quat::from_axis_angle(&ax, theta);
        // The body turns by +θ about its own axis; its body-frame L turns by −θ.
        q *= r;
        lb = r.inverse_transform_vector(&lb);
    }
    Unit::new_normalize(q.into_inner())
}
