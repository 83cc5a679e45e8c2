//! Contact between two convex gauge bodies (SQ–SQ, sphere–SQ, MS sub-sphere–SQ): the midway
//! point, then the overlap along the normal through it.

use super::convex::ConvexGauge;
use super::curvature::CurvatureRule;
use super::geometry::ContactGeometry;
use super::line_surface::{
    line_surface_distance, line_surface_distance_from, line_surface_newton2,
};
use super::midway::{
    lambda_guess, solve_midway, solve_tracked, ContactMethod, MidwaySettings, MidwaySolution,
    TrackedSolution,
};
use super::midway_dual::dual_start;
use crate::math::{Mat3, Vec3};

/// The previous step's midway point in A's body frame, λ, and how far the point moved over the
/// step before (from which the tracked method extrapolates its start). λ and the move are
/// starts, kept in f32 (the history stays 40 bytes a contact): a step's move is ~1e-6 of the
/// body's size, so its rounding is ~1e-13 of it, far below the solve's tolerance, and λ's
/// relative 6e-8 is what one Newton step takes away. A NaN move: no step before yet.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WarmStart {
    pub x_body_a: Vec3,
    pub x_step: [f32; 3],
    lambda: f32,
}

impl WarmStart {
    /// A warm start with no step before it.
    pub fn new(x_body_a: Vec3, lambda: f64) -> Self {
        WarmStart {
            x_body_a,
            x_step: [f32::NAN; 3],
            lambda: lambda as f32,
        }
    }
    pub fn lambda(&self) -> f64 {
        f64::from(self.lambda)
    }
    /// The point's move over the last step, where there was a step before.
    pub fn last_step(&self) -> Option<Vec3> {
        let [x, y, z] = self.x_step;
        let d = Vec3::new(f64::from(x), f64::from(y), f64::from(z));
        d.iter().all(|v| v.is_finite()).then_some(d)
    }
    /// This warm start with its point's move from `before`.
    pub fn moved_from(self, before: &Vec3) -> Self {
        let d = self.x_body_a - before;
        WarmStart {
            x_step: [d.x as f32, d.y as f32, d.z as f32],
            ..self
        }
    }
}

impl Default for WarmStart {
    fn default() -> Self {
        WarmStart::new(Vec3::zeros(), 0.0)
    }
}

#[derive(Clone, Copy, Debug)]
pub struct ConvexContact {
    pub geometry: Option<ContactGeometry>,
    pub iterations: u32,
    pub converged: bool,
    /// The solve did not converge; a safe approximate geometry (or none) was used.
    pub fallback: bool,
    /// The tracked method's correction was accepted: no full solve ran.
    pub short_path: bool,
    pub warm: WarmStart,
    /// The point is pinned along the surfaces: the merit's curvature across the normal is
    /// well above zero (see [`pinned_across`]), so the next start may follow its motion.
    pub pinned: bool,
}

/// Sphere-like first guess: midway between the points where the line of centres leaves A and
/// enters B.
fn centre_line_guess<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(a: &A, b: &B) -> Vec3 {
    let d = b.centre() - a.centre();
    let dn = d.norm();
    let u = if dn > 0.0 { d / dn } else { Vec3::x() };
    let (ta, _) = line_surface_distance(a, &a.centre(), &u);
    let (tb, _) = line_surface_distance(b, &b.centre(), &(-u));
    0.5 * ((a.centre() + u * ta) + (b.centre() - u * tb))
}

