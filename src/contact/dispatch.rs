//! The dispatcher: the one place where two shapes meet. A particle pair or a particle–wall
//! pair becomes its (sub-)contacts by the shapes' kinds (sphere, SQ, multi-sphere; each wall
//! kind), from the shapes and poses alone ([`Posed`]): sphere pairs in closed form, convex
//! pairs by the midway solve (`contact_convex_convex`), clusters sub-sphere by sub-sphere
//! (`contact_ms_ms`), walls by `contact_gauge_wall` and `contact_ball_plane`. What a pair
//! carries between evaluations (warm starts, separating axes) comes from the caller
//! ([`PairHistory`]).

use super::body::{ms_centre, within, Body, Posed};
use super::contact_ball_ball::contact_ball_ball;
use super::contact_ball_plane::contact_ball_plane;
use super::contact_convex_convex::{contact_convex_convex, WarmStart};
use super::contact_gauge_wall::gauge_wall;
use super::contact_ms_ms::{ms_ms_subs, Cluster};
use super::convex::{BallPose, ConvexGauge, SqPose};
use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use super::key::ContactKey;
use super::separation::{axis_from_solve, gap_along, SepOut};
use super::sub_contact::{ball_sub, Sub};
use crate::apparatus::wall::{Wall, WallKind};
use crate::math::{Mat3, Vec3};
use crate::shape::{obb_separation, Obb, Shape};
use crate::world::settings::{ContactSettings, StepStats};

/// What the dispatcher asks of the caller about a pair's last evaluation.
pub(crate) trait PairHistory {
    /// The warm start of the midway solve that sub-contact `key` left, moved on to this
    /// evaluation's start point.
    fn warm(&mut self, key: &ContactKey) -> Option<Warm>;
    /// The separating axis cached for the SQ–SQ pair `key`, with its budget where the budgets
    /// hold (see `separation.rs`).
    fn separation(&mut self, key: &ContactKey) -> Option<(Vec3, Option<f64>)>;
    /// The sum of the two particles' odometer readings (see `separation.rs`); ∞ without
    /// odometers.
    fn drift(&self) -> f64;
}

/// A persisting contact's warm start as the caller hands it on: this evaluation's start point
/// and λ, and the point the contact left last step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Warm {
    pub start: WarmStart,
    pub last: Vec3,
}

