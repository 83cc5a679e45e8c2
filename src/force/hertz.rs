//! The normal model: Hertz spring with viscous damping.

use crate::material::PairParams;

/// Output of the normal model: the signed normal force on body B along n (positive pushes the
/// bodies apart) and the quantities the tangential model reuses.
#[derive(Clone, Copy, Debug)]
pub struct NormalForce {
    pub magnitude: f64,
    /// sqrt(R* δ)
    pub sqrt_rd: f64,
    /// k_n = 4/3 Y* sqrt(R* δ) (the rolling-resistance spring is scaled from it).
    pub k_n: f64,
}

/// S_n = 2 Y* sqrt(R* δ): Hertz's incremental stiffness dF/dδ (the secant k_n is 2/3 of it),
/// from which the damping is taken; `sqrt_rd` is sqrt(R* δ).
#[inline(always)]
pub fn normal_stiffness(p: &PairParams, sqrt_rd: f64) -> f64 {
    2.0 * p.y_eff * sqrt_rd
}

/// Hertz with viscous damping (LIGGGHTS `model hertz`):
/// k_n = 4/3 Y* sqrt(R* δ), S_n = 2 Y* sqrt(R* δ), γ_n = −2 sqrt(5/6) β sqrt(S_n m*),
/// F_n = k_n δ − γ_n v_n, with v_n = (v_B − v_A)·n (negative while approaching).
#[inline]
pub fn hertz_normal(p: &PairParams, delta: f64, r_eff: f64, m_eff: f64, v_n: f64) -> NormalForce {
    let sqrt_rd = (r_eff * delta).sqrt();
    let k_n = 4.0 / 3.0 * p.y_eff * sqrt_rd;
    let s_n = normal_stiffness(p, sqrt_rd);
    let gamma_n = super::damping::damping(p.beta, s_n, m_eff);
    NormalForce {
        magnitude: k_n * delta - gamma_n * v_n,
        sqrt_rd,
        k_n,
    }
}
