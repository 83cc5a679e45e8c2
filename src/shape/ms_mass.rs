//! Volume, centroid and inertia of a union of spheres (multi-sphere clusters), to quadrature
//! precision.
//!
//! # Method
//!
//! The union `U` of the spheres is bounded by the *exposed* parts of the sphere surfaces. For a
//! homogeneous polynomial `p` of degree `k` the divergence theorem applied to the field
//! `x p(x) / (3 + k)` gives
//!
//! ```text
//! ∫_U p dV = 1/(3 + k) ∮_∂U p(x) (x·n) dA,
//! ```
//!
//! used with `p = 1`, `x_j` and `x_j x_k` for the volume, first and second moments (about a
//! reference point near the centroid, then shifted: `S = ∫(x − c)(x − c)ᵀ dV`,
//! `I = tr(S)·1 − S`). On sphere `i` (centre `c_i`, radius `R`) a surface point is
//! `x = c_i + R n` with `n = (sinθ cosφ, sinθ sinφ, cosθ)` and `dA = R² dΩ`, so every surface
//! integrand is a polynomial of degree ≤ 3 in `n`. The only quadrature needed is therefore that of
//! the 20 angular moments `∫ n_x^p n_y^q n_z^r dΩ` (`p + q + r ≤ 3`) over the exposed part of each
//! sphere; volume and moments follow from them exactly (`moments_about`).
//!
//! Every other sphere `j` that intersects sphere `i` (`D = |c_j − c_i| < R_i + R_j`) covers the
//! spherical cap `{n : n·u > cos α}` of it, with `u = (c_j − c_i)/D` and
//! `cos α = (R_i² + D² − R_j²) / (2 R_i D)` (no cap if `cos α ≥ 1`). A sphere with
//! `cos α ≤ −1` for some `j` (inside sphere `j`, including internal tangency), the smaller of two
//! concentric spheres and the higher-index copy of exact duplicates have no exposed surface.
//! Caps contained in another cap of the same sphere are dropped (the union is unchanged).
//!
//! For a fixed polar angle θ the part of the latitude circle covered by one cap is the interval
//! `φ_u ± arccos t`, `t = (cos α − cosθ u_z) / (sinθ ρ)`, `ρ = (u_x² + u_y²)^½` (`t ≤ −1`: the
//! whole circle, `t ≥ 1`: none). The union of these intervals is formed mod 2π and the monomials
//! `cos^p φ sin^q φ` are integrated over its complement *in closed form*, so the φ-integration is
//! exact.
//!
//! The remaining θ-integrand is piecewise analytic. [0, π] is split where its form changes:
//! where a cap starts or stops touching the latitude circles or starts covering them whole
//! (θ = θ_u ± α folded into [0, π]) and at the polar angles of the points where the boundary
//! circles of two caps cross (points strictly inside a third cap are irrelevant and skipped).
//! Each piece gets an `order`-point Gauss–Legendre rule. At a piece end where a cap's
//! `arccos t` has its square-root singularity the substitution `θ − a ∝ (1 − cos s)` (both ends:
//! `θ = a + (b − a)(1 − cos s)/2`, `s ∈ [0, π]`) makes the integrand analytic again; other ends
//! (crossing points, poles of fully exposed circles) keep the plain linear map. The integrand's
//! singularities, as an analytic function of θ, are all real (`t = ±1` at θ = ±θ_u ± α mod 2π,
//! and the poles), so a piece is further subdivided geometrically towards any such point that
//! lies outside it closer than half its length (e.g. a cap circle passing near a pole, or two
//! near-coincident breakpoints). The θ-quadrature then converges geometrically at a rate that
//! does not depend on the configuration, and is the only error source besides rounding: at
//! order 24 the results agree with order 96 to ~1e-15 on random and lattice clusters.
//!
//! # Error estimate
//!
//! The same pieces are integrated a second time with half the order (`max(order/2, 1)`), and
//! [`UnionMassProperties::rel_error_estimate`] is the larger of the relative differences of the
//! volume and of the inertia tensor (Frobenius norm) between the two results. Because the
//! convergence is geometric this is in effect the error of the half-order result, a safe (very
//! pessimistic) bound for the returned full-order one.
//!
//! # Cost
//!
//! `O(n²)` distance checks, plus per sphere `O(m²)` work on its `m` relevant caps (crossing
//! points) and `O(pieces · order · m log m)` for the quadrature. MS(125) takes a few tens of
//! milliseconds, MS(729) about a second (order 24, release build, one core).

use crate::math::{Mat3, Vec3};
use std::f64::consts::{PI, TAU};

/// Mass properties (per unit density) of a union of spheres.
#[derive(Clone, Debug)]
pub struct UnionMassProperties {
    pub volume: f64,
    pub centroid: Vec3,
    /// Inertia tensor per unit density about the centroid, in the input frame.
    pub inertia: Mat3,
    /// Estimated relative error of volume and inertia (difference between the result at the
    /// requested quadrature order and at half that order, relative).
    pub rel_error_estimate: f64,
}

