//! Rolling resistance (Ai, Chen, Rotter & Ooi 2011). ω_r is the relative rolling angular velocity
//! ω_A − ω_B projected onto the tangent plane (twisting is not resisted); torques are the ones on
//! body A (body B gets the opposite). R_r is the contact's effective radius R*.

use crate::math::Vec3;

/// Type A, constant directional torque: M = −μ_r R_r |F_n| ω_r / |ω_r|.
#[inline]
pub fn cdt_torque(mu_r: f64, r_r: f64, fn_abs: f64, omega_r: &Vec3) -> Vec3 {
    let w = omega_r.norm();
    if w <= 0.0 {
        return Vec3::zeros();
    }
    omega_r * (-mu_r * r_r * fn_abs / w)
}

/// Type A as LIGGGHTS-PUBLIC 3.8 computes it (`rolling_friction cdt`): the elastic normal force
/// `fn_elastic` (k_n δ) and the direction of the whole relative angular velocity `omega`
/// (twisting included), M = −μ_r R_r F_el ω / |ω|, then the torque's part along the normal `n`
/// removed. Its magnitude is μ_r R_r F_el |ω_t| / |ω|: a twisting contact resists rolling less
/// than `cdt_torque`'s constant μ_r R_r |F_n|.
#[inline]
pub fn cdt_torque_whole_omega(
    mu_r: f64,
    r_r: f64,
    fn_elastic: f64,
    omega: &Vec3,
    n: &Vec3,
) -> Vec3 {
    let w = omega.norm();
    if w <= 0.0 {
        return Vec3::zeros();
    }
    let m = omega * (-mu_r * r_r * fn_elastic / w);
    m - n * m.dot(n)
}

/// Inputs of the EPSD model for one contact.
#[derive(Clone, Copy, Debug)]
pub struct EpsdInput {
    pub mu_r: f64,
    pub r_r: f64,
    pub fn_abs: f64,
    /// Normal stiffness k_n of the normal model.
    pub k_n: f64,
    /// Equivalent moment of inertia for the relative rotation about the contact point.
    pub inertia: f64,
    /// Damping ratio η_r.
    pub damping: f64,
    pub dt: f64,
}

/// Type C, elastic–plastic spring–dashpot: spring k_r = 2.25 k_n μ_r² R_r², its torque limited to
/// M_m = μ_r R_r |F_n| (then rescaled, no damping at the limit), viscous damping
/// C_r = 2 η_r sqrt(I_r k_r) while below the limit. `spring` is the elastic torque carried from
/// the previous step (already rotated into the tangent plane). Returns the torque on A.
#[inline]
pub fn epsd_torque(p: &EpsdInput, omega_r: &Vec3, spring: &mut Vec3) -> Vec3 {
    let k_r = 2.25 * p.k_n * p.mu_r * p.mu_r * p.r_r * p.r_r;
    *spring -= omega_r * (k_r * p.dt);
    let m_max = p.mu_r * p.r_r * p.fn_abs;
    let sm = spring.norm();
    if sm >= m_max {
        if sm > 0.0 {
            *spring *= m_max / sm;
        }
        *spring
    } else {
        let c_r = 2.0 * p.damping * (p.inertia * k_r).sqrt();
        *spring - omega_r * c_r
    }
}
