//! Ordering the entries of the bucket the cursor reaches.

use super::Far;

/// Buckets up to this size are insertion-sorted (cheaper than the library
/// sort for the few entries a well-tuned bucket holds).
pub(super) const SMALL_BUCKET: usize = 16;

/// Sorts `v` latest first; returns the number of element moves.
#[inline]
pub(super) fn insertion_sort_latest_first(v: &mut [Far]) -> u64 {
    let mut moves = v.len() as u64;
    for j in 1..v.len() {
        let f = v[j];
        let mut i = j;
        while i > 0 && v[i - 1].ascending(&f).is_lt() {
            v[i] = v[i - 1];
            i -= 1;
        }
        v[i] = f;
        moves += (j - i) as u64;
    }
    moves
}
