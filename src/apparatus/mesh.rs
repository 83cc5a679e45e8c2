//! Triangle-mesh walls: a parry `TriMesh` (its BVH finds the triangles near a particle), face
//! normals, and the coplanar patches that decide which contacts a particle keeps at seams.

use crate::error::{check_finite_vec, check_positive, DemError, DemResult};
use crate::math::{Point3, Vec3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::shape::{TriMesh, TriMeshFlags};

/// A triangle mesh in its wall-local frame.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct MeshWall {
    pub mesh: TriMesh,
    /// Unit face normals (wall-local), from the vertex winding.
    pub normals: Vec<Vec3>,
    /// Patch id of each triangle: connected (vertex-sharing) triangles in one plane.
    pub patch: Vec<u32>,
    pub local_aabb: Aabb,
}

fn find(parent: &mut [u32], mut i: u32) -> u32 {
    while parent[i as usize] != i {
        parent[i as usize] = parent[parent[i as usize] as usize];
        i = parent[i as usize];
    }
    i
}

impl MeshWall {
    /// Build from vertices and triangles (vertex indices). Duplicate vertices are merged and
    /// degenerate (zero-area) triangles dropped.
    pub fn new(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> DemResult<Self> {
        for (k, v) in vertices.iter().enumerate() {
            check_finite_vec(&format!("vertices[{k}]"), v.as_slice())?;
        }
        let nv = vertices.len();
        for (k, t) in triangles.iter().enumerate() {
            if t.iter().any(|&i| i as usize >= nv) {
                return Err(DemError::invalid(
                    &format!("triangles[{k}]"),
                    format!("{t:?}"),
                    &format!("vertex indices must lie in [0, {nv})"),
                ));
            }
        }
        if triangles.is_empty() {
            return Err(DemError::invalid(
                "triangles",
                "[]",
                "need at least one triangle",
            ));
        }
        let pts: Vec<Point3<f64>> = vertices.iter().map(|v| Point3::from(*v)).collect();
        let flags =
            TriMeshFlags::MERGE_DUPLICATE_VERTICES | TriMeshFlags::DELETE_DEGENERATE_TRIANGLES;
        let mesh = TriMesh::with_flags(pts, triangles, flags).map_err(|e| {
            DemError::invalid("triangles", format!("{e:?}"), "must form a valid mesh")
        })?;
        if mesh.num_triangles() == 0 {
            return Err(DemError::invalid(
                "triangles",
                "all degenerate",
                "need at least one triangle of non-zero area",
            ));
        }
        let v = mesh.vertices();
        let idx = mesh.indices();
        let normals: Vec<Vec3> = idx
            .iter()
            .map(|t| {
                let (a, b, c) = (v[t[0] as usize], v[t[1] as usize], v[t[2] as usize]);
                (b - a).cross(&(c - a)).normalize()
            })
            .collect();
        // Coplanar patches: union triangles that share a vertex and whose planes coincide
        // (parallel normals through a common point).
        let nt = idx.len();
        let mut by_vertex: Vec<Vec<u32>> = vec![Vec::new(); v.len()];
        for (k, t) in idx.iter().enumerate() {
            for &i in t {
                by_vertex[i as usize].push(k as u32);
            }
        }
        let mut parent: Vec<u32> = (0..nt as u32).collect();
        for tris in &by_vertex {
            for (x, &a) in tris.iter().enumerate() {
                for &b in &tris[x + 1..] {
                    if normals[a as usize].dot(&normals[b as usize]).abs() > 1.0 - 1e-10 {
                        let (ra, rb) = (find(&mut parent, a), find(&mut parent, b));
                        if ra != rb {
                            parent[ra.max(rb) as usize] = ra.min(rb);
                        }
                    }
                }
            }
        }
        let mut patch = vec![0u32; nt];
        let mut ids = std::collections::HashMap::new();
        for (k, p) in patch.iter_mut().enumerate() {
            let r = find(&mut parent, k as u32);
            let next = ids.len() as u32;
            *p = *ids.entry(r).or_insert(next);
        }
        let local_aabb = mesh.local_aabb();
        Ok(MeshWall {
            mesh,
            normals,
            patch,
            local_aabb,
        })
    }

    /// Load an STL file (binary or ASCII), scaling then offsetting every vertex.
    pub fn from_stl(path: &str, scale: f64, offset: Vec3) -> DemResult<Self> {
        check_positive("scale", scale)?;
        check_finite_vec("offset", offset.as_slice())?;
        let mut f = std::fs::File::open(path)
            .map_err(|e| DemError::invalid("path", path, &format!("must be readable: {e}")))?;
        let m = stl_io::read_stl(&mut f)
            .map_err(|e| DemError::invalid("path", path, &format!("must be an STL file: {e}")))?;
        let vertices = m
            .vertices
            .iter()
            .map(|p| Vec3::new(p.0[0] as f64, p.0[1] as f64, p.0[2] as f64) * scale + offset)
            .collect();
        let triangles = m
            .faces
            .iter()
            .map(|t| t.vertices.map(|i| i as u32))
            .collect();
        Self::new(vertices, triangles)
    }

    pub fn triangle_vertices(&self, t: usize) -> [Vec3; 3] {
        let v = self.mesh.vertices();
        self.mesh.indices()[t].map(|i| v[i as usize].coords)
    }
    pub fn triangle_indices(&self, t: usize) -> [u32; 3] {
        self.mesh.indices()[t]
    }
}
