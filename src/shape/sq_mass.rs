//! Closed-form volume and inertia of a superquadric (Jaklič, Leonardis & Solina 2000, ch. 2),
//! with ε1 = 2/n1 (the z exponent) and ε2 = 2/n2 (the xy exponent).

use crate::math::Vec3;

/// The Beta function from log-Gamma (relative accuracy ~1e-15 for the arguments used here).
pub fn beta(x: f64, y: f64) -> f64 {
    (libm::lgamma(x) + libm::lgamma(y) - libm::lgamma(x + y)).exp()
}

/// V = 2 a b c ε1 ε2 B(ε1/2 + 1, ε1) B(ε2/2, ε2/2)
pub fn sq_volume(half: &Vec3, n1: f64, n2: f64) -> f64 {
    let (e1, e2) = (2.0 / n1, 2.0 / n2);
    2.0 * half.x * half.y * half.z * e1 * e2 * beta(e1 / 2.0 + 1.0, e1) * beta(e2 / 2.0, e2 / 2.0)
}

/// Principal moments of inertia per unit density about the centre, body axes.
pub fn sq_inertia(half: &Vec3, n1: f64, n2: f64) -> Vec3 {
    let (a, b, c) = (half.x, half.y, half.z);
    let (e1, e2) = (2.0 / n1, 2.0 / n2);
    let k = 0.5 * a * b * c * e1 * e2;
    let bxy = beta(1.5 * e2, 0.5 * e2) * beta(0.5 * e1, 2.0 * e1 + 1.0);
    let bz = 4.0 * beta(0.5 * e2, 0.5 * e2 + 1.0) * beta(1.5 * e1, e1 + 1.0);
    Vec3::new(
        k * (b * b * bxy + c * c * bz),
        k * (a * a * bxy + c * c * bz),
        k * (a * a + b * b) * bxy,
    )
}
