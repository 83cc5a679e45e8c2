//! Contacts of one convex body with a wall of each kind: plane, box (inside or outside),
//! frustum with its caps, triangle mesh. Body A = the convex body, body B = the wall; `sub_b`
//! tells apart the several contacts a body can have with one wall (box face, frustum side / cap,
//! mesh patch).

use super::contact_gauge_frustum::contact_gauge_frustum;
use super::contact_gauge_mesh::mesh_contacts;
use super::contact_gauge_polygon::contact_gauge_polygon;
use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use super::support_gauge::{support_plane_contact, SupportGauge};
use crate::apparatus::wall::{Wall, WallKind};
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
pub(crate) fn gauge_wall<B: SupportGauge + ?Sized>(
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
