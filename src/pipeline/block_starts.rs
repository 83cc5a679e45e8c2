//! Where each parallel task's run of a sorted list starts.

/// For each of the increasing `bounds`, the first index of `list` (sorted by `first`) whose
/// `first` is not below it: where each parallel task's run of the list starts. `hint[k]`, where
/// given, is tried first: it is the answer if the entries on either side of it straddle the
/// bound (the last step's starts, when neither the blocks nor the list changed: two adjacent
/// entries, one cache line). Otherwise the search gallops forward from the last answer, so the
/// sweep reads only entries near the run boundaries instead of a binary search over the whole
/// list per task (log n steps, the outer ones out of cache once the list outgrows it).
pub fn block_starts<T>(
    list: &[T],
    first: impl Fn(&T) -> u32,
    bounds: &[u32],
    hint: &[usize],
) -> Vec<usize> {
    let mut out = Vec::with_capacity(bounds.len());
    let mut lo = 0;
    for (k, &b) in bounds.iter().enumerate() {
        if let Some(&h) = hint.get(k) {
            let fits = h >= lo
                && h <= list.len()
                && (h == 0 || first(&list[h - 1]) < b)
                && (h == list.len() || first(&list[h]) >= b);
            if fits {
                lo = h;
                out.push(h);
                continue;
            }
        }
        // Gallop: the answer lies in (lo + step / 2, lo + step].
        let mut step = 1;
        while lo + step <= list.len() && first(&list[lo + step - 1]) < b {
            step *= 2;
        }
        let from = lo + step / 2;
        let to = (lo + step).min(list.len());
        lo = from + list[from..to].partition_point(|e| first(e) < b);
        out.push(lo);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `block_starts` finds, for every bound, the first entry not below it: against a plain
    /// `partition_point` per bound, on lists with gaps, repeats and bounds past both ends.
    #[test]
    fn block_starts_agree_with_a_search_per_bound() {
        let mut k = 7u64;
        let mut next = |m: u64| {
            k = k
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((k >> 33) % m) as u32
        };
        for len in [0usize, 1, 2, 7, 100, 1000] {
            let mut list: Vec<u32> = (0..len).map(|_| next(300)).collect();
            list.sort();
            let mut bounds: Vec<u32> = (0..20).map(|_| next(320)).collect();
            bounds.extend([0, 0, 400]);
            bounds.sort();
            let want: Vec<usize> = bounds
                .iter()
                .map(|b| list.partition_point(|x| x < b))
                .collect();
            assert_eq!(block_starts(&list, |x| *x, &bounds, &[]), want, "len {len}");
            // Right hints, wrong hints (off by one either way, past the end), partial hints.
            assert_eq!(block_starts(&list, |x| *x, &bounds, &want), want);
            for d in [-1i64, 1, 5000] {
                let bad: Vec<usize> = want
                    .iter()
                    .map(|&h| (h as i64 + d).max(0) as usize)
                    .collect();
                assert_eq!(block_starts(&list, |x| *x, &bounds, &bad), want, "d {d}");
            }
            assert_eq!(
                block_starts(&list, |x| *x, &bounds, &want[..want.len() / 2]),
                want
            );
        }
    }
}
