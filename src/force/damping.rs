//! The viscous damping coefficient shared by the normal and tangential models and the
//! stability limit.

/// LIGGGHTS' viscous damping coefficient of a spring of stiffness `s` between the effective mass
/// `m_eff`: γ = −2 sqrt(5/6) β sqrt(s m*) (≥ 0, since β ≤ 0). One formula for the normal and
/// tangential models and for the stability limit (`pipeline::stability`).
#[inline(always)]
pub fn damping(beta: f64, s: f64, m_eff: f64) -> f64 {
    -2.0 * (5.0f64 / 6.0).sqrt() * beta * (s * m_eff).sqrt()
}
