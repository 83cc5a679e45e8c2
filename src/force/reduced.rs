//! The reduced (harmonic) combination of two masses, radii or inertias.

/// Reduced mass 1/m* = 1/m1 + 1/m2 (a wall: m2 = ∞).
#[inline]
pub fn reduced(a: f64, b: f64) -> f64 {
    if a.is_infinite() {
        b
    } else if b.is_infinite() {
        a
    } else {
        a * b / (a + b)
    }
}