/// `frame_a` = (position, rotation body→world) of A, used to store and restore the warm start.
#[allow(clippy::too_many_arguments)]
pub fn contact_convex_convex<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    frame_a: (&Vec3, &Mat3),
    warm: Option<&WarmStart>,
    settings: &MidwaySettings,
    rule: &CurvatureRule,
    r_eq_a: f64,
    r_eq_b: f64,
) -> ConvexContact {
    let (pa, ra) = frame_a;
    let cold = || {
        let x = centre_line_guess(a, b);
        let (_, ga) = a.value_grad(&x);
        let (_, gb) = b.value_grad(&x);
        (x, lambda_guess(&ga, &gb))
    };
    // A persisting contact starts from last step's midway point (carried along with A); the
    // sphere-like guess on the line of centres is the fallback, and the first guess of a new pair.
    let mut warm_start = warm
        .map(|w| (pa + ra * w.x_body_a, w.lambda()))
        .filter(|(x, lam)| x.iter().all(|v| v.is_finite()) && lam.is_finite() && *lam > 0.0);
    let mut total_it = 0;
    if let (Some((x, lam)), ContactMethod::Tracked { tolerance }) = (warm_start, settings.method) {
        match solve_tracked(a, b, x, lam, tolerance) {
            Ok(t) => {
                if let Some(mut c) = tracked_contact(a, b, frame_a, &t, rule, r_eq_a, r_eq_b) {
                    c.short_path = true;
                    return c;
                }
                // Degenerate gradients: the full method below decides.
                total_it += t.sol.iterations;
            }
            Err(miss) => {
                // Not accepted: the full solve goes on from the corrected point.
                total_it += miss.steps;
                warm_start = Some((miss.x, miss.lambda));
            }
        }
    }
    let mut sol = match warm_start {
        Some((x, lam)) => solve_midway(a, b, x, lam, settings),
        None => {
            let (x, lam) = cold();
            solve_midway(a, b, x, lam, settings)
        }
    };
    total_it += sol.iterations;
    if !sol.converged && warm_start.is_some() {
        let (x, lam) = cold();
        let s2 = solve_midway(a, b, x, lam, settings);
        total_it += s2.iterations;
        if s2.converged || s2.residual < sol.residual {
            sol = s2;
        }
    }
    if !sol.converged {
        // Rescue: the dual bisection in λ (globally convergent), then the Newton polish.
        if let Some((x, lam)) = dual_start(a, b, cold().0) {
            let s3 = solve_midway(a, b, x, lam, settings);
            total_it += s3.iterations;
            if s3.converged || s3.residual < sol.residual {
                sol = s3;
            }
        }
    }
    if let (ContactMethod::Tracked { .. }, true, Some(at_start)) =
        (settings.method, sol.converged, sol.at_solution())
    {
        // The tracked method builds every contact's geometry one way, whichever solve found
        // its point: a contact that alternates between the short path and the full solve
        // would otherwise see its overlap and radius jump by the two constructions' difference.
        let t = TrackedSolution { sol, at_start };
        if let Some(mut c) = tracked_contact(a, b, frame_a, &t, rule, r_eq_a, r_eq_b) {
            c.iterations = total_it;
            return c;
        }
    }
    let warm_out = warm_of(&sol, frame_a);
    let f = sol.f_a.max(sol.f_b);
    let mut out = ConvexContact {
        geometry: None,
        iterations: total_it,
        converged: sol.converged,
        fallback: !sol.converged,
        short_path: false,
        warm: warm_out,
        pinned: false,
    };
    if f.is_nan() || f >= 0.0 {
        return out;
    }
    let (na, nb) = (sol.grad_a.normalize(), sol.grad_b.normalize());
    let mut n = if sol.converged {
        na
    } else {
        (na - nb).normalize()
    };
    if !n.iter().all(|v| v.is_finite()) {
        // Degenerate gradients (a point at a centre): fall back to the line of centres.
        let d = b.centre() - a.centre();
        n = if d.norm() > 0.0 {
            d.normalize()
        } else {
            Vec3::z()
        };
        out.fallback = true;
    }
    let (ta, _) = line_surface_distance_from(a, &sol.x, &n, sol.f_a, &sol.grad_a);
    let (tb, _) = line_surface_distance_from(b, &sol.x, &(-n), sol.f_b, &sol.grad_b);
    let geom = on_normal(&sol.x, &n, ta, tb, |xa, xb| {
        (
            a.contact_radius(xa, rule, r_eq_a),
            b.contact_radius(xb, rule, r_eq_b),
        )
    });
    if geom.is_finite() && geom.overlap > 0.0 {
        out.geometry = Some(geom);
    } else {
        out.fallback = true;
    }
    out
}

fn warm_of(sol: &MidwaySolution, frame_a: (&Vec3, &Mat3)) -> WarmStart {
    let (pa, ra) = frame_a;
    WarmStart::new(ra.tr_mul(&(sol.x - pa)), sol.lambda)
}

/// The contact of an accepted tracked correction ([`ContactMethod::Tracked`]): the normal
/// ∇F_A at the corrected point, the overlap by two Newton steps along it into each body, and
/// each radius of curvature from the gauge's Hessian at last step's point, where the level set
/// F = f through it is the body scaled by 1 + f (homogeneous gauges): its curvatures times
/// 1 + f are exactly the surface's at the radial projection of that point. `None` when the
/// gradients are degenerate (the caller then runs the full method).
#[allow(clippy::too_many_arguments)]
fn tracked_contact<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    frame_a: (&Vec3, &Mat3),
    t: &TrackedSolution,
    rule: &CurvatureRule,
    r_eq_a: f64,
    r_eq_b: f64,
) -> Option<ConvexContact> {
    let sol = &t.sol;
    let mut out = ConvexContact {
        geometry: None,
        iterations: sol.iterations,
        converged: true,
        fallback: false,
        short_path: false,
        warm: warm_of(sol, frame_a),
        pinned: false,
    };
    let f = sol.f_a.max(sol.f_b);
    if f >= 0.0 {
        return Some(out);
    }
    let n = sol.grad_a.try_normalize(0.0)?;
    if !n.iter().all(|v| v.is_finite()) {
        return None;
    }
    let s0 = &t.at_start;
    let l = a.length_scale().min(b.length_scale());
    out.pinned = pinned_across(&(s0.hess_a + s0.hess_b * sol.lambda), &n, l);
    let ta = line_surface_newton2(a, &sol.x, &n, sol.f_a, &sol.grad_a);
    let tb = line_surface_newton2(b, &sol.x, &(-n), sol.f_b, &sol.grad_b);
    let geom = on_normal(&sol.x, &n, ta, tb, |_, _| {
        (
            a.contact_radius_near(&s0.grad_a, &s0.hess_a, s0.f_a, rule, r_eq_a),
            b.contact_radius_near(&s0.grad_b, &s0.hess_b, s0.f_b, rule, r_eq_b),
        )
    });
    if !geom.is_finite() {
        return None;
    }
    if geom.overlap > 0.0 {
        out.geometry = Some(geom);
    }
    Some(out)
}

