//! The contact history (springs and SQ warm starts) between force evaluations, kept as the
//! contact pass's tasks made it: one run per block of particles.

use super::block_starts::block_starts;
use super::capacity::fit;
use crate::contact::contact_convex_convex::WarmStart;
use crate::contact::key::{find, ContactKey};
use crate::math::Vec3;

/// What a contact carries to the next step, sorted by key, stored only where it exists: the
/// tangential spring ξ (Mindlin with history), the elastic rolling torque (EPSD), and the SQ
/// midway solve's warm start (pairs that needed a Newton solve).
///
/// Kept as the contact pass made it: one [`HistoryRun`] per task (per block of body-A
/// particles), laid end to end in key order, instead of copied into one array every step. The
/// next pass, on the same blocks (between neighbour-list rebuilds), gives each task its own run
/// back (`views`); only when the blocks changed are the runs joined once and cut anew
/// (`for_blocks`). Checkpoints see three plain lists, as before.
#[derive(Clone, Debug, Default)]
pub struct HistoryStore {
    runs: Vec<HistoryRun>,
}

/// One task's part of the [`HistoryStore`]: the entries of its block's particles as body A.
#[derive(Clone, Debug, Default)]
pub(crate) struct HistoryRun {
    pub tangential: Vec<(ContactKey, Vec3)>,
    pub rolling: Vec<(ContactKey, Vec3)>,
    pub warm: Vec<(ContactKey, WarmStart)>,
}

/// One block's entries of a [`HistoryStore`], borrowed (`HistoryStore::views`).
#[derive(Clone, Copy, Debug, Default)]
pub struct HistoryView<'a> {
    pub tangential: &'a [(ContactKey, Vec3)],
    pub rolling: &'a [(ContactKey, Vec3)],
    pub warm: &'a [(ContactKey, WarmStart)],
}

/// A forward reader of one sorted history list. The contact pass asks for its keys in
/// ascending order (a task's pairs come sorted, and each pair's sub-contacts too), so each
/// lookup moves the cursor on by the entries of contacts that ended: O(1) amortised and
/// sequential in memory, where a binary search per contact cost log₂ of the run's length in
/// dependent, cache-missing loads. A key below the cursor (not made by the pass, but allowed)
/// is found by a binary search of the part before it.
pub(crate) struct Cursor<'a, T> {
    list: &'a [(ContactKey, T)],
    at: usize,
    /// Whether the first lookup binary-searches (a list shared by all tasks, each of which
    /// starts somewhere inside it), rather than scanning from the start (a task's own run).
    seek: bool,
}

impl<'a, T: Copy> Cursor<'a, T> {
    /// Over a task's own run (its first key is near the start).
    pub(crate) fn new(list: &'a [(ContactKey, T)]) -> Self {
        Cursor {
            list,
            at: 0,
            seek: false,
        }
    }
    /// Over a list that all tasks share.
    pub(crate) fn shared(list: &'a [(ContactKey, T)]) -> Self {
        Cursor {
            list,
            at: 0,
            seek: true,
        }
    }
    /// The index of `key`'s entry, if it has one.
    #[inline]
    pub(crate) fn find_index(&mut self, key: &ContactKey) -> Option<usize> {
        let l = self.list;
        let mut i = self.at;
        if self.seek {
            i = l.partition_point(|(k, _)| k < key);
            self.seek = false;
        } else if i > 0 && l[i - 1].0 >= *key {
            i = l[..i].partition_point(|(k, _)| k < key);
        } else {
            while i < l.len() && l[i].0 < *key {
                i += 1;
            }
        }
        self.at = i;
        (l.get(i).is_some_and(|(k, _)| k == key)).then_some(i)
    }
    /// The value stored for `key`, as `key::find` gives it.
    #[inline]
    pub(crate) fn find(&mut self, key: &ContactKey) -> Option<T> {
        self.find_index(key).map(|i| self.list[i].1)
    }
}

/// One task's cursors over its [`HistoryView`], and over the separating axes the last pass
/// cached (one list for all tasks).
pub(crate) struct HistoryCursors<'a> {
    pub tangential: Cursor<'a, Vec3>,
    pub rolling: Cursor<'a, Vec3>,
    pub warm: Cursor<'a, WarmStart>,
    pub separations: Cursor<'a, Vec3>,
}

