//! The key that identifies one (sub-)contact across steps, and the lookup of a key in a
//! key-sorted list.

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
    #[inline]
    pub fn is_wall(&self) -> bool {
        self.b & WALL_FLAG != 0
    }
    #[inline]
    pub fn wall_index(&self) -> usize {
        (self.b & !WALL_FLAG) as usize
    }
}

/// Find the value stored for `key` in a sorted list.
#[inline]
pub fn find<T: Copy>(list: &[(ContactKey, T)], key: &ContactKey) -> Option<T> {
    list.binary_search_by(|(k, _)| k.cmp(key))
        .ok()
        .map(|i| list[i].1)
}