/// Whether ∇²F_A + λ∇²F_B, across the normal `n`, has both curvatures ≥ `PINNED_CURVATURE` /
/// L² (L the smaller body's length scale). Where it has not (flat faces on flat faces), the
/// residual hardly depends on where along the faces the point sits, and a start extrapolated
/// from the point's own last move carries the solve's slack on with it: two resting SQ(N10)
/// cubes spun at 8.6e-3 rad/s and a column of five SQ(N8) cubes toppled (`hard_dynamics`).
fn pinned_across(h: &Mat3, n: &Vec3, l: f64) -> bool {
    let t1 = n
        .cross(
            &(if n.x.abs() < 0.9 {
                Vec3::x()
            } else {
                Vec3::y()
            }),
        )
        .normalize();
    let t2 = n.cross(&t1);
    let (h1, h2) = (h * t1, h * t2);
    let (b11, b22, b12) = (t1.dot(&h1), t2.dot(&h2), t1.dot(&h2));
    let lo = 0.5 * (b11 + b22 - ((b11 - b22).powi(2) + 4.0 * b12 * b12).sqrt());
    lo * l * l >= PINNED_CURVATURE
}

/// See [`pinned_across`].
const PINNED_CURVATURE: f64 = 0.01;

/// The geometry of surface points x ± n t on the normal line through the midway point `x`
/// (t_A into A along n, t_B into B against it), with the two radii from `radii(x_A, x_B)`.
fn on_normal(
    x: &Vec3,
    n: &Vec3,
    ta: f64,
    tb: f64,
    radii: impl FnOnce(&Vec3, &Vec3) -> (f64, f64),
) -> ContactGeometry {
    let xa = x + n * ta;
    let xb = x - n * tb;
    let (radius_a, radius_b) = radii(&xa, &xb);
    ContactGeometry {
        point: 0.5 * (xa + xb),
        normal: *n,
        overlap: ta + tb,
        radius_a,
        radius_b,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shape::Superquadric;

    /// The merit's curvature across the normal, for two bodies touching at `x` (A's frame = the
    /// world's): A = an SQ cube of half-edge 1 centred at the origin, B its mirror image
    /// through the plane at the contact, λ = 1.
    fn pinned_at_cube(n: f64, x: Vec3) -> bool {
        let sq = Superquadric::cube(1.0, n).unwrap();
        let e = sq.eval(&x);
        let normal = e.grad.normalize();
        // B mirrored through the tangent plane: the same Hessian across the normal.
        pinned_across(&(e.hess * 2.0), &normal, 1.0)
    }

    /// Two balls are pinned whatever the normal's direction (the tangent basis turns with it);
    /// two flat faces are not; a blocky cube's face centre is flat, its edge and corner are
    /// curved.
    #[test]
    fn pinned_across_tells_curved_contacts_from_flat_faces() {
        for n in [
            Vec3::x(),
            Vec3::y(),
            Vec3::z(),
            Vec3::new(1.0, -2.0, 0.5).normalize(),
        ] {
            let h = (Mat3::identity() - n * n.transpose()) * 2.0;
            assert!(pinned_across(&h, &n, 1.0), "balls, normal {n:?}");
            assert!(
                !pinned_across(&Mat3::zeros(), &n, 1.0),
                "flat, normal {n:?}"
            );
        }
        for n in [4.0, 10.0] {
            assert!(
                !pinned_at_cube(n, Vec3::new(0.0, 0.0, 1.0)),
                "SQ(N{n}) face centre"
            );
            let edge = Vec3::new(1.0, 0.0, 1.0) * 2f64.powf(-1.0 / n);
            let corner = Vec3::new(1.0, 1.0, 1.0) * 3f64.powf(-1.0 / n);
            // An edge is curved across itself only: one curvature stays 0, so not pinned.
            assert!(!pinned_at_cube(n, edge), "SQ(N{n}) edge");
            assert!(pinned_at_cube(n, corner), "SQ(N{n}) corner");
        }
        assert!(
            pinned_at_cube(2.0, Vec3::new(0.0, 0.0, 1.0)),
            "a ball in SQ form"
        );
    }
}