impl<'a> HistoryView<'a> {
    pub(crate) fn cursors(&self, separations: &'a [(ContactKey, Vec3)]) -> HistoryCursors<'a> {
        HistoryCursors {
            tangential: Cursor::new(self.tangential),
            rolling: Cursor::new(self.rolling),
            warm: Cursor::new(self.warm),
            separations: Cursor::shared(separations),
        }
    }
}

/// One of the store's three lists, read across its runs in key order.
pub struct HistoryList<'a, T> {
    runs: &'a [HistoryRun],
    pick: fn(&HistoryRun) -> &Vec<T>,
}

impl<'a, T: 'a> HistoryList<'a, T> {
    pub fn len(&self) -> usize {
        self.runs.iter().map(|r| (self.pick)(r).len()).sum()
    }
    pub fn is_empty(&self) -> bool {
        self.runs.iter().all(|r| (self.pick)(r).is_empty())
    }
    /// The entries in key order.
    pub fn iter(&self) -> impl Iterator<Item = &'a T> + '_ {
        let pick = self.pick;
        self.runs.iter().flat_map(move |r| pick(r).iter())
    }
    pub fn to_vec(&self) -> Vec<T>
    where
        T: Clone,
    {
        self.iter().cloned().collect()
    }
}

impl<V: Copy> HistoryList<'_, (ContactKey, V)> {
    /// The value stored for `key`: in the first run that reaches it (the runs follow each
    /// other in key order).
    pub fn find(&self, key: &ContactKey) -> Option<V> {
        let run = self
            .runs
            .iter()
            .map(self.pick)
            .find(|r| r.last().is_some_and(|l| l.0 >= *key))?;
        find(run, key)
    }
}

impl HistoryRun {
    fn view(&self) -> HistoryView<'_> {
        HistoryView {
            tangential: &self.tangential,
            rolling: &self.rolling,
            warm: &self.warm,
        }
    }

    /// Emptied, its room kept (the next pass's output lists).
    pub(crate) fn cleared(mut self) -> HistoryRun {
        self.tangential.clear();
        self.rolling.clear();
        self.warm.clear();
        self
    }

    /// Each list's spare room cut back to what the next pass would reserve (`capacity::fit`).
    pub(crate) fn fit(&mut self) {
        fit(&mut self.tangential);
        fit(&mut self.rolling);
        fit(&mut self.warm);
    }

    /// Whether every entry's body A lies in `a0 .. a1` (the lists are sorted: the ends tell).
    fn within(&self, a0: u32, a1: u32) -> bool {
        fn ends<T>(v: &[(ContactKey, T)], a0: u32, a1: u32) -> bool {
            match (v.first(), v.last()) {
                (Some(f), Some(l)) => f.0.a >= a0 && l.0.a < a1,
                _ => true,
            }
        }
        ends(&self.tangential, a0, a1) && ends(&self.rolling, a0, a1) && ends(&self.warm, a0, a1)
    }
}

impl HistoryStore {
    /// The store of the contact pass's task `runs`, in block order.
    pub(crate) fn from_runs(runs: Vec<HistoryRun>) -> HistoryStore {
        HistoryStore { runs }
    }

    /// Its runs, for the next pass to refill (emptied by `HistoryRun::cleared`).
    pub(crate) fn into_runs(self) -> Vec<HistoryRun> {
        self.runs
    }

