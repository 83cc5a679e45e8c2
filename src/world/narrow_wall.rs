//! Narrow phase, particle–wall: every wall kind against spheres, SQs and MS sub-spheres.
//! Body A = the particle (or sub-sphere `sub_a`), body B = the wall; `sub_b` tells apart the
//! several contacts a particle can have with one wall (box face, frustum side / cap, mesh patch).

use super::contacts::{ContactKey, WALL_FLAG};
use super::history::HistoryCursors;
use super::kernel::{pair_forces, Out, RollingModel, Sub, TangentialModel};
use super::mesh_contacts::mesh_contacts;
use super::narrow::{ball_sub, body, is_ms, ms_centre, Body};
use super::wall::{Wall, WallKind};
use super::World;
use crate::contact::{
    contact_ball_plane, contact_gauge_frustum, contact_gauge_polygon, support_plane_contact,
    BallPose, ContactGeometry, CurvatureRule, SupportGauge,
};
use crate::math::{Point3, Vec3};

/// The six faces of the box [−h, h] in the world: (a point, the unit outward normal).
fn box_faces(wall: &Wall, half: &Vec3) -> [(Vec3, Vec3); 6] {
    let mut out = [(Vec3::zeros(), Vec3::zeros()); 6];
    for k in 0..3 {
        for (s, sign) in [(0, 1.0), (1, -1.0)] {
            let mut e = Vec3::zeros();
            e[k] = sign;
            let p = wall.pose.transform_point(&Point3::from(e * half[k])).coords;
            out[2 * k + s] = (p, wall.pose.rotation * e);
        }
    }
    out
}

/// The four corners of face `f` of the box (see `box_faces`), in the world.
fn box_face_corners(wall: &Wall, half: &Vec3, f: usize) -> [Vec3; 4] {
    let k = f / 2;
    let sign = if f % 2 == 0 { 1.0 } else { -1.0 };
    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
    let corner = |a: f64, b: f64| {
        let mut x = Vec3::zeros();
        x[k] = sign * half[k];
        x[i] = a * half[i];
        x[j] = b * half[j];
        wall.pose.transform_point(&Point3::from(x)).coords
    };
    [
        corner(-1.0, -1.0),
        corner(1.0, -1.0),
        corner(1.0, 1.0),
        corner(-1.0, 1.0),
    ]
}

/// All contacts of one convex body with one wall, as (sub_b, geometry).
pub(super) fn gauge_wall<B: SupportGauge + ?Sized>(
    wall: &Wall,
    b: &B,
    rule: &CurvatureRule,
    r_eq: f64,
    out: &mut Vec<(u32, ContactGeometry)>,
) {
    match &wall.kind {
        WallKind::Plane { normal, .. } => {
            let n = wall.pose.rotation * normal;
            if let Some(g) = support_plane_contact(b, &wall.reference_point(), &n, rule, r_eq) {
                out.push((0, g));
            }
        }
        WallKind::Cuboid { half, inside: true } => {
            for (f, (p, n_out)) in box_faces(wall, half).iter().enumerate() {
                if let Some(g) = support_plane_contact(b, p, &(-n_out), rule, r_eq) {
                    out.push((f as u32, g));
                }
            }
        }
        WallKind::Cuboid {
            half,
            inside: false,
        } => {
            // A convex solid: one contact, the deepest over the six faces.
            let faces = box_faces(wall, half);
            let best = (0..6)
                .filter_map(|f| {
                    contact_gauge_polygon(
                        b,
                        &box_face_corners(wall, half, f),
                        &faces[f].1,
                        rule,
                        r_eq,
                    )
                })
                .map(|(g, _)| g)
                .max_by(|x, y| x.overlap.total_cmp(&y.overlap));
            if let Some(g) = best {
                out.push((0, g));
            }
        }
        WallKind::Frustum {
            r0,
            r1,
            height,
            cap_bottom,
            cap_top,
        } => {
            let side = wall.frustum_side().expect("a frustum wall has a side");
            if let Some(g) = contact_gauge_frustum(b, &side, rule, r_eq) {
                out.push((0, g));
            }
            let caps = [
                (*cap_bottom, side.base, side.axis, *r0, 1),
                (
                    *cap_top,
                    side.base + side.axis * *height,
                    -side.axis,
                    *r1,
                    2,
                ),
            ];
            for (on, p, n, r, id) in caps {
                if !on {
                    continue;
                }
                if let Some(g) = support_plane_contact(b, &p, &n, rule, r_eq) {
                    let d = g.point - p;
                    if (d - n * d.dot(&n)).norm() <= r {
                        out.push((id, g));
                    }
                }
            }
        }
        WallKind::Mesh(m) => mesh_contacts(m, &wall.pose, b, rule, r_eq, out),
    }
}

/// Particle–wall geometry.
pub(super) fn wall_geometry(w: &World, i: usize, wi: usize, out: &mut Vec<Sub>) {
    let wall = &w.walls[wi];
    let key = |s: usize, sb: u32| ContactKey {
        a: i as u32,
        b: WALL_FLAG | wi as u32,
        sub_a: s as u32,
        sub_b: sb,
    };
    let req = w.shapes[w.particles.shape[i] as usize].equivalent_radius;
    let rule = &w.settings.curvature;
    let mut found = Vec::new();
    let emit = |s: usize, found: &mut Vec<(u32, ContactGeometry)>, out: &mut Vec<Sub>| {
        for (sb, g) in found.drain(..) {
            ball_sub(key(s, sb), Some(g), out);
        }
    };
    match body(w, i) {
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