/// Volume, centroid and inertia tensor (per unit density, about the centroid) of the union of
/// the spheres `(centres[i], radii[i])`.
///
/// Spheres may overlap, be tangent, lie inside one another or be exact duplicates; overlapping
/// regions count once. Spheres with a non-positive or non-finite radius are ignored.
///
/// `order`: Gauss–Legendre points per sub-interval of the polar-angle integration (e.g. 24);
/// values below 1 are treated as 1. The pieces of the polar-angle range are split further where
/// needed (see the `shape::ms_mass` module documentation for the method), so the total number of
/// nodes grows with the complexity of the cluster.
///
/// `rel_error_estimate` is the relative difference (volume and inertia, whichever is larger)
/// between the results at `order` and at `order / 2`; since the quadrature converges
/// geometrically the true error of the returned result is normally far below it.
///
/// # Panics
/// If `centres` and `radii` differ in length.
pub fn union_mass_properties(centres: &[Vec3], radii: &[f64], order: usize) -> UnionMassProperties {
    assert_eq!(
        centres.len(),
        radii.len(),
        "union_mass_properties: one radius per centre is required"
    );
    let order = order.max(1);
    let rule_hi = Rule::new(order);
    let rule_lo = Rule::new((order / 2).max(1));

    let live: Vec<usize> = (0..radii.len())
        .filter(|&i| radii[i].is_finite() && radii[i] > 0.0)
        .collect();

    let mut hi = Vec::with_capacity(live.len());
    let mut lo = Vec::with_capacity(live.len());
    let mut work = Workspace::default();
    for &i in &live {
        let [m_hi, m_lo] = if collect_caps(i, &live, centres, radii, &mut work) {
            integrate_exposed(&mut work, [&rule_hi, &rule_lo])
        } else {
            [ZERO_MOMENTS; 2]
        };
        hi.push((i, m_hi));
        lo.push((i, m_lo));
    }

    let (volume, centroid, inertia) = assemble(&hi, centres, radii);
    let (volume_lo, _, inertia_lo) = assemble(&lo, centres, radii);
    let rel_volume = if volume != 0.0 {
        ((volume - volume_lo) / volume).abs()
    } else {
        volume_lo.abs()
    };
    let norm = inertia.norm();
    let rel_inertia = if norm != 0.0 {
        (inertia - inertia_lo).norm() / norm
    } else {
        inertia_lo.norm()
    };
    let rel_error_estimate = rel_volume.max(rel_inertia);
    UnionMassProperties {
        volume,
        centroid,
        inertia,
        rel_error_estimate,
    }
}

/// `m[p][q][r] = ∫_exposed n_x^p n_y^q n_z^r dΩ` for `p + q + r ≤ 3` (other entries unused).
type Moments = [[[f64; 4]; 4]; 4];

const ZERO_MOMENTS: Moments = [[[0.0; 4]; 4]; 4];

/// The `(p, q)` exponents of `cos^p φ sin^q φ`, `p + q ≤ 3`, in the order of `add_arc`.
const PQ: [(usize, usize); 10] = [
    (0, 0),
    (1, 0),
    (0, 1),
    (2, 0),
    (1, 1),
    (0, 2),
    (3, 0),
    (2, 1),
    (1, 2),
    (0, 3),
];

/// `∫_0^{2π} cos^p φ sin^q φ dφ` in the order of `PQ`.
const FULL_CIRCLE: [f64; 10] = [TAU, 0.0, 0.0, PI, 0.0, PI, 0.0, 0.0, 0.0, 0.0];

/// One node of the substituted rule on a unit sub-interval: `θ = a + (b − a) f = b − (b − a) g`,
/// weight `(b − a) w` (Gauss–Legendre weight times the Jacobian of the substitution).
#[derive(Clone, Copy, Debug)]
struct Node {
    f: f64,
    g: f64,
    w: f64,
}

/// Gauss–Legendre nodes and weights on [−1, 1] (Newton iteration on the three-term recurrence).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = vec![(0.0, 0.0); n];
    let nf = n as f64;
    for i in 0..n.div_ceil(2) {
        let mut x = (PI * (i as f64 + 0.75) / (nf + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let kf = k as f64;
                let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
                p0 = p1;
                p1 = p2;
            }
            dp = nf * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() <= 1e-16 {
                break;
            }
        }
        // Derivative at the converged root, for the weight.
        let (mut p0, mut p1) = (1.0, x);
        for k in 2..=n {
            let kf = k as f64;
            let p2 = ((2.0 * kf - 1.0) * x * p1 - (kf - 1.0) * p0) / kf;
            p0 = p1;
            p1 = p2;
        }
        if n > 1 {
            dp = nf * (x * p1 - p0) / (x * x - 1.0);
        }
        let w = 2.0 / ((1.0 - x * x) * dp * dp);
        out[i] = (-x, w);
        out[n - 1 - i] = (x, w);
    }
    out
}

/// The `order`-point rule on a sub-interval `[a, b]`, in four variants by which ends carry a
/// square-root singularity (each node as fractions of `b − a` from both ends, and a weight per
/// unit `b − a`). With `x ∈ [−1, 1]` the Gauss–Legendre variable and `s = π(x + 1)/2`:
///
/// * both ends: `θ = a + (b − a)(1 − cos s)/2`,
/// * left end only: `θ = a + (b − a)(1 − cos(s/2))` (right end: mirrored),
/// * neither: `θ = a + (b − a)(x + 1)/2`.
///
/// `θ − a ∝ s²` near a singular end, so `(θ − a)^½` becomes analytic in `s`.
struct Rule {
    both: Vec<Node>,
    left: Vec<Node>,
    right: Vec<Node>,
    plain: Vec<Node>,
}

impl Rule {
    fn new(order: usize) -> Rule {
        let gl = gauss_legendre(order);
        let map = |f: &dyn Fn(f64, f64) -> Node| gl.iter().map(|&(x, w)| f(x, w)).collect();
        let both = map(&|x, w| {
            let s = 0.5 * PI * (x + 1.0);
            let (sh, ch) = (0.5 * s).sin_cos();
            Node {
                f: sh * sh,
                g: ch * ch,
                w: w * 0.25 * PI * s.sin(),
            }
        });
        let left: Vec<Node> = map(&|x, w| {
            let s = 0.5 * PI * (x + 1.0);
            let sq = (0.25 * s).sin();
            Node {
                f: 2.0 * sq * sq,
                g: (0.5 * s).cos(),
                w: w * 0.25 * PI * (0.5 * s).sin(),
            }
        });
        let right = left
            .iter()
            .map(|n| Node {
                f: n.g,
                g: n.f,
                w: n.w,
            })
            .collect();
        let plain = map(&|x, w| Node {
            f: 0.5 * (1.0 + x),
            g: 0.5 * (1.0 - x),
            w: 0.5 * w,
        });
        Rule {
            both,
            left,
            right,
            plain,
        }
    }

