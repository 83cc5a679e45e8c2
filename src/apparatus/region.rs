//! Regions of space for insertion and removal: a box, a vertical cylinder, a vertical frustum
//! (cone) and a half-space.

use crate::error::{check_finite_vec, DemError, DemResult};
use crate::math::Vec3;

/// A region of space. Cylinders and frusta are vertical (axis along z through `centre`).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Region {
    /// The axis-aligned box [lo, hi].
    Box { lo: Vec3, hi: Vec3 },
    /// Radius `radius` about the vertical line through (centre.x, centre.y), z in [z0, z1]
    /// (`centre.z` is ignored).
    Cylinder {
        centre: Vec3,
        radius: f64,
        z0: f64,
        z1: f64,
    },
    /// Radius r0 at z0 varying linearly to r1 at z1 (a cone when one radius is 0).
    Frustum {
        centre: Vec3,
        z0: f64,
        z1: f64,
        r0: f64,
        r1: f64,
    },
    /// The points with (x − point)·normal ≥ 0 (`normal` need not be a unit vector).
    HalfSpace { point: Vec3, normal: Vec3 },
}

fn nonneg(name: &str, v: f64) -> DemResult<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(DemError::invalid(name, v, "must be finite and >= 0"))
    }
}

fn ordered(name: &str, lo: f64, hi: f64) -> DemResult<()> {
    if lo.is_finite() && hi.is_finite() && hi > lo {
        Ok(())
    } else {
        Err(DemError::invalid(
            name,
            hi,
            &format!("must be finite and > {lo}"),
        ))
    }
}

impl Region {
    pub fn validate(&self) -> DemResult<()> {
        match *self {
            Region::Box { lo, hi } => {
                check_finite_vec("lo", lo.as_slice())?;
                check_finite_vec("hi", hi.as_slice())?;
                for k in 0..3 {
                    ordered("hi", lo[k], hi[k])?;
                }
            }
            Region::Cylinder {
                centre,
                radius,
                z0,
                z1,
            } => {
                check_finite_vec("centre", centre.as_slice())?;
                crate::error::check_positive("radius", radius)?;
                ordered("z1", z0, z1)?;
            }
            Region::Frustum {
                centre,
                z0,
                z1,
                r0,
                r1,
            } => {
                check_finite_vec("centre", centre.as_slice())?;
                nonneg("r0", r0)?;
                nonneg("r1", r1)?;
                if r0 + r1 <= 0.0 {
                    return Err(DemError::invalid("r1", r1, "r0 + r1 must be > 0"));
                }
                ordered("z1", z0, z1)?;
            }
            Region::HalfSpace { point, normal } => {
                check_finite_vec("point", point.as_slice())?;
                check_finite_vec("normal", normal.as_slice())?;
                if normal.norm() < 1e-300 {
                    return Err(DemError::invalid(
                        "normal",
                        format!("{normal:?}"),
                        "must be non-zero",
                    ));
                }
            }
        }
        Ok(())
    }

    /// Signed distance from `x` to the region's boundary, positive inside (exact for the box
    /// inside, the half-space, the cylinder and the frustum's side; a lower bound near edges).
    pub fn depth(&self, x: &Vec3) -> f64 {
        match *self {
            Region::Box { lo, hi } => (0..3)
                .map(|k| (x[k] - lo[k]).min(hi[k] - x[k]))
                .fold(f64::INFINITY, f64::min),
            Region::Cylinder {
                centre,
                radius,
                z0,
                z1,
            } => {
                let rho = (x.x - centre.x).hypot(x.y - centre.y);
                (radius - rho).min(x.z - z0).min(z1 - x.z)
            }
            Region::Frustum {
                centre,
                z0,
                z1,
                r0,
                r1,
            } => {
                let rho = (x.x - centre.x).hypot(x.y - centre.y);
                let slope = (r1 - r0) / (z1 - z0);
                let r = r0 + slope * (x.z - z0);
                // Distance to the slanted side line in the (ρ, z) half-plane.
                let side = (r - rho) / (1.0 + slope * slope).sqrt();
                side.min(x.z - z0).min(z1 - x.z)
            }
            Region::HalfSpace { point, normal } => (x - point).dot(&normal) / normal.norm(),
        }
    }

    /// Whether `x` is inside (on the boundary counts as inside).
    pub fn contains(&self, x: &Vec3) -> bool {
        self.depth(x) >= 0.0
    }

    /// An axis-aligned box containing the region (None for a half-space).
    pub fn bounds(&self) -> Option<(Vec3, Vec3)> {
        match *self {
            Region::Box { lo, hi } => Some((lo, hi)),
            Region::Cylinder {
                centre,
                radius,
                z0,
                z1,
            } => Some((
                Vec3::new(centre.x - radius, centre.y - radius, z0),
                Vec3::new(centre.x + radius, centre.y + radius, z1),
            )),
            Region::Frustum {
                centre,
                z0,
                z1,
                r0,
                r1,
            } => {
                let r = r0.max(r1);
                Some((
                    Vec3::new(centre.x - r, centre.y - r, z0),
                    Vec3::new(centre.x + r, centre.y + r, z1),
                ))
            }
            Region::HalfSpace { .. } => None,
        }
    }
}
