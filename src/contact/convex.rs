//! Convex bodies in world pose, seen through their gauge functions F (negative inside, convex,
//! positively homogeneous about the centre plus −1).

use super::curvature::CurvatureRule;
use crate::math::{Mat3, Vec3};
use crate::shape::Superquadric;

pub trait ConvexGauge {
    fn centre(&self) -> Vec3;
    fn bounding_radius(&self) -> f64;
    /// A length scale of the body (its smallest half-length), used to scale the Newton system.
    fn length_scale(&self) -> f64;
    fn value(&self, x: &Vec3) -> f64;
    fn value_grad(&self, x: &Vec3) -> (f64, Vec3);
    fn eval(&self, x: &Vec3) -> (f64, Vec3, Mat3);
    /// [`Self::eval`] at a point near the solution of a contact (the tracked method's start):
    /// a cheaper form where the body has one that agrees to round-off there.
    fn eval_near(&self, x: &Vec3) -> (f64, Vec3, Mat3) {
        self.eval(x)
    }
    /// Principal curvatures at a world-frame surface point.
    fn principal_curvatures(&self, x: &Vec3) -> (f64, f64);
    /// The radius of curvature the force law uses at a surface point.
    fn contact_radius(&self, x: &Vec3, rule: &CurvatureRule, r_eq: f64) -> f64 {
        let (k1, k2) = self.principal_curvatures(x);
        rule.radius(k1, k2, r_eq)
    }
    /// The radius of curvature at the radial projection onto the surface of a point on the
    /// level set F = `level`, from the gradient and Hessian there (any frame): the level set is
    /// the body scaled by 1 + level about its centre, so the surface's Hessian at the
    /// projection is (1 + level) × `hess`, its gradient `grad`.
    fn contact_radius_near(
        &self,
        grad: &Vec3,
        hess: &Mat3,
        level: f64,
        rule: &CurvatureRule,
        r_eq: f64,
    ) -> f64 {
        rule.radius_from_gauge(grad, &(hess * (1.0 + level)), r_eq)
    }
}

/// A superquadric at a pose: `rot` maps body to world.
#[derive(Clone, Copy, Debug)]
pub struct SqPose<'a> {
    pub shape: &'a Superquadric,
    pub pos: Vec3,
    pub rot: Mat3,
}

impl SqPose<'_> {
    #[inline]
    pub fn to_body(&self, x: &Vec3) -> Vec3 {
        self.rot.tr_mul(&(x - self.pos))
    }
    /// A body-frame gauge evaluation's gradient and Hessian in the world frame.
    #[inline]
    fn world_eval(&self, e: crate::shape::GaugeEval) -> (f64, Vec3, Mat3) {
        (
            e.value,
            self.rot * e.grad,
            self.rot * e.hess * self.rot.transpose(),
        )
    }
}

impl ConvexGauge for SqPose<'_> {
    fn centre(&self) -> Vec3 {
        self.pos
    }
    fn bounding_radius(&self) -> f64 {
        self.shape.bounding_radius()
    }
    fn length_scale(&self) -> f64 {
        self.shape.half.min()
    }
    #[inline]
    fn value(&self, x: &Vec3) -> f64 {
        self.shape.value(&self.to_body(x))
    }
    #[inline]
    fn value_grad(&self, x: &Vec3) -> (f64, Vec3) {
        let (v, g) = self.shape.value_grad(&self.to_body(x));
        (v, self.rot * g)
    }
    #[inline]
    fn eval(&self, x: &Vec3) -> (f64, Vec3, Mat3) {
        self.world_eval(self.shape.eval(&self.to_body(x)))
    }
    #[inline]
    fn eval_near(&self, x: &Vec3) -> (f64, Vec3, Mat3) {
        self.world_eval(self.shape.eval_near(&self.to_body(x)))
    }
    fn principal_curvatures(&self, x: &Vec3) -> (f64, f64) {
        self.shape.principal_curvatures(&self.to_body(x))
    }
    fn contact_radius(&self, x: &Vec3, rule: &CurvatureRule, r_eq: f64) -> f64 {
        if rule.limit_factor <= 0.0 {
            return r_eq;
        }
        // Curvature is frame-free: the body-frame gradient and Hessian will do.
        let e = self.shape.eval(&self.to_body(x));
        rule.radius_from_gauge(&e.grad, &e.hess, r_eq)
    }
}

/// A ball (a sphere or an MS sub-sphere) as a convex gauge: F = |x − c| / R − 1.
#[derive(Clone, Copy, Debug)]
pub struct BallPose {
    pub centre: Vec3,
    pub radius: f64,
}

impl ConvexGauge for BallPose {
    fn centre(&self) -> Vec3 {
        self.centre
    }
    fn bounding_radius(&self) -> f64 {
        self.radius
    }
    fn length_scale(&self) -> f64 {
        self.radius
    }
    #[inline]
    fn value(&self, x: &Vec3) -> f64 {
        (x - self.centre).norm() / self.radius - 1.0
    }
    #[inline]
    fn value_grad(&self, x: &Vec3) -> (f64, Vec3) {
        let d = x - self.centre;
        let r = d.norm();
        if r == 0.0 {
            return (-1.0, Vec3::zeros());
        }
        (r / self.radius - 1.0, d / (r * self.radius))
    }
    #[inline]
    fn eval(&self, x: &Vec3) -> (f64, Vec3, Mat3) {
        let d = x - self.centre;
        let r = d.norm();
        if r == 0.0 {
            return (-1.0, Vec3::zeros(), Mat3::zeros());
        }
        let n = d / r;
        let h = (Mat3::identity() - n * n.transpose()) / (r * self.radius);
        (r / self.radius - 1.0, n / self.radius, h)
    }
    fn principal_curvatures(&self, _x: &Vec3) -> (f64, f64) {
        (1.0 / self.radius, 1.0 / self.radius)
    }
    fn contact_radius(&self, _x: &Vec3, _rule: &CurvatureRule, _r_eq: f64) -> f64 {
        self.radius
    }
    fn contact_radius_near(
        &self,
        _grad: &Vec3,
        _hess: &Mat3,
        _level: f64,
        _rule: &CurvatureRule,
        _r_eq: f64,
    ) -> f64 {
        self.radius
    }
}