    fn nodes(&self, singular_a: bool, singular_b: bool) -> &[Node] {
        match (singular_a, singular_b) {
            (true, true) => &self.both,
            (true, false) => &self.left,
            (false, true) => &self.right,
            (false, false) => &self.plain,
        }
    }
}

/// The cap `{n : n·u > cos α}` that another sphere covers on the current sphere.
#[derive(Clone, Copy, Debug)]
struct Cap {
    u: Vec3,
    cos_a: f64,
    sin_a: f64,
    alpha: f64,
    theta_u: f64,
    phi_u: f64,
    rho: f64,
}

#[derive(Default)]
struct Workspace {
    caps: Vec<Cap>,
    kept: Vec<Cap>,
    active: Vec<Cap>,
    breaks: Vec<f64>,
    arcs: Vec<(f64, f64)>,
    stack: Vec<(f64, f64)>,
}

/// Fills `work.kept` with the relevant caps on sphere `i`; returns `false` if sphere `i` has no
/// exposed surface (inside another sphere, or a higher-index duplicate).
fn collect_caps(
    i: usize,
    live: &[usize],
    centres: &[Vec3],
    radii: &[f64],
    work: &mut Workspace,
) -> bool {
    let (ci, ri) = (centres[i], radii[i]);
    work.caps.clear();
    for &j in live {
        if j == i {
            continue;
        }
        let rj = radii[j];
        let dv = centres[j] - ci;
        let d = dv.norm();
        if d == 0.0 {
            if rj > ri || (rj == ri && j < i) {
                return false;
            }
            continue;
        }
        if d >= ri + rj {
            continue;
        }
        let cos_a = ((ri - rj) * (ri + rj) + d * d) / (2.0 * ri * d);
        if cos_a >= 1.0 {
            continue;
        }
        if cos_a <= -1.0 {
            return false;
        }
        let u = dv / d;
        let alpha = cos_a.acos();
        let rho = u.x.hypot(u.y);
        work.caps.push(Cap {
            u,
            cos_a,
            sin_a: alpha.sin(),
            alpha,
            theta_u: rho.atan2(u.z),
            phi_u: u.y.atan2(u.x),
            rho,
        });
    }
    // Drop caps contained in a larger one: B ⊂ A iff angle(u_A, u_B) ≤ α_A − α_B.
    work.caps.sort_by(|a, b| b.alpha.total_cmp(&a.alpha));
    work.kept.clear();
    for cap in &work.caps {
        let inside = work.kept.iter().any(|k| {
            k.u.dot(&cap.u) >= k.cos_a * cap.cos_a + k.sin_a * cap.sin_a && k.alpha >= cap.alpha
        });
        if !inside {
            work.kept.push(*cap);
        }
    }
    true
}

/// Folds an angle into [0, π] (polar angle of the point at that signed arc from the north pole
/// along a meridian).
fn fold(x: f64) -> f64 {
    let x = x.abs();
    if x > PI {
        (TAU - x).max(0.0)
    } else {
        x
    }
}

/// Points where the boundary circles of two caps cross (0, 1 or 2 of them).
fn circle_intersections(c1: &Cap, c2: &Cap) -> ([Vec3; 2], usize) {
    let none = ([Vec3::zeros(); 2], 0);
    let g = c1.u.dot(&c2.u);
    let cr = c1.u.cross(&c2.u);
    let sg = cr.norm();
    if sg < 1e-14 || c1.sin_a == 0.0 {
        return none;
    }
    // Spherical law of cosines in the triangle (u1, u2, P): angle β at u1.
    let cos_b = (c2.cos_a - c1.cos_a * g) / (c1.sin_a * sg);
    if cos_b.is_nan() || cos_b.abs() > 1.0 + 1e-12 {
        return none;
    }
    let cos_b = cos_b.clamp(-1.0, 1.0);
    let sin_b = (1.0 - cos_b * cos_b).sqrt();
    let e1 = (c2.u - g * c1.u) / sg;
    let e2 = cr / sg;
    let base = c1.cos_a * c1.u + c1.sin_a * cos_b * e1;
    let off = c1.sin_a * sin_b * e2;
    if sin_b == 0.0 {
        ([base, base], 1)
    } else {
        ([base + off, base - off], 2)
    }
}

/// Breakpoints of the θ-integration for the caps in `work.kept`, sorted, in `work.breaks`.
fn breakpoints(work: &mut Workspace) {
    /// A crossing point is ignored if it lies this far (in n·u) inside a third cap.
    const INSIDE_MARGIN: f64 = 1e-10;
    let caps = &work.kept;
    let breaks = &mut work.breaks;
    breaks.clear();
    breaks.push(0.0);
    breaks.push(PI);
    for c in caps {
        breaks.push(fold(c.theta_u - c.alpha));
        breaks.push(fold(c.theta_u + c.alpha));
    }
    for a in 0..caps.len() {
        for b in a + 1..caps.len() {
            let (pts, n) = circle_intersections(&caps[a], &caps[b]);
            for p in &pts[..n] {
                let covered = caps
                    .iter()
                    .enumerate()
                    .any(|(k, c)| k != a && k != b && p.dot(&c.u) > c.cos_a + INSIDE_MARGIN);
                if !covered {
                    breaks.push(p.x.hypot(p.y).atan2(p.z).clamp(0.0, PI));
                }
            }
        }
    }
    breaks.sort_by(f64::total_cmp);
    breaks.dedup();
}

/// Sub-intervals are graded so that none is longer than this multiple of its distance to the
/// nearest singularity of its integrand that is not at one of its ends.
const GRADING: f64 = 2.0;

/// Singular points closer than this to a sub-interval end are treated as at that end.
const END_TOL: f64 = 1e-12;

