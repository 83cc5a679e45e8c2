use crate::contact::{ContactGeometry, WarmStart};
use crate::math::Vec3;

/// Bit set in `ContactKey::b` when body B is a wall (the rest of `b` is the wall index).
pub const WALL_FLAG: u32 = 1 << 31;

/// Identifies one (sub-)contact across steps: particle a < particle b (or a wall), and the
/// sub-sphere indices of multi-spheres (0 otherwise). Ordered, so contact lists sort
/// deterministically.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, serde::Serialize, serde::Deserialize,
)]
pub struct ContactKey {
    pub a: u32,
    pub b: u32,
    pub sub_a: u32,
    pub sub_b: u32,
}

impl ContactKey {
    pub fn is_wall(&self) -> bool {
        self.b & WALL_FLAG != 0
    }
    pub fn wall_index(&self) -> usize {
        (self.b & !WALL_FLAG) as usize
    }
}

/// One live contact: geometry, the force on body B, and the SQ warm start carried to the next
/// step. (Spring histories live in [`HistoryStore`], only when the effect needs them.)
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct ContactRecord {
    pub key: ContactKey,
    pub geom: ContactGeometry,
    /// Force on body B (body A gets the opposite).
    pub force: Vec3,
    /// Rolling-resistance couple on body A (body B gets the opposite); zero without rolling.
    pub couple: Vec3,
    pub warm: WarmStart,
    /// Periodic image shift of body B: B was seen at `pos[b] + shift` (zero for walls and for
    /// pairs that do not cross a periodic boundary).
    pub shift: Vec3,
    /// Newton iterations of the midway solve (0 for closed-form pairs).
    pub iterations: u32,
    pub fallback: bool,
    /// Kind of pair: true when a midway solve was needed.
    pub newton: bool,
}

/// Per-contact springs, sorted by key, stored only for the models that have them: the tangential
/// spring ξ (Mindlin with history) and the elastic rolling torque (EPSD).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct HistoryStore {
    pub tangential: Vec<(ContactKey, Vec3)>,
    pub rolling: Vec<(ContactKey, Vec3)>,
}

/// Find the value stored for `key` in a sorted list.
#[inline]
pub fn find(list: &[(ContactKey, Vec3)], key: &ContactKey) -> Option<Vec3> {
    list.binary_search_by(|(k, _)| k.cmp(key))
        .ok()
        .map(|i| list[i].1)
}
