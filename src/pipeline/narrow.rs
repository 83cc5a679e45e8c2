//! A candidate pair of the world handed to the dispatcher, then to the force kernel: each
//! particle made a [`Posed`] from the world's arrays (with the contact pass's rotation matrices
//! and cluster centres), and the pair's history read through the pass's cursors.

use super::history::{Cursor, HistoryCursors};
use super::pair_forces::pair_forces;
use super::task_output::Out;
use crate::contact::body::Posed;
use crate::contact::contact_convex_convex::WarmStart;
use crate::contact::dispatch::{pair_contacts, wall_contacts, PairHistory};
use crate::contact::key::{ContactKey, WALL_FLAG};
use crate::contact::separation::SepOut;
use crate::contact::sub_contact::Sub;
use crate::force::rolling_model::RollingModel;
use crate::force::tangential_model::TangentialModel;
use crate::math::Vec3;
use crate::shape::Shape;
use crate::world::settings::StepStats;
use crate::world::world::World;

/// Particle i as the dispatcher sees it: with the contact pass's rotation matrix and, for a
/// multi-sphere, its world sub-sphere centres, where the pass made them.
pub(crate) fn posed(w: &World, i: usize) -> Posed<'_> {
    let p = &w.particles;
    let se = &w.shapes[p.shape[i] as usize];
    Posed {
        shape: &se.shape,
        pos: p.pos[i],
        quat: &p.quat[i],
        rot: w.spare.rots.get(i),
        ms_world: match (&se.shape, w.spare.ms_at.get(i..i + 2)) {
            (Shape::MultiSphere(_), Some(&[a, b])) => {
                Some(&w.spare.ms_world[a as usize..b as usize])
            }
            _ => None,
        },
        bounding_radius: se.bounding_radius,
        equivalent_radius: se.equivalent_radius,
    }
}

/// The last evaluation's memory of the pair i < j: warm starts and cached separating axes
/// through cursors, the budgets where they hold, the drifts where this evaluation has them.
struct PassHistory<'c, 'x, 'y> {
    w: &'c World,
    warm: &'c mut Cursor<'x, WarmStart>,
    cached: &'c mut Cursor<'y, Vec3>,
    i: usize,
    j: usize,
}

impl PairHistory for PassHistory<'_, '_, '_> {
    #[inline(always)]
    fn warm(&mut self, key: &ContactKey) -> Option<WarmStart> {
        self.warm.find(key)
    }
    #[inline(always)]
    fn separation(&mut self, key: &ContactKey) -> Option<(Vec3, Option<f64>)> {
        let w = self.w;
        let e = self.cached.find_index(key)?;
        let budget = if w.budgets_valid {
            Some(w.separation_budgets[e])
        } else {
            None
        };
        Some((w.separations[e].1, budget))
    }
    #[inline(always)]
    fn drift(&self) -> f64 {
        match (self.w.drift.get(self.i), self.w.drift.get(self.j)) {
            (Some(di), Some(dj)) => di + dj,
            _ => f64::INFINITY,
        }
    }
}

/// Particle–particle geometry for i < j, with j seen at its image `pos[j] + shift`; SQ–SQ pairs
/// proven apart leave their separating axis in `seps`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn pair_geometry(
    w: &World,
    old: &mut Cursor<'_, WarmStart>,
    cached: &mut Cursor<'_, Vec3>,
    i: usize,
    j: usize,
    shift: &Vec3,
    out: &mut Vec<Sub>,
    st: &mut StepStats,
    seps: Option<&mut SepOut>,
) {
    let mut hist = PassHistory {
        w,
        warm: old,
        cached,
        i,
        j,
    };
    let (a, b) = (posed(w, i), posed(w, j));
    let ids = (i as u32, j as u32);
    pair_contacts(&a, &b, shift, ids, &w.settings, &mut hist, out, st, seps);
}

/// Particle–wall geometry.
pub(crate) fn wall_geometry(w: &World, i: usize, wi: usize, out: &mut Vec<Sub>) {
    let wall = &w.walls[wi];
    let ids = (i as u32, WALL_FLAG | wi as u32);
    wall_contacts(&posed(w, i), wall, ids, &w.settings.curvature, out);
}

pub(crate) fn is_ms(w: &World, i: usize) -> bool {
    matches!(
        w.shapes[w.particles.shape[i] as usize].shape,
        Shape::MultiSphere(_)
    )
}

/// All (sub-)contacts and forces of the candidate pair i < j, appended to `out`.
#[allow(clippy::too_many_arguments)]
pub(crate) fn particle_pair<T: TangentialModel, R: RollingModel, const ROT: bool>(
    w: &World,
    hist: &mut HistoryCursors<'_>,
    rolling: &R,
    i: usize,
    j: usize,
    subs: &mut Vec<Sub>,
    out: &mut Out,
) {
    // The neighbour list carries a skin: check the bounding spheres now.
    let p = &w.particles;
    let rr = w.shapes[p.shape[i] as usize].bounding_radius
        + w.shapes[p.shape[j] as usize].bounding_radius;
    let mut d = p.pos[j] - p.pos[i];
    let shift = if w.periodic.any() {
        w.periodic.shift(&d)
    } else {
        Vec3::zeros()
    };
    d += shift;
    if d.norm_squared() >= rr * rr {
        return;
    }
    pair_geometry(
        w,
        &mut hist.warm,
        &mut hist.separations,
        i,
        j,
        &shift,
        subs,
        &mut out.stats,
        Some(&mut out.separations),
    );
    if subs.is_empty() {
        return;
    }
    let ms = is_ms(w, i) || is_ms(w, j);
    pair_forces::<T, R, ROT>(w, hist, rolling, subs, ms, &shift, out);
}

/// All contacts and forces of particle i with wall `wall`, appended to `out` in key order.
pub(crate) fn particle_wall<T: TangentialModel, R: RollingModel, const ROT: bool>(
    w: &World,
    hist: &mut HistoryCursors<'_>,
    rolling: &R,
    i: usize,
    wall: usize,
    subs: &mut Vec<Sub>,
    out: &mut Out,
) {
    wall_geometry(w, i, wall, subs);
    if subs.is_empty() {
        return;
    }
    subs.sort_by_key(|s| s.key);
    pair_forces::<T, R, ROT>(w, hist, rolling, subs, is_ms(w, i), &Vec3::zeros(), out);
}
