//! The per-pair separating-axis cache of SQ–SQ pairs.
//!
//! Near-but-apart SQ pairs pass the OBB test and the centre-line support test often (a packed bed
//! has about as many of them as contacts), and each then cost a cold midway solve to learn that
//! they are apart. When a solve finds a pair apart, the normal at its midway point is a separating
//! axis u, checked exactly with the support functions: h_A(u) + h_B(−u) < (c_B − c_A)·u. Kept
//! for the next step, the same one-axis test (two support values) proves most such pairs apart
//! again without a solve. The test is a proof, so the contacts found are the same with or without
//! the cache (a test runs both and compares bit for bit). Pairs the centre-line test proves apart
//! are cached with that axis too.
//!
//! Budgets: even the one-axis test costs two support values (for N4 six cube roots), every step,
//! for every pair near but apart. The gap along a fixed axis u can only shrink as fast as the
//! bodies move: by at most |Δc_A| + |Δc_B| + r_A θ_A + r_B θ_B (Δc the centre's displacement, θ
//! the rotation angle, r the bounding radius: the support function is r-Lipschitz in the
//! direction). Each particle's odometer O (`pipeline/odometer.rs`) sums exactly these moves over
//! the evaluations, so the gap at a later time t is at least g_0 − (O_A(t) − O_A(t_0)) −
//! (O_B(t) − O_B(t_0)): the entry keeps the budget g_0 + O_A(t_0) + O_B(t_0) and the pair stays
//! proven apart while budget − O_A − O_B > 0, without any support evaluation. The odometers
//! never reset while the particles stay the same, so budgets outlive neighbour-list rebuilds.

use super::contact_convex_convex::WarmStart;
use super::convex::{ConvexGauge, SqPose};
use super::key::ContactKey;
use crate::math::Vec3;

/// The separations an evaluation proves, for the next one: per SQ–SQ pair apart, its axis and
/// its *budget* (a lower bound on the gap along the axis plus the two particles' odometer
/// readings at the time it was proven; −∞ when there were no odometers).
#[derive(Default)]
pub(crate) struct SepOut {
    pub axes: Vec<(ContactKey, Vec3)>,
    pub budgets: Vec<f64>,
}

impl SepOut {
    pub fn push(&mut self, k: ContactKey, u: Vec3, budget: f64) {
        self.axes.push((k, u));
        self.budgets.push(budget);
    }
}

/// The gap h along the world unit vector `u` (from A towards B) between the support planes of
/// A and B, if positive (then the bodies are apart): (c_B − c_A)·u − h_A(u) − h_B(−u).
/// The cheap upper bounds of the support values are tried first (a lower bound of the gap, so
/// a sound budget); the exact values only where the bounds do not prove the pair apart (they
/// take fractional powers for N ≥ 5: the `pow` calls were 16 % of an SQ(N8) bed's step).
#[inline]
pub(crate) fn gap_along(a: &SqPose, b: &SqPose, u: &Vec3) -> Option<f64> {
    let (ua, ub) = (a.rot.tr_mul(u), b.rot.tr_mul(&(-u)));
    let d = (b.pos - a.pos).dot(u);
    let lower = d - (a.shape.support_value_bound(&ua) + b.shape.support_value_bound(&ub));
    if lower > 0.0 {
        return Some(lower);
    }
    if a.shape.support_bound_is_exact() && b.shape.support_bound_is_exact() {
        return None; // the bounds were the exact values (to their rounding margin)
    }
    let gap = d - (a.shape.support_value(&ua) + b.shape.support_value(&ub));
    (gap > 0.0).then_some(gap)
}

/// After a solve that found the pair apart: A's normal at the midway point and the gap along
/// it, if it is a separating axis.
pub(crate) fn axis_from_solve(a: &SqPose, b: &SqPose, warm: &WarmStart) -> Option<(Vec3, f64)> {
    let x = a.pos + a.rot * warm.x_body_a;
    let (_, g) = a.value_grad(&x);
    let n = g.try_normalize(1e-300)?;
    let u = if n.dot(&(b.pos - a.pos)) >= 0.0 {
        n
    } else {
        -n
    };
    gap_along(a, b, &u).map(|g| (u, g))
}
