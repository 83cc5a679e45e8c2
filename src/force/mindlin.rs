//! The tangential model: Mindlin spring with history and Coulomb cap, or a viscous force
//! without history; the spring's rotation onto the current tangent plane.

use crate::material::PairParams;
use crate::math::Vec3;

/// Rotate a tangential spring into the plane normal to `n`, keeping its length: one root of
/// the squared lengths' ratio where the two lengths would take two (the force kernel waits on
/// these roots).
#[inline]
pub fn rotate_history(history: &Vec3, n: &Vec3) -> Vec3 {
    let len2 = history.norm_squared();
    if len2 == 0.0 {
        return *history;
    }
    let proj = history - n * n.dot(history);
    let pl2 = proj.norm_squared();
    // (A relative bound, in squares: 1e-300 times a spring's squared length would be a
    // subnormal number, whose arithmetic is slow.)
    if pl2 <= 1e-24 * len2 {
        // The spring lies along the new normal (to rounding): nothing of it is tangential.
        Vec3::zeros()
    } else {
        proj * (len2 / pl2).sqrt()
    }
}

/// k_t = 8 G* sqrt(R* δ), the Mindlin spring's stiffness (`sqrt_rd` is sqrt(R* δ)).
#[inline(always)]
pub fn tangential_stiffness(p: &PairParams, sqrt_rd: f64) -> f64 {
    8.0 * p.g_eff * sqrt_rd
}

/// Mindlin–Deresiewicz tangential spring with history (LIGGGHTS `tangential history`'s law,
/// not its cap: `mindlin_tangential_spring_capped` is that):
/// k_t = 8 G* sqrt(R* δ), S_t = k_t, γ_t = −2 sqrt(5/6) β sqrt(S_t m*),
/// F_t = −k_t ξ − γ_t v_t capped at μ |F_n|, spring and damping together; when capped the spring is rescaled so that it
/// reproduces the capped force. `history` (ξ) must already lie in the tangent plane; it is
/// advanced by v_t dt here. Returns the tangential force on body B.
#[inline]
pub fn mindlin_tangential(
    p: &PairParams,
    sqrt_rd: f64,
    m_eff: f64,
    v_t: &Vec3,
    fn_abs: f64,
    dt: f64,
    history: &mut Vec3,
) -> Vec3 {
    let k_t = tangential_stiffness(p, sqrt_rd);
    let gamma_t = super::damping::damping(p.beta, k_t, m_eff);
    *history += v_t * dt;
    let mut f = -k_t * *history - gamma_t * v_t;
    let cap = p.friction * fn_abs;
    // The root only when the cap acts (sliding): a sticking contact compares squares.
    let fm2 = f.norm_squared();
    if fm2 > cap * cap {
        f *= cap / fm2.sqrt();
        if k_t > 0.0 {
            *history = -(f + gamma_t * v_t) / k_t;
        }
    }
    f
}

/// The Mindlin spring with history as LIGGGHTS-PUBLIC 3.8 caps it (`tangential history`): the
/// spring force −k_t ξ alone is tested against μ |F_n|; below the cap the damping −γ_t v_t is
/// added (the sum may exceed μ |F_n|), above it the spring is rescaled to μ |F_n| / k_t and the
/// force is the spring's alone, without damping. `mindlin_tangential` caps spring and damping
/// together. Both slide at μ |F_n|.
#[inline]
pub fn mindlin_tangential_spring_capped(
    p: &PairParams,
    sqrt_rd: f64,
    m_eff: f64,
    v_t: &Vec3,
    fn_abs: f64,
    dt: f64,
    history: &mut Vec3,
) -> Vec3 {
    let k_t = tangential_stiffness(p, sqrt_rd);
    *history += v_t * dt;
    let spring = -k_t * *history;
    let cap = p.friction * fn_abs;
    let sm2 = spring.norm_squared();
    if sm2 > cap * cap {
        let s = cap / sm2.sqrt();
        *history *= s;
        spring * s
    } else {
        spring - super::damping::damping(p.beta, k_t, m_eff) * v_t
    }
}

/// Viscous tangential force without a spring (LIGGGHTS `tangential no_history`):
/// F_t = −γ_t v_t with γ_t as in the history model, capped at μ |F_n|.
#[inline]
pub fn tangential_no_history(
    p: &PairParams,
    sqrt_rd: f64,
    m_eff: f64,
    v_t: &Vec3,
    fn_abs: f64,
) -> Vec3 {
    let k_t = tangential_stiffness(p, sqrt_rd);
    let gamma_t = super::damping::damping(p.beta, k_t, m_eff);
    let mut f = -gamma_t * v_t;
    let cap = p.friction * fn_abs;
    let fm2 = f.norm_squared();
    if fm2 > cap * cap {
        f *= cap / fm2.sqrt();
    }
    f
}
