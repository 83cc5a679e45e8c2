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

/// One live contact: geometry and the force on body B. Only what every contact has: the SQ
/// warm start lives with the springs in [`HistoryStore`] (SQ pairs only), and a periodic pair's
/// image shift is recomputed where it is needed (`Periodic::shift` of the
/// contact point to body B), so a sphere bed moves 144 bytes a contact, not 200.
#[derive(Clone, Copy, Debug, serde::Serialize, serde::Deserialize)]
pub struct ContactRecord {
    pub key: ContactKey,
    pub geom: ContactGeometry,
    /// Force on body B (body A gets the opposite).
    pub force: Vec3,
    /// Rolling-resistance couple on body A (body B gets the opposite); zero without rolling.
    pub couple: Vec3,
    /// Newton iterations of the midway solve (0 for closed-form pairs).
    pub iterations: u32,
    pub fallback: bool,
    /// Kind of pair: true when a midway solve was needed.
    pub newton: bool,
}

/// What a contact carries to the next step, sorted by key, stored only where it exists: the
/// tangential spring ξ (Mindlin with history), the elastic rolling torque (EPSD), and the SQ
/// midway solve's warm start (pairs that needed a Newton solve).
#[derive(Clone, Debug, Default, serde::Serialize, serde::Deserialize)]
pub struct HistoryStore {
    pub tangential: Vec<(ContactKey, Vec3)>,
    pub rolling: Vec<(ContactKey, Vec3)>,
    pub warm: Vec<(ContactKey, WarmStart)>,
}

/// A borrowed [`HistoryStore`], possibly narrowed to a key range (`within`).
#[derive(Clone, Copy, Debug, Default)]
pub struct HistoryView<'a> {
    pub tangential: &'a [(ContactKey, Vec3)],
    pub rolling: &'a [(ContactKey, Vec3)],
    pub warm: &'a [(ContactKey, WarmStart)],
}

impl HistoryStore {
    pub fn view(&self) -> HistoryView<'_> {
        HistoryView {
            tangential: &self.tangential,
            rolling: &self.rolling,
            warm: &self.warm,
        }
    }
}

impl<'a> HistoryView<'a> {
    /// Only the entries with keys of the pairs (lo.a, lo.b) ..= (hi.a, hi.b), every sub-contact.
    pub fn within(&self, lo: (u32, u32), hi: (u32, u32)) -> HistoryView<'a> {
        HistoryView {
            tangential: key_range(self.tangential, |e| e.0, lo, hi),
            rolling: key_range(self.rolling, |e| e.0, lo, hi),
            warm: key_range(self.warm, |e| e.0, lo, hi),
        }
    }
}

/// The part of `list` (sorted by `key`) whose keys belong to the pairs (lo.a, lo.b) ..=
/// (hi.a, hi.b). A parallel task's candidate pairs are a run of the sorted pair list, so each
/// task searches only its own stretch of last step's contacts and history: a few hundred entries
/// that stay in cache, instead of the whole list (a binary search over it misses the cache at
/// every level once the contact list outgrows it, and costs log n).
pub fn key_range<T>(
    list: &[T],
    key: impl Fn(&T) -> ContactKey,
    lo: (u32, u32),
    hi: (u32, u32),
) -> &[T] {
    let lo = ContactKey {
        a: lo.0,
        b: lo.1,
        sub_a: 0,
        sub_b: 0,
    };
    let hi = ContactKey {
        a: hi.0,
        b: hi.1,
        sub_a: u32::MAX,
        sub_b: u32::MAX,
    };
    let start = list.partition_point(|e| key(e) < lo);
    let end = start + list[start..].partition_point(|e| key(e) <= hi);
    &list[start..end]
}

/// Find the value stored for `key` in a sorted list.
#[inline]
pub fn find<T: Copy>(list: &[(ContactKey, T)], key: &ContactKey) -> Option<T> {
    list.binary_search_by(|(k, _)| k.cmp(key))
        .ok()
        .map(|i| list[i].1)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `key_range` keeps exactly the entries whose (a, b) lies in the pair range, against a
    /// plain filter, for ranges that start and end inside, before and after the list.
    #[test]
    fn key_range_is_the_filter_of_the_pair_range() {
        let mut keys = Vec::new();
        let mut k = 7u64;
        for _ in 0..400 {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let r = |s: u32, m: u64| ((k >> s) % m) as u32;
            let b = if r(40, 4) == 0 {
                WALL_FLAG | r(20, 3)
            } else {
                r(24, 30)
            };
            keys.push(ContactKey {
                a: r(33, 30),
                b,
                sub_a: r(10, 3),
                sub_b: r(5, 2),
            });
        }
        keys.sort();
        keys.dedup();
        let pair = |c: &ContactKey| (c.a, c.b);
        for lo in [(0, 0), (3, 5), (12, WALL_FLAG), (29, 0), (31, 0)] {
            for hi in [
                (0, 0),
                (4, WALL_FLAG | 2),
                (20, 20),
                (29, u32::MAX),
                (40, 0),
            ] {
                let got = key_range(&keys, |c| *c, lo, hi);
                let want: Vec<ContactKey> = keys
                    .iter()
                    .filter(|c| pair(c) >= lo && pair(c) <= hi)
                    .copied()
                    .collect();
                assert_eq!(got, &want[..], "{lo:?} ..= {hi:?}");
            }
        }
    }
}
