//! The multi-sphere (cluster) shape: sub-sphere centres and radii, with the mass properties of
//! their union.

use super::ms_mass::union_mass_properties;
use crate::error::{check_positive, DemError, DemResult};
use crate::math::{Mat3, Vec3};

/// Quadrature order used for the union mass properties (relative error ≪ 1e-10, see ms_mass).
const MASS_QUADRATURE_ORDER: usize = 24;

/// A multi-sphere (MS) cluster: rigidly glued spheres.
///
/// On construction the cluster is moved to its centre of mass and rotated to its principal axes
/// (mass properties of the *union* of the spheres, so overlaps count once). `centres` are then
/// body-frame positions; `frame_rotation` maps body-frame vectors back to the input frame and
/// `frame_offset` is the input-frame centre of mass.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct MultiSphere {
    pub centres: Vec<Vec3>,
    pub radii: Vec<f64>,
    pub frame_rotation: Mat3,
    pub frame_offset: Vec3,
    volume: f64,
    inertia: Vec3,
    bounding_radius: f64,
    obb_half: Vec3,
    /// Volume of the part of the centres' convex hull that no sphere covers (cube clusters).
    void_volume: f64,
    /// Estimated relative error of the union volume and inertia.
    pub mass_rel_error: f64,
}

impl MultiSphere {
    pub fn new(centres: &[Vec3], radii: &[f64]) -> DemResult<Self> {
        if centres.is_empty() {
            return Err(DemError::invalid(
                "centres",
                "[]",
                "need at least one sphere",
            ));
        }
        if centres.len() != radii.len() {
            return Err(DemError::invalid(
                "radii",
                format!("{} values", radii.len()),
                &format!("need one radius per centre ({} centres)", centres.len()),
            ));
        }
        for (i, r) in radii.iter().enumerate() {
            check_positive(&format!("radii[{i}]"), *r)?;
        }
        for (i, c) in centres.iter().enumerate() {
            crate::error::check_finite_vec(&format!("centres[{i}]"), c.as_slice())?;
        }
        let props = union_mass_properties(centres, radii, MASS_QUADRATURE_ORDER);
        let eig = nalgebra::SymmetricEigen::new(props.inertia);
        let mut rot = eig.eigenvectors;
        let mut moments = eig.eigenvalues;
        // Isotropic or nearly so: keep the input axes (no arbitrary rotation).
        let spread = (moments.max() - moments.min()) / moments.max();
        if spread < 1e-9 {
            rot = Mat3::identity();
            let m = props.inertia.trace() / 3.0;
            moments = Vec3::repeat(m);
        } else if rot.determinant() < 0.0 {
            rot.column_mut(2).neg_mut();
        }
        let body: Vec<Vec3> = centres
            .iter()
            .map(|c| rot.transpose() * (c - props.centroid))
            .collect();
        let bounding_radius = body
            .iter()
            .zip(radii)
            .map(|(c, r)| c.norm() + r)
            .fold(0.0, f64::max);
        let mut obb_half = Vec3::zeros();
        for (c, r) in body.iter().zip(radii) {
            for k in 0..3 {
                obb_half[k] = obb_half[k].max(c[k].abs() + r);
            }
        }
        Ok(MultiSphere {
            centres: body,
            radii: radii.to_vec(),
            frame_rotation: rot,
            frame_offset: props.centroid,
            volume: props.volume,
            inertia: moments,
            bounding_radius,
            obb_half,
            void_volume: 0.0,
            mass_rel_error: props.rel_error_estimate,
        })
    }

    /// MS(k³): k × k × k equal spheres of radius edge/4 on a regular grid inside a cube of edge
    /// `edge`, the outer layer touching the faces (centres from −(edge/2 − edge/4) to +…).
    /// With `hollow`, only the spheres on the outer layer are kept.
    pub fn cube(k: usize, edge: f64, hollow: bool) -> DemResult<Self> {
        if !(1..=12).contains(&k) {
            return Err(DemError::invalid("k", k, "must lie in [1, 12]"));
        }
        check_positive("edge", edge)?;
        let rs = edge / 4.0;
        let span = edge / 2.0 - rs;
        let coord = |i: usize| {
            if k == 1 {
                0.0
            } else {
                -span + 2.0 * span * i as f64 / (k - 1) as f64
            }
        };
        let mut centres = Vec::new();
        for i in 0..k {
            for j in 0..k {
                for l in 0..k {
                    let outer = [i, j, l].iter().any(|&t| t == 0 || t == k - 1);
                    if hollow && !outer {
                        continue;
                    }
                    centres.push(Vec3::new(coord(i), coord(j), coord(l)));
                }
            }
        }
        let radii = vec![rs; centres.len()];
        let mut ms = Self::new(&centres, &radii)?;
        // The void inside the hull of the centres. The hull is the cube of side 2·span; the
        // farthest point of a lattice cell from its corners is the cell centre, at
        // (√3/2)·spacing = √3·edge/(4(k−1)), covered by a sphere of radius edge/4 iff k ≥ 3.
        // For k = 2 the eight spheres are mutually tangent and each puts one octant in the hull.
        if k == 2 {
            let hull = (2.0 * span).powi(3);
            ms.void_volume = hull - 4.0 / 3.0 * std::f64::consts::PI * rs.powi(3);
        }
        Ok(ms)
    }

    pub fn volume(&self) -> f64 {
        self.volume
    }
    /// Volume of the union plus the enclosed void (for MS(8): the cavity at its centre).
    pub fn volume_with_void(&self) -> f64 {
        self.volume + self.void_volume
    }
    pub fn void_volume(&self) -> f64 {
        self.void_volume
    }
    pub fn principal_inertia(&self) -> Vec3 {
        self.inertia
    }
    pub fn bounding_radius(&self) -> f64 {
        self.bounding_radius
    }
    pub fn obb_half_extents(&self) -> Vec3 {
        self.obb_half
    }
}
