//! A cache-line prefetch hint.

/// Asks the processor to bring the cache line holding `*x` towards L1, so
/// that a later read of it overlaps its memory latency with other work. A
/// hint only: no effect on any value, and none on targets without one.
#[inline(always)]
pub fn prefetch<T>(x: &T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: `prefetcht0` is part of SSE, which every x86_64 processor
    // has; it never faults, whatever the address (here a valid reference).
    unsafe {
        use core::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>((x as *const T).cast::<i8>());
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = x;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn prefetch_changes_nothing() {
        let v: Vec<u64> = (0..1000).collect();
        for x in &v {
            prefetch(x);
        }
        assert_eq!(v.iter().sum::<u64>(), 999 * 1000 / 2);
    }
}
