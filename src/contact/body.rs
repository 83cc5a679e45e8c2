//! A particle as the dispatcher sees it: its shape and pose as the caller hands it over
//! ([`Posed`]), and the body that makes of it for the pair functions ([`Body`]).

use super::convex::{BallPose, SqPose};
use crate::math::{Mat3, Vec3};
use crate::shape::Shape;

/// One particle's shape and pose, read part by part where the dispatcher needs it (a sphere
/// pair reads its two shapes and centres only), with what the contact pass made of them once
/// for the pass.
pub(crate) trait Posed<'a> {
    fn shape(&self) -> &'a Shape;
    /// The centre as stored (a periodic image is seen at `pos + shift`).
    fn pos(&self) -> &'a Vec3;
    /// The rotation matrix: the contact pass's, where it made one.
    fn rot(&self) -> Mat3;
    /// A multi-sphere's world sub-sphere centres, where the contact pass made them.
    fn ms_world(&self) -> Option<&'a [Vec3]>;
    fn bounding_radius(&self) -> f64;
    fn equivalent_radius(&self) -> f64;

    /// The body seen at `pos + shift` (a periodic image).
    #[inline]
    fn body(&self, shift: &Vec3) -> Body<'a> {
        let pos = self.pos() + shift;
        match self.shape() {
            Shape::Sphere(s) => Body::Ball(BallPose {
                centre: pos,
                radius: s.radius,
            }),
            Shape::Superquadric(sq) => Body::Sq(SqPose {
                shape: sq,
                pos,
                rot: self.rot(),
            }),
            Shape::MultiSphere(ms) => Body::Ms {
                centres: &ms.centres,
                radii: &ms.radii,
                pos,
                rot: self.rot(),
                // The cache holds the particle itself, not a periodic image of it.
                world: match self.ms_world() {
                    Some(w) if unshifted(self.pos(), shift) => Some(w),
                    _ => None,
                },
            },
        }
    }
}

/// A particle as the pair functions see it: a ball, an SQ or a cluster, at its pose.
pub(crate) enum Body<'a> {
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
pub(crate) fn ms_centre(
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
pub(crate) fn within(d: &Vec3, reach: f64) -> bool {
    let (n2, r2) = (d.norm_squared(), reach * reach);
    n2 < r2 * (1.0 - 1e-12) || (n2 < r2 * (1.0 + 1e-12) && n2.sqrt() < reach)
}
