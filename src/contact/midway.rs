//! The midway-point Newton solve between two convex bodies A and B (Podlozhnyuk et al. 2017):
//!
//! ```text
//! ∇F_A(X) + λ ∇F_B(X) = 0,   F_A(X) − F_B(X) = 0,   λ = μ² > 0.
//! ```
//!
//! With convex gauges the solution is the minimiser of max(F_A, F_B): it exists and is unique
//! for strictly convex bodies, and max(F_A, F_B) < 0 there iff the bodies overlap.
//!
//! Robustness: the system is scaled (X by the smaller body's length scale L, R1 by L); each
//! Newton step is limited to half a length scale and accepted only if it reduces the merit
//! ½|R|² (backtracking); a singular or unhelpful Newton step is replaced by a Levenberg–
//! Marquardt (Tikhonov-regularised) step with growing damping. The iteration count is bounded.

use super::convex::ConvexGauge;
use crate::error::{check_range, DemError, DemResult};
use crate::math::{solve4, Lu4, Mat3, Matrix4, Vec3, Vector4};

#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MidwaySettings {
    /// Convergence when |L(∇F_A + λ∇F_B)| ≤ tol and |F_A − F_B| ≤ tol; after
    /// [`LOOSE_AFTER`] iterations the tangential part of L(∇F_A + λ∇F_B) (≈ the angle between
    /// the two normals, in radians) need only be ≤ √tol.
    pub tolerance: f64,
    pub max_iterations: u32,
    /// How a contact that persists from the last step is solved. How the world is driven, not
    /// part of its saved state: not checkpointed (a loaded world takes the default).
    #[serde(skip)]
    pub method: ContactMethod,
}

impl Default for MidwaySettings {
    fn default() -> Self {
        MidwaySettings {
            tolerance: 1e-10,
            max_iterations: 60,
            method: ContactMethod::default(),
        }
    }
}

/// The contact method of a persisting contact (one that has last step's midway point).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ContactMethod {
    /// The full solve to `MidwaySettings::tolerance` from last step's point, the overlap by
    /// line–surface roots to round-off and the curvature at the two surface points.
    Midway,
    /// One Newton correction of last step's point (none if its residual already passes),
    /// accepted when the scaled residual at the corrected point is ≤ `tolerance` (else the full
    /// solve goes on from it); the overlap by two Newton steps along the normal per body; the
    /// curvature from the Hessians at last step's point (see `contact_convex_convex`).
    Tracked { tolerance: f64 },
}

/// The tracked method's residual tolerance by default, the full solve's own: an SQ(N10) cube
/// resting on another keeps jittering at |ω| ≈ 1.5e-2 rad/s with 1e-8, 8e-3 with 1e-9 and
/// 1e-5 with 1e-10 (the full solve: 2e-5; tests/hard_dynamics.rs), where on parallel flat
/// faces the residual hardly pins the point. 1e-10 costs the SQ(N4) cost bed 14 % more
/// instructions than 1e-8.
pub const TRACKED_TOLERANCE: f64 = 1e-10;

/// Chord steps the tracked correction may take after its Newton step.
pub const TRACKED_CHORD_STEPS: u32 = 3;

impl ContactMethod {
    /// "midway" or "tracked" (with the tracked method's residual `tolerance`).
    pub fn from_name(name: &str, tolerance: f64) -> DemResult<Self> {
        match name {
            "midway" => Ok(ContactMethod::Midway),
            "tracked" => {
                check_range("tolerance", tolerance, 1e-15, 1e-3)?;
                Ok(ContactMethod::Tracked { tolerance })
            }
            _ => Err(DemError::invalid(
                "method",
                name,
                "must be 'midway' or 'tracked'",
            )),
        }
    }
    pub fn name(&self) -> &'static str {
        match self {
            ContactMethod::Midway => "midway",
            ContactMethod::Tracked { .. } => "tracked",
        }
    }
}

