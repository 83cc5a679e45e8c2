//! The radius of curvature a contact's force law uses for a non-spherical body.

use crate::math::{Mat3, Vec3};

/// Which curvature measure turns the principal curvatures κ1, κ2 into a radius.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CurvatureMode {
    /// R = 2 / (κ1 + κ2)
    Mean,
    /// R = 1 / sqrt(κ1 κ2)
    Gaussian,
}

/// R = min(R_curv, limit_factor × R_eq); limit_factor = 0 uses R_eq itself. A floor of
/// 1e-3 R_eq keeps sharp corners from making the contact infinitely soft.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CurvatureRule {
    pub mode: CurvatureMode,
    pub limit_factor: f64,
}

impl Default for CurvatureRule {
    fn default() -> Self {
        CurvatureRule {
            mode: CurvatureMode::Mean,
            limit_factor: 1.0,
        }
    }
}

impl CurvatureRule {
    pub fn radius(&self, k1: f64, k2: f64, r_eq: f64) -> f64 {
        if self.limit_factor <= 0.0 {
            return r_eq;
        }
        let kappa = match self.mode {
            CurvatureMode::Mean => 0.5 * (k1 + k2),
            CurvatureMode::Gaussian => (k1 * k2).max(0.0).sqrt(),
        };
        self.radius_of(kappa, r_eq)
    }

    /// The radius from the gauge's gradient and Hessian at a surface point (any frame). The
    /// mean curvature needs no principal directions: κ1 + κ2 is the trace of the Hessian
    /// projected on the tangent plane, (tr H − n·H n) / |∇F|.
    pub fn radius_from_gauge(&self, grad: &Vec3, hess: &Mat3, r_eq: f64) -> f64 {
        if self.limit_factor <= 0.0 {
            return r_eq;
        }
        match self.mode {
            CurvatureMode::Mean => {
                let gn = grad.norm();
                if !(gn > 0.0 && gn.is_finite()) {
                    return self.radius(0.0, 0.0, r_eq);
                }
                let n = grad / gn;
                let sum = ((hess.trace() - n.dot(&(hess * n))) / gn).max(0.0);
                self.radius_of(0.5 * sum, r_eq)
            }
            CurvatureMode::Gaussian => {
                let (k1, k2) = crate::shape::principal_curvatures_from(grad, hess);
                self.radius(k1, k2, r_eq)
            }
        }
    }

    fn radius_of(&self, kappa: f64, r_eq: f64) -> f64 {
        let cap = self.limit_factor * r_eq;
        let r = if kappa > 0.0 && kappa.is_finite() {
            1.0 / kappa
        } else {
            f64::INFINITY
        };
        r.min(cap).max(1e-3 * r_eq)
    }
}
