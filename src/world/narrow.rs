//! Narrow phase: turns a candidate pair into its (sub-)contacts with forces, dispatching on the
//! two shapes. One function per pair family; each contact looks up its history by key in the
//! previous step's sorted history lists.

use super::contacts::ContactKey;
use super::history::{Cursor, HistoryCursors};
use super::kernel::{pair_forces, Out, RollingModel, Sub, TangentialModel};
use super::narrow_ms::{ms_ms_subs, Cluster};
use super::narrow_sep::{axis_from_solve, gap_along, SepOut};
use super::settings::StepStats;
use super::World;
use crate::contact::{
    contact_ball_ball, contact_convex_convex, BallPose, ContactGeometry, ConvexGauge, SqPose,
    WarmStart,
};
use crate::math::{Mat3, Vec3};
use crate::shape::{obb_overlap, Obb, Shape};

/// A particle as the narrow phase sees it.
pub(super) enum Body<'a> {
    Ball(BallPose),
    Sq(SqPose<'a>),
    Ms {
        centres: &'a [Vec3],
        radii: &'a [f64],
        pos: Vec3,
        rot: Mat3,
        /// The contact pass's world centres (`StepBuffers::ms_world`), where they apply.
        world: Option<&'a [Vec3]>,
    },
}

/// Whether `x + shift` is bit for bit `x + 0`, as the contact pass's cached centres were made:
/// a zero shift, whose sign matters only to a coordinate that is −0 itself (a periodic
/// `shift` is −0 along an axis where the pair lies within half a period in the + direction).
#[inline(always)]
fn unshifted(x: &Vec3, shift: &Vec3) -> bool {
    x.iter()
        .zip(shift.iter())
        .all(|(x, s)| *s == 0.0 && (s.to_bits() == 0 || x.to_bits() != (-0.0f64).to_bits()))
}

/// Sub-sphere `s` of a multi-sphere at `pos`, `rot` in world coordinates: the contact pass's
/// cached centre where there is one (the same arithmetic, done once a step), else made here.
#[inline(always)]
pub(super) fn ms_centre(
    world: Option<&[Vec3]>,
    centres: &[Vec3],
    pos: &Vec3,
    rot: &Mat3,
    s: usize,
) -> Vec3 {
    match world {
        Some(w) => w[s],
        None => pos + rot * centres[s],
    }
}

/// `|d| < reach`, exactly as `d.norm() < reach` decides it, with the square root taken only in
/// a thin shell about the bound (relative width 1e-12, far above rounding) where comparing
/// squares could decide otherwise.
#[inline(always)]
pub(super) fn within(d: &Vec3, reach: f64) -> bool {
    let (n2, r2) = (d.norm_squared(), reach * reach);
    n2 < r2 * (1.0 - 1e-12) || (n2 < r2 * (1.0 + 1e-12) && n2.sqrt() < reach)
}

pub(super) fn body<'a>(w: &'a World, i: usize) -> Body<'a> {
    body_at(w, i, &Vec3::zeros())
}

/// Particle i seen at `pos[i] + shift` (a periodic image).
pub(super) fn body_at<'a>(w: &'a World, i: usize, shift: &Vec3) -> Body<'a> {
    let p = &w.particles;
    let pos = p.pos[i] + shift;
    // The contact pass's rotation matrices, outside it made here.
    let rot = || match w.spare.rots.get(i) {
        Some(r) => *r,
        None => *p.quat[i].to_rotation_matrix().matrix(),
    };
    match &w.shapes[p.shape[i] as usize].shape {
        Shape::Sphere(s) => Body::Ball(BallPose {
            centre: pos,
            radius: s.radius,
        }),
        Shape::Superquadric(sq) => Body::Sq(SqPose {
            shape: sq,
            pos,
            rot: rot(),
        }),
        Shape::MultiSphere(ms) => Body::Ms {
            centres: &ms.centres,
            radii: &ms.radii,
            pos,
            rot: rot(),
            // The cache holds the particle itself, not a periodic image of it.
            world: match w.spare.ms_at.get(i..i + 2) {
                Some(&[a, b]) if unshifted(&p.pos[i], shift) => {
                    Some(&w.spare.ms_world[a as usize..b as usize])
                }
                _ => None,
            },
        },
    }
}

pub(super) fn ball_sub(key: ContactKey, g: Option<ContactGeometry>, out: &mut Vec<Sub>) {
    if let Some(geom) = g {
        out.push(Sub {
            key,
            geom,
            warm: WarmStart::default(),
            iterations: 0,
            fallback: false,
            newton: false,
        });
    }
}

