//! Contact force laws as composable sub-models (as LAMMPS GRANULAR / LIGGGHTS `pair gran`):
//! a normal model (Hertz spring + viscous damping) and a tangential model (Mindlin spring with
//! history, Coulomb cap). Each is a plain function of the contact's kinematics.

mod hertz;
mod mindlin;
mod rolling;

pub use hertz::{hertz_normal, NormalForce};
pub use mindlin::{mindlin_tangential, rotate_history, tangential_no_history};
pub use rolling::{cdt_torque, epsd_torque, EpsdInput};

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
