//! The live contacts, in key order, as the parallel contact pass made them: one run of records
//! per task, kept as it is instead of copied into one array (at 1e5 contacts, 14 MB). The
//! records are output, made only by the force evaluations whose contacts can be seen (the last
//! of a `step(n)` call, or every one when a removal rule re-reduces from them): the forces come
//! from the pass's tallies (`pipeline/reduce.rs`).

use super::contact_record::ContactRecord;

/// Contact records sorted by key, stored as consecutive non-empty runs.
#[derive(Clone, Debug, Default)]
pub struct ContactList {
    runs: Vec<Vec<ContactRecord>>,
    len: usize,
}

impl ContactList {
    /// The list of the runs laid end to end (each sorted, each after the one before). Each
    /// run is cut to its length: the list is kept until the next call, and its tasks reserved
    /// one record per candidate.
    pub(crate) fn from_runs(runs: impl IntoIterator<Item = Vec<ContactRecord>>) -> ContactList {
        let runs: Vec<_> = runs
            .into_iter()
            .filter(|r| !r.is_empty())
            .map(|mut r| {
                r.shrink_to_fit();
                r
            })
            .collect();
        let len = runs.iter().map(Vec::len).sum();
        ContactList { runs, len }
    }

    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The records in key order.
    pub fn iter(&self) -> impl Iterator<Item = &ContactRecord> + '_ {
        self.runs.iter().flatten()
    }

    /// The runs, each sorted, each after the one before (no particle's records as body A are
    /// split between two runs).
    pub(crate) fn runs(&self) -> &[Vec<ContactRecord>] {
        &self.runs
    }

    /// Keep the records for which `f` is true (it may change them, keeping the key order).
    pub fn retain_mut(&mut self, mut f: impl FnMut(&mut ContactRecord) -> bool) {
        for r in &mut self.runs {
            r.retain_mut(&mut f);
        }
        self.runs.retain(|r| !r.is_empty());
        self.len = self.runs.iter().map(Vec::len).sum();
    }
}

impl std::ops::Index<usize> for ContactList {
    type Output = ContactRecord;
    fn index(&self, mut i: usize) -> &ContactRecord {
        for r in &self.runs {
            if i < r.len() {
                return &r[i];
            }
            i -= r.len();
        }
        panic!("contact {} of {}", i, self.len)
    }
}

/// Written as one sequence of records, as a `Vec` would be (checkpoints do not see the runs).
impl serde::Serialize for ContactList {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeSeq;
        let mut seq = s.serialize_seq(Some(self.len))?;
        for c in self.iter() {
            seq.serialize_element(c)?;
        }
        seq.end()
    }
}

impl<'de> serde::Deserialize<'de> for ContactList {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        Vec::<ContactRecord>::deserialize(d).map(|v| ContactList::from_runs([v]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::key::ContactKey;
    use crate::math::Vec3;

    fn rec(a: u32, b: u32) -> ContactRecord {
        ContactRecord {
            key: ContactKey {
                a,
                b,
                sub_a: 0,
                sub_b: 0,
            },
            geom: crate::contact::geometry::ContactGeometry {
                point: Vec3::zeros(),
                normal: Vec3::x(),
                overlap: 0.0,
                radius_a: 1.0,
                radius_b: 1.0,
            },
            force: Vec3::zeros(),
            couple: Vec3::zeros(),
            iterations: 0,
            fallback: false,
            newton: false,
        }
    }

    /// Indexing and filtering the runs agree with the same operations on the list as one
    /// array (runs of several lengths, empty runs dropped).
    #[test]
    fn runs_behave_as_one_sorted_array() {
        let keys: Vec<(u32, u32)> = (0..40u32).map(|k| (k / 3, k / 3 + 1 + k % 3)).collect();
        let cuts = [0, 0, 5, 6, 17, 17, 30, 40];
        let runs = cuts
            .windows(2)
            .map(|c| keys[c[0]..c[1]].iter().map(|&(a, b)| rec(a, b)).collect());
        let list = ContactList::from_runs(runs);
        let flat: Vec<ContactRecord> = keys.iter().map(|&(a, b)| rec(a, b)).collect();
        assert_eq!(list.len(), flat.len());
        for (i, c) in flat.iter().enumerate() {
            assert_eq!(list[i].key, c.key);
        }
        let mut kept = list.clone();
        kept.retain_mut(|c| c.key.a % 4 != 1);
        let want: Vec<_> = flat
            .iter()
            .filter(|c| c.key.a % 4 != 1)
            .map(|c| c.key)
            .collect();
        assert_eq!(kept.iter().map(|c| c.key).collect::<Vec<_>>(), want);
        assert_eq!(kept.len(), want.len());
    }
}
