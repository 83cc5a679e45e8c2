//! Contacts of one convex body with a triangle mesh, and the rule that keeps one contact per
//! touched surface so that mesh seams do not double forces.
//!
//! Rule (in this order):
//! 1. Every triangle whose box meets the body's bounding box gives at most one contact
//!    (face, edge or vertex region, `contact_gauge_polygon`).
//! 2. Per coplanar patch (vertex-connected triangles in one plane) one contact is kept: a face
//!    contact if there is one (then it *is* the contact with the patch's plane), else the
//!    deepest. Ties go to the lowest triangle index, so the choice is deterministic.
//! 3. An edge or vertex contact is dropped when its edge or vertex belongs to a triangle that
//!    kept a face contact (a particle on a face next to a ridge touches the ridge's edge only
//!    through that face); edge contacts on the same mesh edge and vertex contacts on the same
//!    mesh vertex are kept once; a vertex contact is dropped when a kept edge contact ends there.
//!
//! The key of a kept contact (`sub_b`) is its patch id, so a particle sliding across seams
//! inside one plane keeps its contact and its tangential history.

use super::contact_gauge_polygon::{contact_gauge_polygon, PolygonFeature};
use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use super::support_gauge::SupportGauge;
use crate::apparatus::mesh::MeshWall;
use crate::math::{Point3, Vec3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::math::Isometry;

/// A mesh feature by global vertex ids (edges with sorted ends).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Feature {
    Face,
    Edge(u32, u32),
    Vertex(u32),
}

#[derive(Clone, Copy)]
struct Candidate {
    tri: u32,
    patch: u32,
    feature: Feature,
    geom: ContactGeometry,
}

pub(crate) fn mesh_contacts<B: SupportGauge + ?Sized>(
    m: &MeshWall,
    pose: &Isometry<f64>,
    b: &B,
    rule: &CurvatureRule,
    r_eq: f64,
    out: &mut Vec<(u32, ContactGeometry)>,
) {
    let c = pose.inverse_transform_point(&Point3::from(b.centre()));
    let r = b.bounding_radius();
    let aabb = Aabb::new(c - Vec3::repeat(r), c + Vec3::repeat(r));
    let mut tris: Vec<u32> = m.mesh.bvh().intersect_aabb(&aabb).collect();
    tris.sort_unstable();
    let mut cands: Vec<Candidate> = Vec::new();
    for t in tris {
        let local = m.triangle_vertices(t as usize);
        let verts = local.map(|v| pose.transform_point(&Point3::from(v)).coords);
        let n = pose.rotation * m.normals[t as usize];
        if let Some((geom, f)) = contact_gauge_polygon(b, &verts, &n, rule, r_eq) {
            let ids = m.triangle_indices(t as usize);
            let feature = match f {
                PolygonFeature::Face => Feature::Face,
                PolygonFeature::Edge(k) => {
                    let (x, y) = (ids[k], ids[(k + 1) % 3]);
                    Feature::Edge(x.min(y), x.max(y))
                }
                PolygonFeature::Vertex(k) => Feature::Vertex(ids[k]),
            };
            cands.push(Candidate {
                tri: t,
                patch: m.patch[t as usize],
                feature,
                geom,
            });
        }
    }
    if cands.is_empty() {
        return;
    }
    // 2. One per patch: a face contact first, then the deepest; ties to the lowest triangle.
    cands.sort_by(|x, y| {
        x.patch
            .cmp(&y.patch)
            .then((y.feature == Feature::Face).cmp(&(x.feature == Feature::Face)))
            .then(y.geom.overlap.total_cmp(&x.geom.overlap))
            .then(x.tri.cmp(&y.tri))
    });
    cands.dedup_by_key(|c| c.patch);
    // 3. Features covered by a face contact, and repeated edges / vertices.
    let face_tris: Vec<[u32; 3]> = cands
        .iter()
        .filter(|c| c.feature == Feature::Face)
        .map(|c| m.triangle_indices(c.tri as usize))
        .collect();
    let covered = |vs: &[u32]| face_tris.iter().any(|t| vs.iter().all(|v| t.contains(v)));
    let mut kept: Vec<Candidate> = Vec::new();
    for c in cands.iter().filter(|c| c.feature == Feature::Face) {
        kept.push(*c);
    }
    let mut edges: Vec<(u32, u32)> = Vec::new();
    for c in cands.iter() {
        if let Feature::Edge(x, y) = c.feature {
            if !covered(&[x, y]) && !edges.contains(&(x, y)) {
                edges.push((x, y));
                kept.push(*c);
            }
        }
    }
    let mut verts: Vec<u32> = Vec::new();
    for c in cands.iter() {
        if let Feature::Vertex(v) = c.feature {
            let on_edge = edges.iter().any(|&(x, y)| x == v || y == v);
            if !covered(&[v]) && !on_edge && !verts.contains(&v) {
                verts.push(v);
                kept.push(*c);
            }
        }
    }
    kept.sort_by_key(|c| c.patch);
    out.extend(kept.into_iter().map(|c| (c.patch, c.geom)));
}
