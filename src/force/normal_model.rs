//! The normal sub-model as a compile-time parameter of the force kernel and of the stability
//! limit: the spring and dashpot along the contact normal. One model so far, `Hertz`.

use super::damping::damping;
use super::hertz::{hertz_normal, normal_stiffness, NormalForce};
use crate::material::PairParams;

/// A normal model: the force with damping, and the incremental stiffness and damping
/// coefficient it is built from, which the stability limit (`pipeline/stability.rs`)
/// linearises with, so that the limit and the force share one definition.
pub(crate) trait NormalModel: Sync {
    /// S_n = dF_n/dδ, the spring's incremental stiffness at `sqrt_rd` = sqrt(R* δ).
    fn stiffness(p: &PairParams, sqrt_rd: f64) -> f64;
    /// γ_n ≥ 0, the dashpot's coefficient at incremental stiffness `s_n` between the effective
    /// mass `m_eff`.
    fn damping(p: &PairParams, s_n: f64, m_eff: f64) -> f64;
    /// The normal force with damping at overlap `delta`, with v_n = (v_B − v_A)·n.
    fn force(p: &PairParams, delta: f64, r_eff: f64, m_eff: f64, v_n: f64) -> NormalForce;
}

/// The study's Hertz spring with viscous damping (LIGGGHTS `model hertz`, `force::hertz`).
pub(crate) struct Hertz;
impl NormalModel for Hertz {
    #[inline(always)]
    fn stiffness(p: &PairParams, sqrt_rd: f64) -> f64 {
        normal_stiffness(p, sqrt_rd)
    }
    #[inline(always)]
    fn damping(p: &PairParams, s_n: f64, m_eff: f64) -> f64 {
        damping(p.beta, s_n, m_eff)
    }
    #[inline(always)]
    fn force(p: &PairParams, delta: f64, r_eff: f64, m_eff: f64, v_n: f64) -> NormalForce {
        hertz_normal(p, delta, r_eff, m_eff, v_n)
    }
}