    pub fn tangential(&self) -> HistoryList<'_, (ContactKey, Vec3)> {
        HistoryList {
            runs: &self.runs,
            pick: |r| &r.tangential,
        }
    }
    pub fn rolling(&self) -> HistoryList<'_, (ContactKey, Vec3)> {
        HistoryList {
            runs: &self.runs,
            pick: |r| &r.rolling,
        }
    }
    pub fn warm(&self) -> HistoryList<'_, (ContactKey, WarmStart)> {
        HistoryList {
            runs: &self.runs,
            pick: |r| &r.warm,
        }
    }

    /// Keep the entries whose key `f` keeps (it may change them, keeping the key order).
    pub(crate) fn retain_mut(&mut self, mut f: impl FnMut(&mut ContactKey) -> bool) {
        for r in &mut self.runs {
            r.tangential.retain_mut(|h| f(&mut h.0));
            r.rolling.retain_mut(|h| f(&mut h.0));
            r.warm.retain_mut(|h| f(&mut h.0));
        }
    }

    /// Whether run t holds exactly the entries of block t (`bounds[t] .. bounds[t + 1]`).
    fn aligned(&self, bounds: &[u32]) -> bool {
        self.runs.len() + 1 == bounds.len()
            && (self.runs.iter().enumerate()).all(|(t, r)| r.within(bounds[t], bounds[t + 1]))
    }

    /// The store ready to be cut at `bounds`: itself when its runs are the blocks' (the same
    /// blocks as the pass that made it) or when it has at most one run, else its runs joined.
    pub(crate) fn for_blocks(self, bounds: &[u32]) -> HistoryStore {
        if self.runs.len() <= 1 || self.aligned(bounds) {
            return self;
        }
        let mut one = HistoryRun::default();
        for r in self.runs {
            one.tangential.extend(r.tangential);
            one.rolling.extend(r.rolling);
            one.warm.extend(r.warm);
        }
        HistoryStore { runs: vec![one] }
    }

    /// The entries of body-A particles `bounds[t] .. bounds[t + 1]`, for every block t, from
    /// the store `for_blocks` made: run t where it kept several runs (it checked that they are
    /// the blocks'), else cut from the one run by one sweep over each list (`block_starts`).
    pub(crate) fn views(&self, bounds: &[u32]) -> Vec<HistoryView<'_>> {
        if self.runs.len() > 1 {
            debug_assert!(
                self.aligned(bounds),
                "history runs not cut for these blocks"
            );
            return self.runs.iter().map(HistoryRun::view).collect();
        }
        let one = self.runs.first().map(HistoryRun::view).unwrap_or_default();
        let t = block_starts(one.tangential, |e| e.0.a, bounds, &[]);
        let r = block_starts(one.rolling, |e| e.0.a, bounds, &[]);
        let w = block_starts(one.warm, |e| e.0.a, bounds, &[]);
        (1..bounds.len())
            .map(|k| HistoryView {
                tangential: &one.tangential[t[k - 1]..t[k]],
                rolling: &one.rolling[r[k - 1]..r[k]],
                warm: &one.warm[w[k - 1]..w[k]],
            })
            .collect()
    }
}

/// Written as three plain lists, as a struct of `Vec`s would be (checkpoints do not see the
/// runs).
impl serde::Serialize for HistoryStore {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        struct Seq<'a, T>(HistoryList<'a, T>);
        impl<T: serde::Serialize> serde::Serialize for Seq<'_, T> {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                use serde::ser::SerializeSeq;
                let mut seq = s.serialize_seq(Some(self.0.len()))?;
                for e in self.0.iter() {
                    seq.serialize_element(e)?;
                }
                seq.end()
            }
        }
        let mut st = s.serialize_struct("HistoryStore", 3)?;
        st.serialize_field("tangential", &Seq(self.tangential()))?;
        st.serialize_field("rolling", &Seq(self.rolling()))?;
        if crate::world::format::encoding_version() == 2 {
            let warm: Vec<(ContactKey, Warm2)> = (self.warm().iter())
                .map(|(k, w)| {
                    let (x_body_a, lambda) = (w.x_body_a, w.lambda());
                    (*k, Warm2 { x_body_a, lambda })
                })
                .collect();
            st.serialize_field("warm", &warm)?;
        } else {
            st.serialize_field("warm", &Seq(self.warm()))?;
        }
        st.end()
    }
}

/// A warm start as checkpoint format 2 kept it: no last move, λ in f64.
#[derive(serde::Serialize, serde::Deserialize)]
struct Warm2 {
    x_body_a: Vec3,
    lambda: f64,
}