/// Where the polar-angle integrand contributed by `cap` can be singular (as an analytic function
/// of θ): where `t = ±1` (θ = ±θ_u ± α mod 2π) and at the poles (`t` has a pole there).
fn singular_points(cap: &Cap) -> impl Iterator<Item = f64> {
    let (tu, al) = (cap.theta_u, cap.alpha);
    [tu - al, tu + al, al - tu, -al - tu]
        .into_iter()
        .flat_map(|x| [x - TAU, x, x + TAU])
        .chain([-PI, 0.0, PI, TAU])
}

/// Exposed angular moments of the current sphere (caps in `work.kept`) for both rules.
fn integrate_exposed(work: &mut Workspace, rules: [&Rule; 2]) -> [Moments; 2] {
    let mut out = [ZERO_MOMENTS; 2];
    breakpoints(work);
    let Workspace {
        kept,
        active,
        breaks,
        arcs,
        stack,
        ..
    } = work;
    'pieces: for piece in breaks.windows(2) {
        let (a, b) = (piece[0], piece[1]);
        if b <= a {
            continue;
        }
        // Caps touching the latitude circles of this piece; a cap covering them whole empties it.
        let mid = 0.5 * (a + b);
        active.clear();
        for c in kept.iter() {
            if (mid - c.theta_u).abs() < c.alpha {
                if mid + c.theta_u < c.alpha || mid + c.theta_u > TAU - c.alpha {
                    continue 'pieces;
                }
                active.push(*c);
            }
        }
        // Square-root singularities at the ends, and distances to the nearest other ones.
        let (mut sing_a, mut sing_b) = (false, false);
        let (mut dl, mut dr) = (f64::INFINITY, f64::INFINITY);
        for x in active.iter().flat_map(singular_points) {
            if (x - a).abs() <= END_TOL {
                sing_a = true;
            } else if (x - b).abs() <= END_TOL {
                sing_b = true;
            } else if x < a {
                dl = dl.min(a - x);
            } else if x > b {
                dr = dr.min(x - b);
            }
        }
        // Geometric grading towards the singularities outside the piece: a sub-piece is
        // integrated once its length is at most GRADING times its distance to every singular
        // point that is not one of its own (substituted) ends.
        // (NaN entries never compare, so they drop out.)
        let others = [
            a - dl,
            b + dr,
            if sing_a { a } else { f64::NAN },
            if sing_b { b } else { f64::NAN },
        ];
        stack.clear();
        stack.push((a, b));
        while let Some((lo, hi)) = stack.pop() {
            let (sa, sb) = (sing_a && lo == a, sing_b && hi == b);
            let h = hi - lo;
            let nearest_left = others
                .iter()
                .filter(|&&x| x < lo)
                .fold(f64::NEG_INFINITY, |m, &x| m.max(x));
            let nearest_right = others
                .iter()
                .filter(|&&x| x > hi)
                .fold(f64::INFINITY, |m, &x| m.min(x));
            let (dl, dr) = (lo - nearest_left, nearest_right - hi);
            if h > GRADING * dl.min(dr) {
                let m = if dl <= dr {
                    lo + (GRADING * dl).min(0.5 * h)
                } else {
                    hi - (GRADING * dr).min(0.5 * h)
                };
                stack.push((lo, m));
                stack.push((m, hi));
                continue;
            }
            for (moments, rule) in out.iter_mut().zip(rules) {
                for node in rule.nodes(sa, sb) {
                    let theta = if node.f <= 0.5 {
                        lo + h * node.f
                    } else {
                        hi - h * node.g
                    };
                    let (st, ct) = theta.sin_cos();
                    if let Some(phi) = exposed_arc_integrals(active, st, ct, arcs) {
                        accumulate(moments, &phi, st, ct, h * node.w);
                    }
                }
            }
        }
    }
    out
}

/// `∫ cos^p φ sin^q φ dφ` over the exposed part of the latitude circle (sinθ = `st`,
/// cosθ = `ct`), in the order of `PQ`; `None` if it is wholly covered.
fn exposed_arc_integrals(
    caps: &[Cap],
    st: f64,
    ct: f64,
    arcs: &mut Vec<(f64, f64)>,
) -> Option<[f64; 10]> {
    arcs.clear();
    for c in caps {
        // Covered where sinθ ρ cos(φ − φ_u) > cos α − cosθ u_z.
        let num = c.cos_a - ct * c.u.z;
        let den = st * c.rho;
        if num >= den {
            continue;
        }
        if num <= -den {
            return None;
        }
        let w = (num / den).acos();
        let start = (c.phi_u - w).rem_euclid(TAU);
        let end = start + 2.0 * w;
        if end > TAU {
            arcs.push((start, TAU));
            arcs.push((0.0, end - TAU));
        } else {
            arcs.push((start, end));
        }
    }
    if arcs.is_empty() {
        return Some(FULL_CIRCLE);
    }
    arcs.sort_by(|x, y| x.0.total_cmp(&y.0));
    let mut sum = [0.0; 10];
    let mut cursor = 0.0;
    let mut any = false;
    for &(s, e) in arcs.iter() {
        if s > cursor {
            add_arc(&mut sum, cursor, s);
            any = true;
        }
        cursor = f64::max(cursor, e);
    }
    if cursor < TAU {
        add_arc(&mut sum, cursor, TAU);
        any = true;
    }
    any.then_some(sum)
}

/// Adds `∫_a^b cos^p φ sin^q φ dφ` (closed form, order of `PQ`) to `sum`.
fn add_arc(sum: &mut [f64; 10], a: f64, b: f64) {
    let (sa, ca) = a.sin_cos();
    let (sb, cb) = b.sin_cos();
    let len = b - a;
    let d_sc = 0.5 * (sb * cb - sa * ca);
    let (sa3, sb3, ca3, cb3) = (sa * sa * sa, sb * sb * sb, ca * ca * ca, cb * cb * cb);
    sum[0] += len;
    sum[1] += sb - sa;
    sum[2] += ca - cb;
    sum[3] += 0.5 * len + d_sc;
    sum[4] += 0.5 * (sb - sa) * (sb + sa);
    sum[5] += 0.5 * len - d_sc;
    sum[6] += (sb - sa) - (sb3 - sa3) / 3.0;
    sum[7] += (ca3 - cb3) / 3.0;
    sum[8] += (sb3 - sa3) / 3.0;
    sum[9] += (ca - cb) - (ca3 - cb3) / 3.0;
}