impl Default for ContactMethod {
    fn default() -> Self {
        ContactMethod::Tracked {
            tolerance: TRACKED_TOLERANCE,
        }
    }
}

#[derive(Clone, Copy, Debug)]
pub struct MidwaySolution {
    pub x: Vec3,
    pub lambda: f64,
    pub iterations: u32,
    pub converged: bool,
    /// max-norm of the scaled residual at `x`.
    pub residual: f64,
    /// F_A(x) and F_B(x).
    pub f_a: f64,
    pub f_b: f64,
    /// ∇F_A(x) and ∇F_B(x) (the contact normal comes from them: not evaluated again).
    pub grad_a: Vec3,
    pub grad_b: Vec3,
    /// ∇²F_A(x) and ∇²F_B(x) where they were evaluated at `x` (the full solve does at its last
    /// point; the tracked correction does not at its accepted one).
    pub hessians: Option<(Mat3, Mat3)>,
}

impl MidwaySolution {
    /// The gauges at the solution, as [`AtStart`], where its Hessians were evaluated.
    pub fn at_solution(&self) -> Option<AtStart> {
        let (hess_a, hess_b) = self.hessians?;
        Some(AtStart {
            x: self.x,
            f_a: self.f_a,
            f_b: self.f_b,
            grad_a: self.grad_a,
            grad_b: self.grad_b,
            hess_a,
            hess_b,
        })
    }
}

struct Eval {
    r: Vector4<f64>,
    merit: f64,
    fa: f64,
    fb: f64,
    ga: Vec3,
    gb: Vec3,
    /// ∇²F_A, ∇²F_B at the point: evaluated with the values and gradients in one pass each
    /// (the next Newton step needs them at every accepted point).
    ha: Mat3,
    hb: Mat3,
}

#[inline]
fn evaluate<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    x: &Vec3,
    lam: f64,
    l: f64,
) -> Eval {
    eval_from(a.eval(x), b.eval(x), lam, l)
}

#[inline]
fn eval_from(ea: (f64, Vec3, Mat3), eb: (f64, Vec3, Mat3), lam: f64, l: f64) -> Eval {
    let (fa, ga, ha) = ea;
    let (fb, gb, hb) = eb;
    let r1 = (ga + gb * lam) * l;
    let r = Vector4::new(r1.x, r1.y, r1.z, fa - fb);
    Eval {
        merit: 0.5 * r.norm_squared(),
        r,
        fa,
        fb,
        ga,
        gb,
        ha,
        hb,
    }
}

/// Iterations after which the tangential residual is held to √tol only (see [`Eval::converged`]).
pub const LOOSE_AFTER: u32 = 8;

impl Eval {
    /// The gauges of this evaluation, made at `x`.
    #[inline]
    fn at(&self, x: Vec3) -> AtStart {
        AtStart {
            x,
            f_a: self.fa,
            f_b: self.fb,
            grad_a: self.ga,
            grad_b: self.gb,
            hess_a: self.ha,
            hess_b: self.hb,
        }
    }
    /// Strict: every component of the scaled residual ≤ tol. Loose (after [`LOOSE_AFTER`]
    /// iterations): the tangential part of the gradient residual — the normals' misalignment,
    /// which moves the overlap only to second order — need only be ≤ √tol. Without it flat
    /// face-on-face contacts of blocky SQs (N ≥ 8) spent the whole iteration budget every step:
    /// there the tangential residual falls like the (N−1)-th power of the distance to the face
    /// centre, a root Newton approaches only linearly, while overlap and normal no longer change.
    #[inline]
    fn converged(&self, tol: f64, loose: bool) -> bool {
        if self.r.amax() <= tol {
            return true;
        }
        if !loose || self.r[3].abs() > tol {
            return false;
        }
        let r1 = Vec3::new(self.r[0], self.r[1], self.r[2]);
        let gg = self.gb.norm_squared();
        if !(gg > 0.0 && gg.is_finite()) {
            return r1.amax() <= tol;
        }
        let rn = r1.dot(&self.gb) / gg.sqrt();
        let rt2 = (r1.norm_squared() - rn * rn).max(0.0);
        rn.abs() <= tol && rt2 <= tol
    }
}

