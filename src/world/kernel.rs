//! The force kernel, specialised per effect set. `TangentialModel`, `RollingModel` and the const
//! `ROT` (rotation on) are compile-time parameters: every combination is its own monomorphised
//! loop, with no per-contact branch for a disabled effect, no history for a model without one,
//! and no angular-velocity or torque work when rotation is off.

use super::contacts::{ContactKey, ContactRecord};
use super::history::{HistoryCursors, HistoryRun};
use super::settings::MsRule;
use super::World;
use crate::contact::{ContactGeometry, WarmStart};
use crate::force::{
    cdt_torque, epsd_torque, hertz_normal, mindlin_tangential, reduced, rotate_history,
    tangential_no_history, EpsdInput, NormalForce,
};
use crate::material::PairParams;
use crate::math::Vec3;

/// Geometry-stage output of one (sub-)contact, before forces.
pub(crate) struct Sub {
    pub key: ContactKey,
    pub geom: ContactGeometry,
    pub warm: WarmStart,
    pub iterations: u32,
    pub fallback: bool,
    pub newton: bool,
}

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

/// What the rolling models need of a contact.
pub(crate) struct RollingCtx<'a> {
    pub p: &'a PairParams,
    pub nf: &'a NormalForce,
    pub r_r: f64,
    pub omega_r: Vec3,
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

/// What a chunk of candidate pairs produces: the reduction's tally, springs in key order, the
/// contact records if they are kept, and counters. One per chunk, kept between
/// evaluations (`StepBuffers::outs`) and refilled: the per-pair work allocates nothing, and the
/// tally keeps its room from step to step (the lists `concat` moves out are allocated anew).
#[derive(Default)]
pub(crate) struct Out {
    /// Whether to keep the contact records (only the force evaluation whose contacts can be
    /// seen needs them: the last of a `step(n)` call; the forces come from the tally).
    pub keep: bool,
    pub recs: Vec<ContactRecord>,
    /// The first contact with a non-finite force or couple.
    pub bad: Option<ContactKey>,
    /// The block's history: springs where the models keep them, and the warm starts of the
    /// pairs that needed a midway solve.
    pub hist: HistoryRun,
    /// Separating axes (and budgets) of SQ–SQ pairs found apart (see `narrow_sep.rs`).
    pub separations: super::narrow_sep::SepOut,
    /// What the task's contacts give their bodies B and the walls (`reduce.rs`).
    pub tally: super::reduce::Tally,
    pub stats: super::settings::StepStats,
}

impl AsRef<super::reduce::Tally> for Out {
    fn as_ref(&self) -> &super::reduce::Tally {
        &self.tally
    }
}

impl Out {
    /// Emptied, with room for `contacts` contacts, `walls` of them with walls (records if kept),
    /// and `springs` springs where the models keep them, so that a task's lists do not grow by
    /// reallocation (each a copy of everything so far).
    pub fn reset(
        &mut self,
        contacts: usize,
        springs: usize,
        walls: usize,
        keep: bool,
        tangential: bool,
        rolling: bool,
    ) {
        let reset_springs = |v: &mut Vec<(ContactKey, Vec3)>, on: bool| {
            v.clear();
            if on {
                v.reserve(springs);
            }
        };
        self.keep = keep;
        self.recs.clear();
        if keep {
            self.recs.reserve(contacts);
        }
        self.bad = None;
        reset_springs(&mut self.hist.tangential, tangential);
        reset_springs(&mut self.hist.rolling, rolling);
        self.hist.warm.clear();
        self.separations.axes.clear();
        self.separations.budgets.clear();
        self.tally.reset(contacts, walls);
        self.stats = Default::default();
    }

    /// The spare room of the tally cut back where it is far above what this pass used
    /// (`buffers::trim`), and the history run's to what the next pass reserves (`fit`).
    pub fn trim(&mut self) {
        self.tally.trim();
        self.hist.fit();
    }
}

/// The factor on each of a pair's `n_sub` sub-contacts: 1 / n_sub under the advanced MS rule
/// for a pair with a cluster, else 1 (also read by the stability limit, `stability.rs`).
pub(crate) fn ms_scale(w: &World, ms_pair: bool, n_sub: usize) -> f64 {
    if ms_pair && w.settings.ms_rule == MsRule::Advanced && n_sub > 1 {
        1.0 / n_sub as f64
    } else {
        1.0
    }
}