/// Adds one θ-node: `dΩ = sinθ dθ dφ`, `n_x^p n_y^q n_z^r = sinθ^(p+q) cosθ^r cos^p φ sin^q φ`.
fn accumulate(m: &mut Moments, phi: &[f64; 10], st: f64, ct: f64, w: f64) {
    let sp = [1.0, st, st * st, st * st * st, st * st * st * st];
    let zp = [1.0, ct, ct * ct, ct * ct * ct];
    for (&(p, q), &f) in PQ.iter().zip(phi) {
        let base = w * sp[1 + p + q] * f;
        for (r, z) in zp.iter().enumerate().take(4 - p - q) {
            m[p][q][r] += base * z;
        }
    }
}

/// The angular moment `∫ n_a n_b … dΩ` for the axis indices in `axes`.
fn mono(m: &Moments, axes: &[usize]) -> f64 {
    let mut e = [0; 3];
    for &a in axes {
        e[a] += 1;
    }
    m[e[0]][e[1]][e[2]]
}

/// Volume, first moment and second-moment tensor `∫ (x − o)(x − o)ᵀ dV` about `o` from the
/// exposed angular moments of each sphere. With `x − o = c + R n`, `c = c_i − o`:
///
/// ```text
/// V = Σ R²/3 A,   F = Σ R²/4 (c A + R B),   S = Σ R²/5 (c cᵀ A + R (c Bᵀ + B cᵀ) + R² C),
/// A = c·M1 + R M0,   B_j = c_a M2_ja + R M1_j,   C_jk = c_a M3_jka + R M2_jk.
/// ```
fn moments_about(
    spheres: &[(usize, Moments)],
    centres: &[Vec3],
    radii: &[f64],
    o: &Vec3,
) -> (f64, Vec3, Mat3) {
    let mut vol = 0.0;
    let mut first = Vec3::zeros();
    let mut second = Mat3::zeros();
    for (i, m) in spheres {
        let c = centres[*i] - o;
        let r = radii[*i];
        let m0 = m[0][0][0];
        let m1 = Vec3::from_fn(|j, _| mono(m, &[j]));
        let m2 = Mat3::from_fn(|j, k| mono(m, &[j, k]));
        let a = c.dot(&m1) + r * m0;
        let b = m2 * c + r * m1;
        let cm = Mat3::from_fn(|j, k| {
            (0..3).map(|l| c[l] * mono(m, &[j, k, l])).sum::<f64>() + r * m2[(j, k)]
        });
        let r2 = r * r;
        vol += r2 / 3.0 * a;
        first += r2 / 4.0 * (c * a + r * b);
        second += r2 / 5.0
            * (c * c.transpose() * a + r * (c * b.transpose() + b * c.transpose()) + r2 * cm);
    }
    (vol, first, second)
}

