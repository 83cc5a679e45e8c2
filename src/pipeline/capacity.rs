//! How much room the lists a force evaluation keeps for the next one reserve, and when their
//! spare room is cut back (see `buffers.rs`).

/// `v`'s spare room cut back once it is more than twice what was used (after a neighbour-list
/// rebuild a task reserves one contact per candidate): the kept outputs then hold about one
/// step's contacts, not the candidates'. A reallocation only then, not every step.
pub(crate) fn trim<T>(v: &mut Vec<T>) {
    let l = v.len();
    if v.capacity() > 2 * l + 64 {
        v.shrink_to(l + l / 4 + 16);
    }
}

/// The room a task reserves for a list of which its block made `len` entries last pass: some
/// growth without a reallocation.
pub(crate) fn room(len: usize) -> usize {
    len + len / 8 + 16
}

/// The room a task asks of a kept history run for `len` entries last pass: below what `fit`
/// leaves a run (`room`), so that the run written two passes ago takes a count up to an eighth
/// higher than its own without a reallocation.
pub(crate) fn hist_room(len: usize) -> usize {
    len + 16
}

/// `v`'s spare room cut back to `room` of its length once it is a quarter above that: for the
/// history runs, which are kept (two sets, the one read and the one written) and so must hold
/// no more than the contacts need. Not below what the next pass reserves: no reallocation
/// back and forth.
pub(crate) fn fit<T>(v: &mut Vec<T>) {
    let r = room(v.len());
    if v.capacity() > r + r / 4 {
        v.shrink_to(r);
    }
}
