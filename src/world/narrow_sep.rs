//! The per-pair separating-axis cache of SQ–SQ pairs.
//!
//! Near-but-apart SQ pairs pass the OBB test and the centre-line support test often (a packed bed
//! has about as many of them as contacts), and each then cost a cold midway solve to learn that
//! they are apart. When a solve finds a pair apart, the normal at its midway point is a separating
//! axis u, checked exactly with the support functions: h_A(u) + h_B(−u) < (c_B − c_A)·u. Kept
//! for the next step, the same one-axis test (two support values) proves most such pairs apart
//! again without a solve. The test is a proof, so the contacts found are the same with or without
//! the cache (a test runs both and compares bit for bit).

use super::contacts::ContactKey;
use crate::contact::{ConvexGauge, SqPose, WarmStart};
use crate::math::Vec3;

/// True if the support functions of A and B along the world unit vector `u` (from A towards B)
/// do not reach each other.
#[inline]
pub(super) fn separated_along(a: &SqPose, b: &SqPose, u: &Vec3) -> bool {
    let ha = a.shape.support_value(&a.rot.tr_mul(u));
    let hb = b.shape.support_value(&b.rot.tr_mul(&(-u)));
    ha + hb < (b.pos - a.pos).dot(u)
}

/// The cached axis of pair `key`, if the last evaluation stored one.
#[inline]
pub(super) fn cached_axis(cache: &[(ContactKey, Vec3)], key: &ContactKey) -> Option<Vec3> {
    cache
        .binary_search_by(|e| e.0.cmp(key))
        .ok()
        .map(|k| cache[k].1)
}

/// After a solve that found the pair apart: A's normal at the midway point, if it is a
/// separating axis.
pub(super) fn axis_from_solve(a: &SqPose, b: &SqPose, warm: &WarmStart) -> Option<Vec3> {
    let x = a.pos + a.rot * warm.x_body_a;
    let (_, g) = a.value_grad(&x);
    let n = g.try_normalize(1e-300)?;
    let u = if n.dot(&(b.pos - a.pos)) >= 0.0 {
        n
    } else {
        -n
    };
    separated_along(a, b, &u).then_some(u)
}
