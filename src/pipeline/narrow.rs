//! A candidate pair of the world handed to the dispatcher, then to the force kernel: each
//! particle read from the world's arrays as a [`Posed`] shape (with the contact pass's rotation
//! matrices and cluster centres), and the pair's history read through the pass's cursors.

use super::history::{Cursor, HistoryCursors};
use super::pair_forces::pair_forces;
use super::task_output::Out;
use crate::contact::body::Posed;
use crate::contact::contact_convex_convex::WarmStart;
use crate::contact::dispatch::{pair_contacts, wall_contacts, PairHistory, Warm};
use crate::contact::key::{ContactKey, WALL_FLAG};
use crate::contact::midway::ContactMethod;
use crate::contact::separation::SepOut;
use crate::contact::sub_contact::Sub;
use crate::force::normal_model::NormalModel;
use crate::force::rolling_model::RollingModel;
use crate::force::tangential_model::TangentialModel;
use crate::math::{Mat3, Vec3};
use crate::shape::Shape;
use crate::world::settings::StepStats;
use crate::world::world::{ShapeEntry, World};

/// Particle i of a world as the dispatcher sees it: its arrays' entries, with the contact
/// pass's rotation matrix and, for a multi-sphere, its world sub-sphere centres, where the pass
/// made them.
#[derive(Clone, Copy)]
pub(crate) struct Particle<'a> {
    pub w: &'a World,
    pub i: usize,
}

impl<'a> Particle<'a> {
    #[inline(always)]
    fn entry(&self) -> &'a ShapeEntry {
        &self.w.shapes[self.w.particles.shape[self.i] as usize]
    }
}

impl<'a> Posed<'a> for Particle<'a> {
    #[inline(always)]
    fn shape(&self) -> &'a Shape {
        &self.entry().shape
    }
    #[inline(always)]
    fn pos(&self) -> &'a Vec3 {
        &self.w.particles.pos[self.i]
    }
    #[inline(always)]
    fn rot(&self) -> Mat3 {
        match self.w.spare.rots.get(self.i) {
            Some(r) => *r,
            None => *self.w.particles.quat[self.i].to_rotation_matrix().matrix(),
        }
    }
    #[inline(always)]
    fn ms_world(&self) -> Option<&'a [Vec3]> {
        let sp = &self.w.spare;
        match sp.ms_at.get(self.i..self.i + 2) {
            Some(&[a, b]) => Some(&sp.ms_world[a as usize..b as usize]),
            _ => None,
        }
    }
    #[inline(always)]
    fn bounding_radius(&self) -> f64 {
        self.entry().bounding_radius
    }
    #[inline(always)]
    fn equivalent_radius(&self) -> f64 {
        self.entry().equivalent_radius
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
    /// B is seen at its image `pos[j] + shift`.
    shift: Vec3,
}

impl PairHistory for PassHistory<'_, '_, '_> {
    #[inline(always)]
    fn warm(&mut self, key: &ContactKey) -> Option<Warm> {
        let ws = self.warm.find(key)?;
        let last = ws.x_body_a;
        let mut start = ws;
        if let ContactMethod::Tracked { .. } = self.w.settings.midway.method {
            let x = if let Some(dx) = ws.last_step() {
                // The last point moved on by its own last move (where it is pinned along the
                // surfaces, see `contact_convex_convex`): its motion in A's frame to second
                // order in dt. λ starts at its last value (extrapolated, it saved 0.4 % more
                // instructions, for 4 more bytes a warm start).
                last + dx
            } else {
                // Else, and on a contact's first persisting step: last step's point rides
                // with A; the midway point of two bodies moves with about half of B's motion
                // relative to A. At the force evaluation the velocities are the half-step
                // ones that made this step's drift, so that motion is v_rel(x) dt.
                let p = &self.w.particles;
                let (i, j) = (self.i, self.j);
                let (pa, ra) = (p.pos[i], Particle { w: self.w, i }.rot());
                let xw = pa + ra * last;
                let pb = p.pos[j] + self.shift;
                let v_rel = p.vel[j] + p.omega[j].cross(&(xw - pb))
                    - p.vel[i]
                    - p.omega[i].cross(&(xw - pa));
                last + ra.tr_mul(&(v_rel * (0.5 * self.w.dt())))
            };
            if x.iter().all(|v| v.is_finite()) {
                start.x_body_a = x;
            }
        }
        Some(Warm { start, last })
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
        let odo = &self.w.odometer.reading;
        match (odo.get(self.i), odo.get(self.j)) {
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
        shift: *shift,
    };
    let (a, b) = (Particle { w, i }, Particle { w, i: j });
    let ids = (i as u32, j as u32);
    pair_contacts(&a, &b, shift, ids, &w.settings, &mut hist, out, st, seps);
}

/// Particle–wall geometry.
pub(crate) fn wall_geometry(w: &World, i: usize, wi: usize, out: &mut Vec<Sub>) {
    let wall = &w.walls[wi];
    let ids = (i as u32, WALL_FLAG | wi as u32);
    wall_contacts(&Particle { w, i }, wall, ids, &w.settings.curvature, out);
}

pub(crate) fn is_ms(w: &World, i: usize) -> bool {
    matches!(
        w.shapes[w.particles.shape[i] as usize].shape,
        Shape::MultiSphere(_)
    )
}

/// All (sub-)contacts and forces of the candidate pair i < j, appended to `out`. Inlined into
/// the contact pass's loop: most candidates end at the bounding-sphere test.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn particle_pair<
    N: NormalModel,
    T: TangentialModel,
    R: RollingModel,
    const ROT: bool,
>(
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
    pair_forces::<N, T, R, ROT>(w, hist, rolling, subs, ms, &shift, out);
}

/// All contacts and forces of particle i with wall `wall`, appended to `out` in key order.
pub(crate) fn particle_wall<
    N: NormalModel,
    T: TangentialModel,
    R: RollingModel,
    const ROT: bool,
>(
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
    pair_forces::<N, T, R, ROT>(w, hist, rolling, subs, is_ms(w, i), &Vec3::zeros(), out);
}
