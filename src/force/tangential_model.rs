//! The tangential (friction) sub-model as a compile-time parameter of the force kernel: no
//! tangential force, a viscous one without history, or the Mindlin spring with history.

use super::hertz::NormalForce;
use super::mindlin::{mindlin_tangential, mindlin_tangential_spring_capped, tangential_no_history};
use crate::material::PairParams;
use crate::math::Vec3;

/// A tangential model; `HISTORY`: whether it keeps a spring per contact.
pub(crate) trait TangentialModel: Sync {
    const HISTORY: bool;
    fn force(
        p: &PairParams,
        nf: &NormalForce,
        m_eff: f64,
        v_t: &Vec3,
        dt: f64,
        spring: &mut Vec3,
    ) -> Vec3;
}

pub(crate) struct NoTangential;
impl TangentialModel for NoTangential {
    const HISTORY: bool = false;
    #[inline(always)]
    fn force(_: &PairParams, _: &NormalForce, _: f64, _: &Vec3, _: f64, _: &mut Vec3) -> Vec3 {
        Vec3::zeros()
    }
}

pub(crate) struct ViscousTangential;
impl TangentialModel for ViscousTangential {
    const HISTORY: bool = false;
    #[inline(always)]
    fn force(
        p: &PairParams,
        nf: &NormalForce,
        m_eff: f64,
        v_t: &Vec3,
        _: f64,
        _: &mut Vec3,
    ) -> Vec3 {
        tangential_no_history(p, nf.sqrt_rd, m_eff, v_t, nf.magnitude.abs())
    }
}

/// The spring with history capped as LIGGGHTS caps it (`mindlin_tangential_spring_capped`).
pub(crate) struct SpringCappedTangential;
impl TangentialModel for SpringCappedTangential {
    const HISTORY: bool = true;
    #[inline(always)]
    fn force(
        p: &PairParams,
        nf: &NormalForce,
        m_eff: f64,
        v_t: &Vec3,
        dt: f64,
        spring: &mut Vec3,
    ) -> Vec3 {
        mindlin_tangential_spring_capped(p, nf.sqrt_rd, m_eff, v_t, nf.magnitude.abs(), dt, spring)
    }
}

pub(crate) struct SpringTangential;
impl TangentialModel for SpringTangential {
    const HISTORY: bool = true;
    #[inline(always)]
    fn force(
        p: &PairParams,
        nf: &NormalForce,
        m_eff: f64,
        v_t: &Vec3,
        dt: f64,
        spring: &mut Vec3,
    ) -> Vec3 {
        mindlin_tangential(p, nf.sqrt_rd, m_eff, v_t, nf.magnitude.abs(), dt, spring)
    }
}