/// Volume, centroid and inertia tensor about the centroid from the per-sphere angular moments.
fn assemble(spheres: &[(usize, Moments)], centres: &[Vec3], radii: &[f64]) -> (f64, Vec3, Mat3) {
    // Reference point near the centroid (radius³-weighted mean) to limit cancellation.
    let (mut wsum, mut o) = (0.0, Vec3::zeros());
    for (i, _) in spheres {
        let w = radii[*i].powi(3);
        wsum += w;
        o += w * centres[*i];
    }
    if wsum == 0.0 {
        return (0.0, Vec3::zeros(), Mat3::zeros());
    }
    o /= wsum;
    let (vol, first, _) = moments_about(spheres, centres, radii, &o);
    if vol <= 0.0 {
        return (vol, o, Mat3::zeros());
    }
    let centroid = o + first / vol;
    let (vol, first, second) = moments_about(spheres, centres, radii, &centroid);
    let s = second - first * first.transpose() / vol;
    let s = 0.5 * (s + s.transpose());
    let inertia = Mat3::identity() * s.trace() - s;
    (vol, centroid + first / vol, inertia)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs()
    }

    fn mat_rel(a: &Mat3, b: &Mat3) -> f64 {
        (a - b).norm() / b.norm()
    }

    fn sphere_vol(r: f64) -> f64 {
        4.0 / 3.0 * PI * r.powi(3)
    }

    /// Volume, first moment and second-moment tensor (about the origin) of a body.
    #[derive(Clone, Copy, Debug)]
    struct Body {
        v: f64,
        f: Vec3,
        s: Mat3,
    }

    impl Body {
        fn sphere(c: Vec3, r: f64) -> Body {
            let v = sphere_vol(r);
            Body {
                v,
                f: v * c,
                s: v * c * c.transpose() + Mat3::identity() * (v * r * r / 5.0),
            }
        }
        /// The part `z ≥ h` (z along the unit axis `e`, measured from `c`) of the ball (c, r),
        /// by disc slices: area π(r² − z²), ∫x² over a disc of radius a = π a⁴/4.
        fn cap(c: Vec3, r: f64, e: Vec3, h: f64) -> Body {
            let r2 = r * r;
            let prim = |z: f64| -> [f64; 4] {
                [
                    PI * (r2 * z - z.powi(3) / 3.0),
                    PI * (r2 * z * z / 2.0 - z.powi(4) / 4.0),
                    PI * (r2 * z.powi(3) / 3.0 - z.powi(5) / 5.0),
                    PI / 4.0 * (r2 * r2 * z - 2.0 * r2 * z.powi(3) / 3.0 + z.powi(5) / 5.0),
                ]
            };
            let (pr, ph) = (prim(r), prim(h));
            let [v, mz, szz, sxx] = [0, 1, 2, 3].map(|k| pr[k] - ph[k]);
            let ee = e * e.transpose();
            let local = (Mat3::identity() - ee) * sxx + ee * szz;
            let fl = e * mz;
            Body {
                v,
                f: v * c + fl,
                s: v * c * c.transpose() + c * fl.transpose() + fl * c.transpose() + local,
            }
        }
        fn add(self, o: Body, sign: f64) -> Body {
            Body {
                v: self.v + sign * o.v,
                f: self.f + sign * o.f,
                s: self.s + sign * o.s,
            }
        }
        fn props(&self) -> (f64, Vec3, Mat3) {
            let c = self.f / self.v;
            let s = self.s - self.v * c * c.transpose();
            (self.v, c, Mat3::identity() * s.trace() - s)
        }
    }

    /// The lens (intersection) of two intersecting balls from two cap slices, checked against
    /// the closed-form lens volume.
    fn lens(c1: Vec3, r1: f64, c2: Vec3, r2: f64) -> Body {
        let dv = c2 - c1;
        let d = dv.norm();
        let e = dv / d;
        let h1 = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
        let h2 = d - h1;
        let lens = Body::cap(c1, r1, e, h1).add(Body::cap(c2, r2, -e, h2), 1.0);
        let v_lens = PI
            * (r1 + r2 - d).powi(2)
            * (d * d + 2.0 * d * r2 - 3.0 * r2 * r2 + 2.0 * d * r1 + 6.0 * r1 * r2 - 3.0 * r1 * r1)
            / (12.0 * d);
        assert!(rel(lens.v, v_lens) < 1e-12, "{} vs {}", lens.v, v_lens);
        lens
    }

    /// Union of two intersecting balls: V1 + V2 − lens, moments likewise.
    fn two_sphere_union(c1: Vec3, r1: f64, c2: Vec3, r2: f64) -> (f64, Vec3, Mat3) {
        Body::sphere(c1, r1)
            .add(Body::sphere(c2, r2), 1.0)
            .add(lens(c1, r1, c2, r2), -1.0)
            .props()
    }

    /// Brute force: midpoint rule on an `n × n` grid in x-y, exact union of z-intervals on each
    /// vertical line. Returns (volume, centroid, inertia about the centroid).
    fn brute_force(centres: &[Vec3], radii: &[f64], n: usize) -> (f64, Vec3, Mat3) {
        let lo = centres
            .iter()
            .zip(radii)
            .fold(Vec3::repeat(f64::INFINITY), |m, (c, r)| {
                m.inf(&(c - Vec3::repeat(*r)))
            });
        let hi = centres
            .iter()
            .zip(radii)
            .fold(Vec3::repeat(f64::NEG_INFINITY), |m, (c, r)| {
                m.sup(&(c + Vec3::repeat(*r)))
            });
        let o = 0.5 * (lo + hi);
        let (hx, hy) = ((hi.x - lo.x) / n as f64, (hi.y - lo.y) / n as f64);
        let (mut v, mut f, mut s) = (0.0, Vec3::zeros(), Mat3::zeros());
        let mut col = Vec::new();
        let mut iv: Vec<(f64, f64)> = Vec::new();
        for ix in 0..n {
            let x = lo.x + (ix as f64 + 0.5) * hx;
            col.clear();
            for (c, r) in centres.iter().zip(radii) {
                let q = r * r - (x - c.x).powi(2);
                if q > 0.0 {
                    col.push((c.y, c.z, q));
                }
            }
            for iy in 0..n {
                let y = lo.y + (iy as f64 + 0.5) * hy;
                iv.clear();
                for &(cy, cz, q) in &col {
                    let q2 = q - (y - cy).powi(2);
                    if q2 > 0.0 {
                        let h = q2.sqrt();
                        iv.push((cz - h - o.z, cz + h - o.z));
                    }
                }
                if iv.is_empty() {
                    continue;
                }
                iv.sort_by(|a, b| a.0.total_cmp(&b.0));
                let (mut l, mut z1, mut z2) = (0.0, 0.0, 0.0);
                let (mut a, mut b) = iv[0];
                for &(p, q) in iv[1..].iter().chain(std::iter::once(&(f64::INFINITY, 0.0))) {
                    if p > b {
                        l += b - a;
                        z1 += (b * b - a * a) / 2.0;
                        z2 += (b.powi(3) - a.powi(3)) / 3.0;
                        a = p;
                        b = q;
                    } else {
                        b = b.max(q);
                    }
                }
                let (xr, yr) = (x - o.x, y - o.y);
                v += l;
                f += Vec3::new(xr * l, yr * l, z1);
                s += Mat3::new(
                    xr * xr * l,
                    xr * yr * l,
                    xr * z1,
                    xr * yr * l,
                    yr * yr * l,
                    yr * z1,
                    xr * z1,
                    yr * z1,
                    z2,
                );
            }
        }
        let da = hx * hy;
        let (v, f, s) = (v * da, f * da, s * da);
        let c = f / v;
        let s = s - v * c * c.transpose();
        (v, o + c, Mat3::identity() * s.trace() - s)
    }

    fn cube_cluster(k: usize) -> (Vec<Vec3>, Vec<f64>) {
        let d = 2e-3;
        let r = d / 4.0;
        let e = d / 2.0 - d / 4.0;
        let step = 2.0 * e / (k - 1) as f64;
        let mut c = Vec::new();
        for i in 0..k {
            for j in 0..k {
                for l in 0..k {
                    c.push(Vec3::new(
                        -e + i as f64 * step,
                        -e + j as f64 * step,
                        -e + l as f64 * step,
                    ));
                }
            }
        }
        let n = c.len();
        (c, vec![r; n])
    }

    /// A small deterministic generator (SplitMix64) for the random cluster.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = self.0;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            z ^= z >> 31;
            (z >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    fn random_cluster(seed: u64, n: usize) -> (Vec<Vec3>, Vec<f64>) {
        let mut rng = Rng(seed);
        let mut c: Vec<Vec3> = Vec::new();
        let mut r: Vec<f64> = Vec::new();
        while c.len() < n {
            let p = Vec3::new(rng.next(), rng.next(), rng.next()) * 3.0 - Vec3::repeat(1.5);
            let rad = 0.4 + rng.next();
            c.push(p);
            r.push(rad);
        }
        (c, r)
    }

    fn rot(axis: Vec3, angle: f64) -> Mat3 {
        *nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle).matrix()
    }

    #[test]
    fn gauss_legendre_integrates_polynomials() {
        for n in [1, 2, 5, 12, 24, 48] {
            let rule = gauss_legendre(n);
            for deg in 0..2 * n {
                let q: f64 = rule.iter().map(|(x, w)| w * x.powi(deg as i32)).sum();
                let exact = if deg % 2 == 1 {
                    0.0
                } else {
                    2.0 / (deg as f64 + 1.0)
                };
                assert!((q - exact).abs() < 1e-14, "n={n} deg={deg}: {q} vs {exact}");
            }
        }
    }

    #[test]
    fn single_sphere() {
        let c = Vec3::new(0.3, -1.2, 2.5);
        let r = 0.7;
        let p = union_mass_properties(&[c], &[r], 24);
        let v = sphere_vol(r);
        assert!(rel(p.volume, v) < 1e-12);
        assert!((p.centroid - c).norm() < 1e-12 * r);
        let i = Mat3::identity() * (0.4 * v * r * r);
        assert!(mat_rel(&p.inertia, &i) < 1e-12, "{}", p.inertia);
        assert!(p.rel_error_estimate < 1e-12);
    }

    fn check_two(c1: Vec3, r1: f64, c2: Vec3, r2: f64, tol: f64) {
        let (v, c, i) = two_sphere_union(c1, r1, c2, r2);
        for order in [24, 48] {
            let p = union_mass_properties(&[c1, c2], &[r1, r2], order);
            let ev = rel(p.volume, v);
            let ec = (p.centroid - c).norm() / (r1 + r2);
            let ei = mat_rel(&p.inertia, &i);
            assert!(
                ev < tol && ec < tol && ei < tol,
                "order {order}: {ev:e} {ec:e} {ei:e}"
            );
            // The reverse order gives the same union.
            let q = union_mass_properties(&[c2, c1], &[r2, r1], order);
            assert!(rel(q.volume, v) < tol && mat_rel(&q.inertia, &i) < tol);
        }
    }

    #[test]
    fn two_overlapping_spheres_match_lens_closed_form() {
        // Generic directions, equal and unequal radii, shallow and deep overlaps.
        let c1 = Vec3::new(0.1, 0.2, -0.3);
        let dir = Vec3::new(0.3, -0.5, 0.8).normalize();
        for &(r1, r2, d) in &[
            (1.0, 1.0, 1.0),
            (1.0, 1.0, 1.9),
            (1.0, 1.0, 0.05),
            (1.0, 0.6, 1.2),
            (1.0, 0.6, 0.5),
            (0.6, 1.0, 0.45),
            (2.0, 0.3, 2.2),
        ] {
            check_two(c1, r1, c1 + d * dir, r2, 1e-10);
        }
        // Axis-aligned (caps centred on the poles and on the equator).
        for dir in [Vec3::z(), -Vec3::z(), Vec3::x(), Vec3::y()] {
            check_two(c1, 1.0, c1 + 0.7 * dir, 0.8, 1e-10);
        }
    }

    #[test]
    fn bent_chain_of_three_spheres_matches_pairwise_lenses() {
        // A–B and B–C overlap, A and C do not: the union is A + B + C − lens(AB) − lens(BC), and
        // the middle sphere carries two disjoint caps.
        let (ca, cb) = (Vec3::new(0.2, -0.1, 0.4), Vec3::new(1.1, 0.3, 0.2));
        let cc = cb + Vec3::new(0.1, 0.8, -0.6);
        let (ra, rb, rc) = (0.8, 0.6, 0.5);
        assert!((cc - ca).norm() > ra + rc);
        let expect = Body::sphere(ca, ra)
            .add(Body::sphere(cb, rb), 1.0)
            .add(Body::sphere(cc, rc), 1.0)
            .add(lens(ca, ra, cb, rb), -1.0)
            .add(lens(cb, rb, cc, rc), -1.0)
            .props();
        let p = union_mass_properties(&[ca, cb, cc], &[ra, rb, rc], 24);
        assert!(rel(p.volume, expect.0) < 1e-12);
        assert!((p.centroid - expect.1).norm() < 1e-12);
        assert!(mat_rel(&p.inertia, &expect.2) < 1e-12);
    }

    #[test]
    fn contained_duplicate_and_tangent_spheres() {
        let c = Vec3::new(1.0, 2.0, 3.0);
        let big = union_mass_properties(&[c], &[1.0], 24);
        let same = |p: &UnionMassProperties, q: &UnionMassProperties| {
            rel(p.volume, q.volume) < 1e-12
                && (p.centroid - q.centroid).norm() < 1e-12
                && mat_rel(&p.inertia, &q.inertia) < 1e-12
        };
        // Strictly inside, concentric, internally tangent, either order.
        for (cs, rs) in [
            (vec![c, c + Vec3::new(0.2, -0.1, 0.3)], vec![1.0, 0.5]),
            (vec![c + Vec3::new(0.2, -0.1, 0.3), c], vec![0.5, 1.0]),
            (vec![c, c], vec![1.0, 0.5]),
            (vec![c, c], vec![0.5, 1.0]),
            (vec![c, c + Vec3::new(0.0, 0.0, 0.5)], vec![1.0, 0.5]),
            (vec![c + Vec3::new(0.3, 0.0, 0.4), c], vec![0.5, 1.0]),
        ] {
            let p = union_mass_properties(&cs, &rs, 24);
            assert!(same(&p, &big), "{cs:?} {rs:?}: {p:?}");
        }
        // Exact duplicates (and a triplicate mixed with a contained sphere).
        let p = union_mass_properties(&[c, c, c + Vec3::x() * 0.1, c], &[1.0, 1.0, 0.3, 1.0], 24);
        assert!(same(&p, &big), "{p:?}");

        // Externally tangent: the union is the disjoint sum.
        let (r1, r2) = (0.7, 0.4);
        let dir = Vec3::new(1.0, 2.0, -2.0) / 3.0;
        let c2 = c + (r1 + r2) * dir;
        let expect = Body::sphere(c, r1).add(Body::sphere(c2, r2), 1.0).props();
        let p = union_mass_properties(&[c, c2], &[r1, r2], 24);
        assert!(rel(p.volume, expect.0) < 1e-12);
        assert!((p.centroid - expect.1).norm() < 1e-12);
        assert!(mat_rel(&p.inertia, &expect.2) < 1e-12);
    }

    #[test]
    fn cube_cluster_2_is_eight_tangent_spheres() {
        let (c, r) = cube_cluster(2);
        let p = union_mass_properties(&c, &r, 24);
        let v1 = sphere_vol(r[0]);
        assert!(rel(p.volume, 8.0 * v1) < 1e-13);
        assert!(p.centroid.norm() < 1e-15);
        // Eight spheres at (±R, ±R, ±R): I = 8 (2/5 v R² + v · 2R²) on the diagonal.
        let i = 8.0 * v1 * (0.4 + 2.0) * r[0] * r[0];
        assert!(mat_rel(&p.inertia, &(Mat3::identity() * i)) < 1e-12);
    }

    #[test]
    fn cube_clusters_symmetry_convergence_and_brute_force() {
        for k in [3, 4, 5] {
            let (c, r) = cube_cluster(k);
            let p = union_mass_properties(&c, &r, 24);
            let q = union_mass_properties(&c, &r, 48);
            let scale = p.inertia.trace() / 3.0;
            let len = r[0];
            assert!(p.centroid.norm() < 1e-12 * len, "k={k}: {}", p.centroid);
            for a in 0..3 {
                assert!(
                    rel(p.inertia[(a, a)], scale) < 1e-11,
                    "k={k}: {}",
                    p.inertia
                );
                for b in 0..3 {
                    if a != b {
                        assert!(p.inertia[(a, b)].abs() < 1e-11 * scale, "k={k}");
                    }
                }
            }
            assert!(rel(p.volume, q.volume) < 1e-10, "k={k}");
            assert!(mat_rel(&p.inertia, &q.inertia) < 1e-10, "k={k}");
            assert!(
                p.rel_error_estimate < 1e-6,
                "k={k}: {}",
                p.rel_error_estimate
            );
            let (bv, bc, bi) = brute_force(&c, &r, 1200);
            assert!(rel(p.volume, bv) < 1e-4, "k={k}: {} vs {bv}", p.volume);
            assert!((p.centroid - bc).norm() < 1e-4 * len);
            assert!(mat_rel(&p.inertia, &bi) < 1e-4, "k={k}");
        }
    }

    #[test]
    fn random_cluster_matches_brute_force_and_converges() {
        let (c, r) = random_cluster(0x5EED_2024, 10);
        let p = union_mass_properties(&c, &r, 24);
        let q = union_mass_properties(&c, &r, 48);
        let sum: f64 = r.iter().map(|&x| sphere_vol(x)).sum();
        assert!(
            p.volume < 0.95 * sum,
            "cluster should overlap: {} vs {sum}",
            p.volume
        );
        assert!(rel(p.volume, q.volume) < 1e-9);
        assert!(mat_rel(&p.inertia, &q.inertia) < 1e-9);
        assert!((p.centroid - q.centroid).norm() < 1e-9);
        let (bv, bc, bi) = brute_force(&c, &r, 1500);
        assert!(rel(p.volume, bv) < 1e-4, "{} vs {bv}", p.volume);
        assert!((p.centroid - bc).norm() < 1e-4);
        assert!(mat_rel(&p.inertia, &bi) < 1e-4);
    }

    #[test]
    fn rotation_and_translation_covariance() {
        let (c, r) = random_cluster(7, 10);
        let p = union_mass_properties(&c, &r, 24);
        let m = rot(Vec3::new(0.2, 1.0, -0.4), 0.9);
        let t = Vec3::new(5.0, -3.0, 10.0);
        let c2: Vec<Vec3> = c.iter().map(|x| m * x + t).collect();
        let q = union_mass_properties(&c2, &r, 24);
        assert!(rel(q.volume, p.volume) < 1e-11);
        assert!((q.centroid - (m * p.centroid + t)).norm() < 1e-11);
        assert!(mat_rel(&q.inertia, &(m * p.inertia * m.transpose())) < 1e-11);
    }

    #[test]
    fn degenerate_inputs() {
        let p = union_mass_properties(&[], &[], 24);
        assert_eq!(p.volume, 0.0);
        assert_eq!(p.centroid, Vec3::zeros());
        assert_eq!(p.inertia, Mat3::zeros());
        // Zero, negative and NaN radii are ignored.
        let c = Vec3::new(1.0, 0.0, 0.0);
        let p = union_mass_properties(
            &[c, Vec3::zeros(), Vec3::y(), Vec3::z()],
            &[1.0, 0.0, -1.0, f64::NAN],
            24,
        );
        assert!(rel(p.volume, sphere_vol(1.0)) < 1e-12);
        assert!((p.centroid - c).norm() < 1e-12);
        // Order 0 is treated as 1 (crude but finite).
        let p = union_mass_properties(&[c, c + Vec3::x()], &[1.0, 1.0], 0);
        assert!(p.volume.is_finite() && p.rel_error_estimate.is_finite());
    }
}