/// λ that best makes ∇F_A + λ∇F_B vanish at a point (least squares, kept positive).
#[inline]
pub fn lambda_guess(ga: &Vec3, gb: &Vec3) -> f64 {
    let gg = gb.norm_squared();
    let lam = if gg > 0.0 { -ga.dot(gb) / gg } else { 1.0 };
    if lam.is_finite() && lam > 1e-6 {
        lam
    } else {
        (ga.norm() / gb.norm().max(1e-300)).clamp(1e-6, 1e6)
    }
}

/// Solve from the start point `(x, λ)`.
pub fn solve_midway<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    x_start: Vec3,
    lambda_start: f64,
    s: &MidwaySettings,
) -> MidwaySolution {
    let l = a.length_scale().min(b.length_scale());
    let mut x = x_start;
    let mut lam = lambda_start.max(1e-8);
    let mut e = evaluate(a, b, &x, lam, l);
    let mut it = 0;
    let mut converged = false;
    while it < s.max_iterations {
        if e.converged(s.tolerance, it >= LOOSE_AFTER) {
            converged = true;
            break;
        }
        it += 1;
        let j = jacobian(&e, lam, l);
        let rhs = -e.r;
        let mut accepted = false;
        if let Some(step) = solve4(&j, &rhs) {
            if step.iter().all(|v| v.is_finite()) {
                if let Some(ne) = line_search(a, b, &x, lam, l, &step, &e) {
                    (x, lam, e) = ne;
                    accepted = true;
                }
            }
        }
        if !accepted {
            // Levenberg–Marquardt: (JᵀJ + ν D) Δ = −Jᵀ R with growing ν.
            let jtj = j.transpose() * j;
            let jtr = j.transpose() * rhs;
            let scale = jtj.diagonal().amax().max(1e-300);
            let mut nu = 1e-6 * scale;
            for _ in 0..8 {
                let mut m = jtj;
                for k in 0..4 {
                    m[(k, k)] += nu;
                }
                if let Some(step) = m.cholesky().map(|c| c.solve(&jtr)) {
                    if let Some(ne) = line_search(a, b, &x, lam, l, &step, &e) {
                        (x, lam, e) = ne;
                        accepted = true;
                        break;
                    }
                }
                nu *= 100.0;
            }
        }
        if !accepted {
            // Plan B for a flat region (blocky faces nearly parallel: the Hessian vanishes near a
            // face centre, so neither Newton nor LM sees a descent direction): probe along the
            // tangential part of the residual, ± and over step lengths L/2 … L/2¹², where the
            // merit's higher-order terms take over.
            if let Some(ne) = tangential_probe(a, b, &x, l, &e) {
                (x, lam, e) = ne;
                accepted = true;
            }
        }
        if !accepted {
            break; // stalled: report not converged at the best point found
        }
    }
    if !converged && e.converged(s.tolerance, true) {
        converged = true;
    }
    MidwaySolution {
        x,
        lambda: lam,
        iterations: it,
        converged,
        residual: e.r.amax(),
        f_a: e.fa,
        f_b: e.fb,
        grad_a: e.ga,
        grad_b: e.gb,
        hessians: Some((e.ha, e.hb)),
    }
}

