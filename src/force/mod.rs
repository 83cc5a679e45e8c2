//! Contact force laws as composable sub-models (as LAMMPS GRANULAR / LIGGGHTS `pair gran`):
//! a normal model (Hertz spring + viscous damping) and a tangential model (Mindlin spring with
//! history, Coulomb cap). Each is a plain function of the contact's kinematics.

mod hertz;
mod mindlin;
mod rolling;

pub use hertz::{hertz_normal, normal_stiffness, NormalForce};
pub use mindlin::{
    mindlin_tangential, rotate_history, tangential_no_history, tangential_stiffness,
};
pub use rolling::{cdt_torque, epsd_torque, EpsdInput};

/// LIGGGHTS' viscous damping coefficient of a spring of stiffness `s` between the effective mass
/// `m_eff`: γ = −2 sqrt(5/6) β sqrt(s m*) (≥ 0, since β ≤ 0). One formula for the normal and
/// tangential models and for the stability limit (`world::stability`).
#[inline(always)]
pub fn damping(beta: f64, s: f64, m_eff: f64) -> f64 {
    -2.0 * (5.0f64 / 6.0).sqrt() * beta * (s * m_eff).sqrt()
}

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
