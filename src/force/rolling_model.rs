//! The rolling-resistance sub-model as a compile-time parameter of the force kernel: none, the
//! constant directional torque (CDT, Ai et al.'s or LIGGGHTS's form) or the elastic–plastic
//! spring–dashpot (EPSD).

use super::hertz::NormalForce;
use super::rolling::{cdt_torque, cdt_torque_whole_omega, epsd_torque, EpsdInput};
use crate::material::PairParams;
use crate::math::Vec3;

/// What the rolling models need of a contact.
pub(crate) struct RollingCtx<'a> {
    pub p: &'a PairParams,
    pub nf: &'a NormalForce,
    pub r_r: f64,
    /// The relative angular velocity ω_A − ω_B, and its part in the tangent plane.
    pub omega: Vec3,
    pub omega_r: Vec3,
    pub normal: Vec3,
    pub overlap: f64,
    pub inertia: f64,
    pub dt: f64,
}

pub(crate) trait RollingModel: Sync {
    const ON: bool;
    const HISTORY: bool;
    fn torque(&self, c: &RollingCtx, spring: &mut Vec3) -> Vec3;
}

pub(crate) struct NoRolling;
impl RollingModel for NoRolling {
    const ON: bool = false;
    const HISTORY: bool = false;
    #[inline(always)]
    fn torque(&self, _: &RollingCtx, _: &mut Vec3) -> Vec3 {
        Vec3::zeros()
    }
}

pub(crate) struct CdtRolling;
impl RollingModel for CdtRolling {
    const ON: bool = true;
    const HISTORY: bool = false;
    #[inline(always)]
    fn torque(&self, c: &RollingCtx, _: &mut Vec3) -> Vec3 {
        cdt_torque(
            c.p.rolling_friction,
            c.r_r,
            c.nf.magnitude.abs(),
            &c.omega_r,
        )
    }
}

/// The CDT in LIGGGHTS's form (`rolling::cdt_torque_whole_omega`), for side-by-side runs.
pub(crate) struct CdtLiggghtsRolling;
impl RollingModel for CdtLiggghtsRolling {
    const ON: bool = true;
    const HISTORY: bool = false;
    #[inline(always)]
    fn torque(&self, c: &RollingCtx, _: &mut Vec3) -> Vec3 {
        cdt_torque_whole_omega(
            c.p.rolling_friction,
            c.r_r,
            c.nf.k_n * c.overlap,
            &c.omega,
            &c.normal,
        )
    }
}

pub(crate) struct EpsdRolling {
    pub damping: f64,
}
impl RollingModel for EpsdRolling {
    const ON: bool = true;
    const HISTORY: bool = true;
    #[inline(always)]
    fn torque(&self, c: &RollingCtx, spring: &mut Vec3) -> Vec3 {
        let input = EpsdInput {
            mu_r: c.p.rolling_friction,
            r_r: c.r_r,
            fn_abs: c.nf.magnitude.abs(),
            k_n: c.nf.k_n,
            inertia: c.inertia,
            damping: self.damping,
            dt: c.dt,
        };
        epsd_torque(&input, &c.omega_r, spring)
    }
}
