//! The force kernel: the forces of one pair's (sub-)contacts, specialised per effect set.
//! `NormalModel`, `TangentialModel`, `RollingModel` (`force::normal_model`,
//! `force::tangential_model`, `force::rolling_model`) and the const `ROT` (rotation on) are
//! compile-time parameters: every combination is its own monomorphised loop, with no
//! per-contact branch for a disabled effect, no history for a model without one, and no
//! angular-velocity or torque work when rotation is off.

use super::history::HistoryCursors;
use super::task_output::Out;
use crate::contact::sub_contact::Sub;
use crate::force::mindlin::rotate_history;
use crate::force::ms_rule::ms_scale;
use crate::force::normal_model::NormalModel;
use crate::force::reduced::reduced;
use crate::force::rolling_model::{RollingCtx, RollingModel};
use crate::force::tangential_model::TangentialModel;
use crate::math::Vec3;
use crate::world::contact_record::ContactRecord;
use crate::world::world::World;

/// Forces for the sub-contacts of one pair (particle a with particle b or a wall); b is seen at
/// its periodic image `pos[b] + shift` (zero for walls and pairs inside the domain).
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_forces<N: NormalModel, T: TangentialModel, R: RollingModel, const ROT: bool>(
    w: &World,
    old: &mut HistoryCursors<'_>,
    rolling: &R,
    subs: &mut Vec<Sub>,
    ms_pair: bool,
    shift: &Vec3,
    out: &mut Out,
) {
    let scale = ms_scale(w.settings.ms_rule, ms_pair, subs.len());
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
            let nf = N::force(params, g.overlap, g.effective_radius(), m_eff, v_n);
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
                    omega: om,
                    omega_r,
                    normal: n,
                    overlap: g.overlap,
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