#[allow(clippy::too_many_arguments)]
fn convex_sub<A: ConvexGauge, B: ConvexGauge>(
    w: &World,
    warm: Option<WarmStart>,
    key: ContactKey,
    a: &A,
    b: &B,
    frame_a: (&Vec3, &Mat3),
    r_eq: (f64, f64),
    out: &mut Vec<Sub>,
    stats: &mut StepStats,
) -> Option<WarmStart> {
    let c = contact_convex_convex(
        a,
        b,
        frame_a,
        warm.as_ref(),
        &w.settings.midway,
        &w.settings.curvature,
        r_eq.0,
        r_eq.1,
    );
    stats.newton_solves += 1;
    stats.newton_iterations += c.iterations as usize;
    stats.newton_max_iterations = stats.newton_max_iterations.max(c.iterations);
    if c.fallback {
        stats.newton_fallbacks += 1;
    }
    let Some(geom) = c.geometry else {
        return Some(c.warm);
    };
    out.push(Sub {
        key,
        geom,
        warm: c.warm,
        iterations: c.iterations,
        fallback: c.fallback,
        newton: true,
    });
    None
}

/// Exact support test along the line of centres: if the two support half-widths along it do not
/// reach each other the bodies are apart (no Newton solve needed). Cheap next to the solve, and
/// it removes most near-but-separated pairs of a packed bed.
fn gap_on_centre_line(a: &SqPose, b: &SqPose) -> Option<(Vec3, f64)> {
    let u = (b.pos - a.pos).try_normalize(0.0)?;
    gap_along(a, b, &u).map(|g| (u, g))
}

fn sq_obb(sq: &SqPose) -> Obb {
    Obb {
        centre: sq.pos,
        rot: sq.rot,
        half: sq.shape.half,
    }
}