impl<'de> serde::Deserialize<'de> for HistoryStore {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        /// The three lists, with warm starts of the current format or of format 2.
        #[derive(serde::Deserialize)]
        #[serde(rename = "HistoryStore")]
        struct Lists<W> {
            tangential: Vec<(ContactKey, Vec3)>,
            rolling: Vec<(ContactKey, Vec3)>,
            warm: Vec<(ContactKey, W)>,
        }
        let l = if crate::world::format::decoding_version() == 2 {
            let l = Lists::<Warm2>::deserialize(d)?;
            Lists {
                tangential: l.tangential,
                rolling: l.rolling,
                warm: (l.warm.into_iter())
                    .map(|(k, w)| (k, WarmStart::new(w.x_body_a, w.lambda)))
                    .collect(),
            }
        } else {
            Lists::<WarmStart>::deserialize(d)?
        };
        Ok(HistoryStore::from_runs(vec![HistoryRun {
            tangential: l.tangential,
            rolling: l.rolling,
            warm: l.warm,
        }]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cursor answers every lookup as a binary search of the whole list does: ascending
    /// keys (the contact pass), repeats, keys absent from the list, and keys that go back;
    /// from a task's run (`new`) and from a shared list (`shared`).
    #[test]
    fn cursor_agrees_with_a_binary_search() {
        let k = |a: u32, b: u32| ContactKey {
            a,
            b,
            sub_a: 0,
            sub_b: 0,
        };
        let list: Vec<(ContactKey, u32)> = (0..200u32)
            .filter(|x| x % 3 != 1)
            .map(|x| (k(x / 10, x % 10), x))
            .collect();
        let mut asked: Vec<ContactKey> = (0..220u32).map(|x| k(x / 10, x % 10)).collect();
        let back: Vec<ContactKey> = [150u32, 3, 3, 77, 60, 199, 0]
            .iter()
            .map(|&x| k(x / 10, x % 10))
            .collect();
        asked.extend(&back);
        for shared in [false, true] {
            let mut c = if shared {
                Cursor::shared(&list)
            } else {
                Cursor::new(&list)
            };
            for key in &asked {
                assert_eq!(c.find(key), find(&list, key), "{key:?} (shared {shared})");
            }
        }
    }

    fn key(a: u32, b: u32) -> ContactKey {
        ContactKey {
            a,
            b,
            sub_a: 0,
            sub_b: 0,
        }
    }

    /// A store of springs `(a, b)` for the given keys, cut into runs at `bounds`.
    fn store(keys: &[(u32, u32)], bounds: &[u32]) -> HistoryStore {
        let runs = bounds
            .windows(2)
            .map(|w| HistoryRun {
                tangential: (keys.iter())
                    .filter(|k| k.0 >= w[0] && k.0 < w[1])
                    .map(|&(a, b)| (key(a, b), Vec3::new(a as f64, b as f64, 0.0)))
                    .collect(),
                rolling: Vec::new(),
                warm: (keys.iter())
                    .filter(|k| k.0 >= w[0] && k.0 < w[1] && k.1 % 3 == 0)
                    .map(|&(a, b)| {
                        let w = WarmStart::new(Vec3::new(b as f64, 0.0, 0.0), a as f64);
                        (key(a, b), w)
                    })
                    .collect(),
            })
            .collect();
        HistoryStore::from_runs(runs)
    }

    /// Whatever runs the store was made of (the pass's own blocks, other blocks, one run, none),
    /// `for_blocks` + `views` give every block exactly its particles' entries, in key order, and
    /// the store reads (and is written to a checkpoint) as one sorted list.
    #[test]
    fn history_views_hold_each_blocks_entries_whatever_the_runs() {
        let mut keys = Vec::new();
        for a in 0..40u32 {
            for b in (a + 1)..(a + 1 + a % 4) {
                keys.push((a, b));
            }
        }
        let flat: Vec<ContactKey> = keys.iter().map(|&(a, b)| key(a, b)).collect();
        let blocks = [0u32, 7, 8, 20, 33, 40];
        // The last: as many runs as blocks, cut elsewhere.
        let made_for: [&[u32]; 5] = [
            &blocks,
            &[0, 10, 25, 40],
            &[0, 40],
            &[0, 3, 40],
            &[0, 5, 9, 20, 30, 40],
        ];
        for bounds in made_for {
            let s = store(&keys, bounds);
            assert_eq!(s.tangential().iter().map(|e| e.0).collect::<Vec<_>>(), flat);
            assert_eq!(s.tangential().len(), keys.len());
            assert_eq!(
                s.tangential().find(&key(17, 18)),
                Some(Vec3::new(17.0, 18.0, 0.0))
            );
            assert_eq!(s.tangential().find(&key(17, 30)), None);
            let bytes = postcard::to_stdvec(&s).unwrap();
            let back: HistoryStore = postcard::from_bytes(&bytes).unwrap();
            assert_eq!(back.tangential().to_vec(), s.tangential().to_vec());
            let kept_runs = bounds == &blocks[..];
            let s = s.for_blocks(&blocks);
            assert_eq!(s.runs.len(), if kept_runs { 5 } else { 1 }, "{bounds:?}");
            let views = s.views(&blocks);
            assert_eq!(views.len(), blocks.len() - 1);
            for (t, v) in views.iter().enumerate() {
                let want: Vec<ContactKey> = (flat.iter().copied())
                    .filter(|k| k.a >= blocks[t] && k.a < blocks[t + 1])
                    .collect();
                let got: Vec<ContactKey> = v.tangential.iter().map(|e| e.0).collect();
                assert_eq!(got, want, "block {t}, runs made for {bounds:?}");
                let warm: Vec<ContactKey> = v.warm.iter().map(|e| e.0).collect();
                let want_warm: Vec<ContactKey> =
                    want.into_iter().filter(|k| k.b % 3 == 0).collect();
                assert_eq!(warm, want_warm);
            }
        }
        let none = HistoryStore::default().for_blocks(&blocks);
        assert!(none.views(&blocks).iter().all(|v| v.tangential.is_empty()));
    }
}