/// Forces for the sub-contacts of one pair (particle a with particle b or a wall); b is seen at
/// its periodic image `pos[b] + shift` (zero for walls and pairs inside the domain).
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_forces<T: TangentialModel, R: RollingModel, const ROT: bool>(
    w: &World,
    old: &mut HistoryCursors<'_>,
    rolling: &R,
    subs: &mut Vec<Sub>,
    ms_pair: bool,
    shift: &Vec3,
    out: &mut Out,
) {
    let scale = ms_scale(w, ms_pair, subs.len());
    let p = &w.particles;
    for s in subs.drain(..) {
        {
            let i = s.key.a as usize;
            let g = &s.geom;
            let ra = g.point - p.pos[i];
            let wall = s.key.is_wall();
            let j = s.key.b as usize;
            let (mat_b, m_b) = if wall {
                (w.walls[s.key.wall_index()].material, f64::INFINITY)
            } else {
                (p.material[j], p.mass[j])
            };
            let rb = if wall {
                Vec3::zeros()
            } else {
                g.point - (p.pos[j] + shift)
            };
            let mut v_a = p.vel[i];
            let mut v_b = if wall {
                w.walls[s.key.wall_index()].velocity_at(&g.point)
            } else {
                p.vel[j]
            };
            if ROT {
                v_a += p.omega[i].cross(&ra);
                if !wall {
                    v_b += p.omega[j].cross(&rb);
                }
            }
            let params = w.materials.params(p.material[i] as usize, mat_b as usize);
            let m_eff = reduced(p.mass[i], m_b);
            let v_rel = v_b - v_a;
            let n = g.normal;
            let v_n = v_rel.dot(&n);
            let nf = hertz_normal(params, g.overlap, g.effective_radius(), m_eff, v_n);
            let mut force = n * nf.magnitude;
            let mut spring = Vec3::zeros();
            if T::HISTORY {
                if let Some(prev) = old.tangential.find(&s.key) {
                    spring = rotate_history(&prev, &n);
                }
            }
            let v_t = v_rel - n * v_n;
            force += T::force(params, &nf, m_eff, &v_t, w.spring_dt, &mut spring);
            if T::HISTORY {
                out.hist.tangential.push((s.key, spring));
            }
            if s.newton {
                out.hist.warm.push((s.key, s.warm));
            }
            let mut couple = Vec3::zeros();
            if R::ON && ROT {
                let om_b = if wall { Vec3::zeros() } else { p.omega[j] };
                let om = p.omega[i] - om_b;
                let omega_r = om - n * om.dot(&n);
                // Equivalent inertia of the relative rotation about the contact point.
                let ia = p.inertia[i].max() + p.mass[i] * ra.norm_squared();
                let inertia = if wall {
                    ia
                } else {
                    reduced(ia, p.inertia[j].max() + p.mass[j] * rb.norm_squared())
                };
                let mut rs = Vec3::zeros();
                if R::HISTORY {
                    if let Some(prev) = old.rolling.find(&s.key) {
                        rs = rotate_history(&prev, &n);
                    }
                }
                let ctx = RollingCtx {
                    p: params,
                    nf: &nf,
                    r_r: g.effective_radius(),
                    omega_r,
                    inertia,
                    dt: w.spring_dt,
                };
                couple = rolling.torque(&ctx, &mut rs);
                if R::HISTORY {
                    out.hist.rolling.push((s.key, rs));
                }
            }
            let (force, couple) = (force * scale, couple * scale);
            if out.bad.is_none()
                && !(force.iter().all(|x| x.is_finite()) && couple.iter().all(|x| x.is_finite()))
            {
                out.bad = Some(s.key);
            }
            out.tally
                .push(&s.key, &g.point, &ra, &rb, &force, &couple, ROT);
            if out.keep {
                out.recs.push(ContactRecord {
                    key: s.key,
                    geom: s.geom,
                    force,
                    couple,
                    iterations: s.iterations,
                    fallback: s.fallback,
                    newton: s.newton,
                });
            }
        }
    }
}