/// Particle–particle geometry for i < j, with j seen at its image `pos[j] + shift`; SQ–SQ pairs
/// proven apart leave their separating axis in `seps`.
#[allow(clippy::too_many_arguments)]
pub(super) fn pair_geometry(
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
    // Sphere–sphere, the baseline's only pair: straight from the arrays (building the two
    // `Body` values cost two 136-byte copies a contact).
    let p = &w.particles;
    if let (Shape::Sphere(a), Shape::Sphere(b)) = (
        &w.shapes[p.shape[i] as usize].shape,
        &w.shapes[p.shape[j] as usize].shape,
    ) {
        let key = ContactKey {
            a: i as u32,
            b: j as u32,
            sub_a: 0,
            sub_b: 0,
        };
        let g = contact_ball_ball(&p.pos[i], a.radius, &(p.pos[j] + shift), b.radius);
        return ball_sub(key, g, out);
    }
    let (bi, bj) = (body(w, i), body_at(w, j, shift));
    let req_i = w.shapes[w.particles.shape[i] as usize].equivalent_radius;
    let req_j = w.shapes[w.particles.shape[j] as usize].equivalent_radius;
    let key = |sa: usize, sb: usize| ContactKey {
        a: i as u32,
        b: j as u32,
        sub_a: sa as u32,
        sub_b: sb as u32,
    };
    let world_ball = |world, centres, radii: &[f64], pos, rot, s: usize| BallPose {
        centre: ms_centre(world, centres, pos, rot, s),
        radius: radii[s],
    };
    match (&bi, &bj) {
        (Body::Ball(_), Body::Ball(_)) => unreachable!("sphere pairs are handled above"),
        (Body::Sq(a), Body::Sq(b)) => {
            let k = key(0, 0);
            // A contact of the last step goes straight to its warm-started solve: the tests
            // below only prove pairs apart, and a touching pair of the last step almost never
            // is (the solve finds it if so).
            let warm = old.find(&k);
            if warm.is_none() && !obb_overlap(&sq_obb(a), &sq_obb(b)) {
                return;
            }
            let cache = w.settings.separation_cache;
            // The two drifts (see narrow_sep.rs), when this evaluation has them.
            let drift = match (w.drift.get(i), w.drift.get(j)) {
                (Some(di), Some(dj)) => di + dj,
                _ => f64::INFINITY,
            };
            let budget = |gap: f64| gap - drift; // −∞ without drifts
            let mut seps = seps;
            if cache && warm.is_none() {
                if let Some(e) = cached.find_index(&k) {
                    let u = w.separations[e].1;
                    if w.budgets_valid {
                        let bud = w.separation_budgets[e];
                        if bud - drift
                            > 1e-12 * (a.shape.bounding_radius() + b.shape.bounding_radius())
                        {
                            if let Some(s) = seps {
                                s.push(k, u, bud);
                            }
                            st.separation_budget_skips += 1;
                            return;
                        }
                    }
                    st.separation_support_tests += 1;
                    if let Some(g) = gap_along(a, b, &u) {
                        if let Some(s) = seps {
                            s.push(k, u, budget(g));
                        }
                        return;
                    }
                }
            }
            if warm.is_none() {
                st.separation_support_tests += 1;
                if let Some((u, g)) = gap_on_centre_line(a, b) {
                    if let (true, Some(s)) = (cache, seps.as_deref_mut()) {
                        s.push(k, u, budget(g));
                    }
                    return;
                }
            }
            let apart = convex_sub(w, warm, k, a, b, (&a.pos, &a.rot), (req_i, req_j), out, st);
            if let (true, Some(warm), Some(s)) = (cache, apart, seps) {
                if let Some((u, g)) = axis_from_solve(a, b, &warm) {
                    s.push(k, u, budget(g));
                }
            }
        }
        (Body::Ball(a), Body::Sq(b)) => {
            let frame = Mat3::identity();
            convex_sub(
                w,
                old.find(&key(0, 0)),
                key(0, 0),
                a,
                b,
                (&a.centre, &frame),
                (req_i, req_j),
                out,
                st,
            );
        }
        (Body::Sq(a), Body::Ball(b)) => {
            convex_sub(
                w,
                old.find(&key(0, 0)),
                key(0, 0),
                a,
                b,
                (&a.pos, &a.rot),
                (req_i, req_j),
                out,
                st,
            );
        }
        (
            Body::Ms {
                centres,
                radii,
                pos,
                rot,
                world,
            },
            Body::Ms {
                centres: c2,
                radii: r2,
                pos: p2,
                rot: q2,
                world: w2,
            },
        ) => {
            let bounding = |k: usize| w.shapes[w.particles.shape[k] as usize].bounding_radius;
            ms_ms_subs(
                &Cluster {
                    centres,
                    radii,
                    pos: *pos,
                    rot: *rot,
                    bounding_radius: bounding(i),
                    world: *world,
                },
                &Cluster {
                    centres: c2,
                    radii: r2,
                    pos: *p2,
                    rot: *q2,
                    bounding_radius: bounding(j),
                    world: *w2,
                },
                key,
                out,
            );
        }
        (
            Body::Ms {
                centres,
                radii,
                pos,
                rot,
                world,
            },
            other,
        ) => {
            let (ro, co) = (
                w.shapes[w.particles.shape[j] as usize].bounding_radius,
                w.particles.pos[j] + shift,
            );
            for s in 0..centres.len() {
                let ba = world_ball(*world, centres, radii, pos, rot, s);
                if !within(&(ba.centre - co), ba.radius + ro) {
                    continue;
                }
                match other {
                    Body::Ball(b) => ball_sub(
                        key(s, 0),
                        contact_ball_ball(&ba.centre, ba.radius, &b.centre, b.radius),
                        out,
                    ),
                    Body::Sq(b) => {
                        convex_sub(
                            w,
                            old.find(&key(s, 0)),
                            key(s, 0),
                            &ba,
                            b,
                            (&ba.centre, rot),
                            (req_i, req_j),
                            out,
                            st,
                        );
                    }
                    Body::Ms { .. } => unreachable!("MS–MS is handled by the arm above"),
                }
            }
        }
        (
            first,
            Body::Ms {
                centres,
                radii,
                pos,
                rot,
                world,
            },
        ) => {
            let (ro, co) = (
                w.shapes[w.particles.shape[i] as usize].bounding_radius,
                w.particles.pos[i],
            );
            for t in 0..centres.len() {
                let bb = world_ball(*world, centres, radii, pos, rot, t);
                if !within(&(bb.centre - co), bb.radius + ro) {
                    continue;
                }
                match first {
                    Body::Ball(a) => ball_sub(
                        key(0, t),
                        contact_ball_ball(&a.centre, a.radius, &bb.centre, bb.radius),
                        out,
                    ),
                    Body::Sq(a) => {
                        convex_sub(
                            w,
                            old.find(&key(0, t)),
                            key(0, t),
                            a,
                            &bb,
                            (&a.pos, &a.rot),
                            (req_i, req_j),
                            out,
                            st,
                        );
                    }
                    Body::Ms { .. } => unreachable!("MS–MS is handled by the arm above"),
                }
            }
        }
    }
}

pub(super) fn is_ms(w: &World, i: usize) -> bool {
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