#[allow(clippy::too_many_arguments)]
fn convex_sub<A: ConvexGauge, B: ConvexGauge>(
    settings: &ContactSettings,
    warm: Option<Warm>,
    key: ContactKey,
    a: &A,
    b: &B,
    frame_a: (&Vec3, &Mat3),
    r_eq: (f64, f64),
    out: &mut Vec<Sub>,
    stats: &mut StepStats,
) -> Option<WarmStart> {
    let mut c = contact_convex_convex(
        a,
        b,
        frame_a,
        warm.as_ref().map(|w| &w.start),
        &settings.midway,
        &settings.curvature,
        r_eq.0,
        r_eq.1,
    );
    stats.newton_solves += 1;
    stats.newton_iterations += c.iterations as usize;
    stats.newton_max_iterations = stats.newton_max_iterations.max(c.iterations);
    if c.fallback {
        stats.newton_fallbacks += 1;
    }
    stats.tracked_short_paths += usize::from(c.short_path);
    // The new point keeps its move from the one the contact left last step: the next start.
    if let (Some(w), true) = (&warm, c.pinned) {
        c.warm = c.warm.moved_from(&w.last);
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

/// The (sub-)contacts of particle A with particle B seen at its image `b.pos + shift`, keyed
/// `ids` = (A, B): the dispatch on the two shapes. SQ–SQ pairs proven apart leave their
/// separating axis in `seps`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn pair_contacts<'a>(
    a: &impl Posed<'a>,
    b: &impl Posed<'a>,
    shift: &Vec3,
    ids: (u32, u32),
    settings: &ContactSettings,
    old: &mut impl PairHistory,
    out: &mut Vec<Sub>,
    st: &mut StepStats,
    seps: Option<&mut SepOut>,
) {
    // Sphere–sphere, the baseline's only pair: straight from the poses (building the two
    // `Body` values cost two 136-byte copies a contact).
    if let (Shape::Sphere(sa), Shape::Sphere(sb)) = (a.shape(), b.shape()) {
        let key = ContactKey {
            a: ids.0,
            b: ids.1,
            sub_a: 0,
            sub_b: 0,
        };
        let g = contact_ball_ball(a.pos(), sa.radius, &(b.pos() + shift), sb.radius);
        return ball_sub(key, g, out);
    }
    let key = |sa: usize, sb: usize| ContactKey {
        a: ids.0,
        b: ids.1,
        sub_a: sa as u32,
        sub_b: sb as u32,
    };
    // SQ–SQ: the pair's memory first. A contact of the last step goes straight to its
    // warm-started solve: the tests below only prove pairs apart, and a touching pair of the
    // last step almost never is (the solve finds it if so). A budget that still holds proves
    // the pair apart with a few flops and no pose: most of a bed's SQ candidates end here,
    // before the two bodies are built.
    let mut sq_memory = None;
    if let (Shape::Superquadric(sa), Shape::Superquadric(sb)) = (a.shape(), b.shape()) {
        let k = key(0, 0);
        let warm = old.warm(&k);
        // The two odometer readings (see separation.rs), when this evaluation has them.
        let drift = old.drift();
        let cached = if settings.separation_cache && warm.is_none() {
            old.separation(&k)
        } else {
            None
        };
        if let Some((u, Some(bud))) = cached {
            // The margin covers the rounding of sums of long odometer readings.
            let margin = 1e-12 * (sa.bounding_radius() + sb.bounding_radius()) + 1e-14 * drift;
            if bud - drift > margin {
                if let Some(s) = seps {
                    s.push(k, u, bud);
                }
                st.separation_budget_skips += 1;
                return;
            }
        }
        sq_memory = Some((warm, drift, cached));
    }
    let (bi, bj) = (a.body(&Vec3::zeros()), b.body(shift));
    let req_i = a.equivalent_radius();
    let req_j = b.equivalent_radius();
    let world_ball = |world, centres, radii: &[f64], pos, rot, s: usize| BallPose {
        centre: ms_centre(world, centres, pos, rot, s),
        radius: radii[s],
    };
    match (&bi, &bj) {
        (Body::Ball(_), Body::Ball(_)) => unreachable!("sphere pairs are handled above"),
        (Body::Sq(a), Body::Sq(b)) => {
            let k = key(0, 0);
            let Some((warm, drift, cached)) = sq_memory else {
                unreachable!("SQ pairs read their memory above")
            };
            let cache = settings.separation_cache;
            let budget = |gap: f64| {
                if drift.is_finite() {
                    gap + drift
                } else {
                    f64::NEG_INFINITY
                }
            };
            let mut seps = seps;
            // Then, cheapest first: the OBB test, the cached axis and the line of centres
            // (support values). Each is a proof, so the contacts found do not depend on the
            // order; the axis each proof finds is kept.
            if warm.is_none() {
                if let Some((u, g)) = obb_separation(&sq_obb(a), &sq_obb(b)) {
                    if let (true, Some(s)) = (cache && g.is_finite(), seps.as_deref_mut()) {
                        s.push(k, u, budget(g));
                    }
                    return;
                }
            }
            if let Some((u, _)) = cached {
                st.separation_support_tests += 1;
                if let Some(g) = gap_along(a, b, &u) {
                    if let Some(s) = seps {
                        s.push(k, u, budget(g));
                    }
                    return;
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
            let apart = convex_sub(
                settings,
                warm,
                k,
                a,
                b,
                (&a.pos, &a.rot),
                (req_i, req_j),
                out,
                st,
            );
            if let (true, Some(warm), Some(s)) = (cache, apart, seps) {
                if let Some((u, g)) = axis_from_solve(a, b, &warm) {
                    s.push(k, u, budget(g));
                }
            }
        }
        (Body::Ball(a), Body::Sq(b)) => {
            let frame = Mat3::identity();
            convex_sub(
                settings,
                old.warm(&key(0, 0)),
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
                settings,
                old.warm(&key(0, 0)),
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
            ms_ms_subs(
                &Cluster {
                    centres,
                    radii,
                    pos: *pos,
                    rot: *rot,
                    bounding_radius: a.bounding_radius(),
                    world: *world,
                },
                &Cluster {
                    centres: c2,
                    radii: r2,
                    pos: *p2,
                    rot: *q2,
                    bounding_radius: b.bounding_radius(),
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
            let (ro, co) = (b.bounding_radius(), b.pos() + shift);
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
                            settings,
                            old.warm(&key(s, 0)),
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
            let (ro, co) = (a.bounding_radius(), *a.pos());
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
                            settings,
                            old.warm(&key(0, t)),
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

/// The (sub-)contacts of particle A with `wall`, keyed `ids` = (A, wall key): the dispatch on
/// the particle's shape and the wall's kind.
#[inline(always)]
pub(crate) fn wall_contacts<'a>(
    a: &impl Posed<'a>,
    wall: &Wall,
    ids: (u32, u32),
    rule: &CurvatureRule,
    out: &mut Vec<Sub>,
) {
    let key = |s: usize, sb: u32| ContactKey {
        a: ids.0,
        b: ids.1,
        sub_a: s as u32,
        sub_b: sb,
    };
    let req = a.equivalent_radius();
    let mut found = Vec::new();
    let emit = |s: usize, found: &mut Vec<(u32, ContactGeometry)>, out: &mut Vec<Sub>| {
        for (sb, g) in found.drain(..) {
            ball_sub(key(s, sb), Some(g), out);
        }
    };
    match a.body(&Vec3::zeros()) {
        Body::Ball(b) => {
            match &wall.kind {
                // The analytic plane keeps parry's half-space query for spheres.
                WallKind::Plane { shape, .. } => {
                    ball_sub(
                        key(0, 0),
                        contact_ball_plane(&b.centre, b.radius, &wall.pose, shape),
                        out,
                    );
                }
                _ => {
                    gauge_wall(wall, &b, rule, req, &mut found);
                    emit(0, &mut found, out);
                }
            }
        }
        Body::Sq(sq) => {
            gauge_wall(wall, &sq, rule, req, &mut found);
            emit(0, &mut found, out);
        }
        Body::Ms {
            centres,
            radii,
            pos,
            rot,
            world,
        } => {
            for (s, &radius) in radii.iter().enumerate() {
                let ball = BallPose {
                    centre: ms_centre(world, centres, &pos, &rot, s),
                    radius,
                };
                if !wall.may_touch(&ball.centre, ball.radius) {
                    continue;
                }
                match &wall.kind {
                    WallKind::Plane { shape, .. } => ball_sub(
                        key(s, 0),
                        contact_ball_plane(&ball.centre, ball.radius, &wall.pose, shape),
                        out,
                    ),
                    _ => {
                        gauge_wall(wall, &ball, rule, req, &mut found);
                        emit(s, &mut found, out);
                    }
                }
            }
        }
    }
}