/// The tracked correction of [`ContactMethod::Tracked`] from last step's point `(x0, λ0)`:
/// the gauges with Hessians at x0, one Newton step (at most a tenth of the length scale, λ kept
/// positive) and values and gradients at the new point, accepted if its residual is ≤ `tol`;
/// else up to [`TRACKED_CHORD_STEPS`] chord steps the same way, while each at least halves the
/// residual. `Err` when the correction is not accepted: it carries the point and λ reached and
/// the steps taken, for the caller's full solve to go on from.
/// The solution's `at_start` holds the gauges with their Hessians at x0.
pub fn solve_tracked<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    x0: Vec3,
    lambda0: f64,
    tol: f64,
) -> Result<TrackedSolution, TrackedMiss> {
    let l = a.length_scale().min(b.length_scale());
    let lam = lambda0.max(1e-8);
    let e = eval_from(a.eval_near(&x0), b.eval_near(&x0), lam, l);
    let at_start = e.at(x0);
    let solution = |x: Vec3, lambda: f64, it: u32, r: f64, fa: f64, fb: f64, ga: Vec3, gb: Vec3| {
        TrackedSolution {
            sol: MidwaySolution {
                x,
                lambda,
                iterations: it,
                converged: true,
                residual: r,
                f_a: fa,
                f_b: fb,
                grad_a: ga,
                grad_b: gb,
                hessians: None,
            },
            at_start,
        }
    };
    // Always one step, even where the start's residual already passes: on parallel flat faces
    // (blocky SQs at rest) the residual hardly depends on where along the faces the point
    // sits, and a point carried without correction drifts there, moving the force's line of
    // action (an SQ(N10) cube resting on another tilted by 0.1 rad within 1 s).
    let j = jacobian(&e, lam, l);
    let Some(lu) = Lu4::new(&j) else {
        return Err(TrackedMiss {
            x: x0,
            lambda: lam,
            steps: 0,
        });
    };
    let step = lu.solve(&(-e.r));
    // The Newton step, then (while its residual does not pass) chord steps: the same Jacobian
    // with the new residual. Each gains about the start's relative error (|Δx| / L ≈ 1e-4 a
    // step in a bed) for one linear solve and two gradients, where another Newton step would
    // need both Hessians again. In a settled SQ(N4) bed the Newton step leaves a residual of
    // 1e-6 … 1e-8; one chord step brings 56 % of contacts to 1e-10, three 98 %.
    let (mut x, mut lam1, mut step) = (x0, lam, step);
    let mut last = f64::INFINITY;
    // The best point so far (the start, then each step's): the full solve goes on from there.
    let mut best = (x0, lam);
    for it in 1..=1 + TRACKED_CHORD_STEPS {
        let dx = Vec3::new(step[0], step[1], step[2]);
        let lam_next = lam1 + step[3];
        if !(dx.norm() <= 0.1 && lam_next > 0.0) {
            return Err(TrackedMiss {
                x,
                lambda: lam1,
                steps: it - 1,
            });
        }
        x += dx * l;
        lam1 = lam_next;
        let (fa, ga) = a.value_grad(&x);
        let (fb, gb) = b.value_grad(&x);
        let r1 = (ga + gb * lam1) * l;
        let res = Vector4::new(r1.x, r1.y, r1.z, fa - fb);
        let r = res.amax();
        if r <= tol {
            return Ok(solution(x, lam1, it, r, fa, fb, ga, gb));
        }
        if r.is_finite() && r <= last {
            best = (x, lam1);
        }
        // A chord step that does not halve the residual will not converge in time: the full
        // solve takes over, from the best point.
        if !r.is_finite() || (it > 1 && r > 0.5 * last) || it == 1 + TRACKED_CHORD_STEPS {
            return Err(TrackedMiss {
                x: best.0,
                lambda: best.1,
                steps: it,
            });
        }
        last = r;
        step = lu.solve(&(-res));
    }
    Err(TrackedMiss {
        x: best.0,
        lambda: best.1,
        steps: 1 + TRACKED_CHORD_STEPS,
    })
}

/// Where a tracked correction that was not accepted stopped, and the Newton and chord steps it
/// took.
#[derive(Clone, Copy, Debug)]
pub struct TrackedMiss {
    pub x: Vec3,
    pub lambda: f64,
    pub steps: u32,
}

/// The gauges at the tracked method's start point (for the curvature).
#[derive(Clone, Copy, Debug)]
pub struct AtStart {
    pub x: Vec3,
    pub f_a: f64,
    pub f_b: f64,
    pub grad_a: Vec3,
    pub grad_b: Vec3,
    pub hess_a: Mat3,
    pub hess_b: Mat3,
}

#[derive(Clone, Copy, Debug)]
pub struct TrackedSolution {
    pub sol: MidwaySolution,
    pub at_start: AtStart,
}

/// The Newton system's Jacobian in the scaled unknowns (X / L, λ).
#[inline]
fn jacobian(e: &Eval, lam: f64, l: f64) -> Matrix4<f64> {
    let h = (e.ha + e.hb * lam) * (l * l);
    let gbl = e.gb * l;
    let dg = (e.ga - e.gb) * l;
    let mut j = Matrix4::zeros();
    for r in 0..3 {
        for c in 0..3 {
            j[(r, c)] = h[(r, c)];
        }
        j[(r, 3)] = gbl[r];
        j[(3, r)] = dg[r];
    }
    j
}

/// Probe the merit along ± the tangential (to ∇F_B) part of the residual's gradient part.
#[inline]
fn tangential_probe<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    x: &Vec3,
    l: f64,
    e: &Eval,
) -> Option<(Vec3, f64, Eval)> {
    let r1 = Vec3::new(e.r[0], e.r[1], e.r[2]);
    let nb = e.gb.normalize();
    let t = r1 - nb * r1.dot(&nb);
    let tn = t.norm();
    if !(tn > 0.0 && tn.is_finite() && nb.iter().all(|v| v.is_finite())) {
        return None;
    }
    let d = t / tn;
    let mut h = 0.5;
    for _ in 0..12 {
        for sgn in [1.0, -1.0] {
            let mut xn = x + d * (sgn * h * l);
            // Back onto F_A = F_B by a Newton step along the normal (the tilt of nearly
            // parallel faces changes F_A − F_B at first order in the tangential move).
            let (fa, ga) = a.value_grad(&xn);
            let (fb, gb) = b.value_grad(&xn);
            let slope = (ga - gb).dot(&nb);
            if slope.abs() > 0.0 {
                xn -= nb * ((fa - fb) / slope);
            }
            let (_, ga) = a.value_grad(&xn);
            let (_, gb) = b.value_grad(&xn);
            let ln = lambda_guess(&ga, &gb);
            let ne = evaluate(a, b, &xn, ln, l);
            if ne.merit.is_finite() && ne.merit < e.merit {
                return Some((xn, ln, ne));
            }
        }
        h *= 0.5;
    }
    None
}

/// Backtracking on the merit with the step limited to half a length scale and λ kept positive.
#[inline]
fn line_search<A: ConvexGauge + ?Sized, B: ConvexGauge + ?Sized>(
    a: &A,
    b: &B,
    x: &Vec3,
    lam: f64,
    l: f64,
    step: &Vector4<f64>,
    e: &Eval,
) -> Option<(Vec3, f64, Eval)> {
    let dx = Vec3::new(step[0], step[1], step[2]);
    let mut alpha: f64 = 1.0;
    let dxn = dx.norm();
    // Half a length scale of the bodies scaled to the current level set (the gauges are
    // homogeneous: the level set F = t is the body scaled by 1 + t), so that a start far
    // outside a small body is not crawled from at L/2 per iteration.
    let cap = 0.5 * (1.0 + e.fa.max(e.fb)).max(1.0);
    if dxn > cap {
        alpha = cap / dxn;
    }
    if lam + alpha * step[3] <= 0.0 {
        alpha = alpha.min(0.5 * lam / (-step[3]));
    }
    for _ in 0..12 {
        let xn = x + dx * (alpha * l);
        let ln = lam + alpha * step[3];
        let ne = evaluate(a, b, &xn, ln, l);
        if ne.merit.is_finite() && ne.merit < e.merit * (1.0 - 1e-4 * alpha) {
            return Some((xn, ln, ne));
        }
        alpha *= 0.5;
    }
    None
}
