//! A global allocator that asks for transparent huge pages for large blocks.

use std::alloc::{GlobalAlloc, Layout, System};

/// Blocks at least this large are aligned to [`HUGE_PAGE`] and advised.
const HUGE_MIN: usize = 4 << 20;

/// The size of a transparent huge page on x86_64 and aarch64 Linux.
const HUGE_PAGE: usize = 2 << 20;

/// The system allocator, except that blocks of 4 MiB or more are aligned
/// to 2 MiB and, on Linux, advised `MADV_HUGEPAGE`: the kernel then backs
/// them with 2 MiB pages when it can, one TLB entry instead of 512. Where
/// the kernel's THP mode is `never` (or off Linux) this is the system
/// allocator with a stricter alignment. Use it with
/// `#[global_allocator] static A: HugePageAlloc = HugePageAlloc;`.
#[derive(Debug, Default, Clone, Copy)]
pub struct HugePageAlloc;

/// The layout a block of `layout` is really allocated with.
fn actual(layout: Layout) -> Layout {
    if layout.size() >= HUGE_MIN && layout.align() < HUGE_PAGE {
        // Cannot fail: HUGE_PAGE is a power of two and the size was valid
        // for a smaller alignment far below isize::MAX - HUGE_PAGE.
        Layout::from_size_align(layout.size(), HUGE_PAGE).unwrap_or(layout)
    } else {
        layout
    }
}

/// Advises the kernel to back `[ptr, ptr + size)` with huge pages.
fn advise(ptr: *mut u8, size: usize) {
    #[cfg(target_os = "linux")]
    if !ptr.is_null() && size >= HUGE_MIN {
        // SAFETY: `ptr` starts a live block of `size` bytes that this
        // allocator just obtained and 2 MiB-aligned (so page-aligned);
        // madvise with MADV_HUGEPAGE changes no contents and no mapping,
        // and its failure (e.g. THP compiled out) is harmless.
        unsafe {
            libc::madvise(ptr.cast(), size, libc::MADV_HUGEPAGE);
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (ptr, size);
}

// SAFETY: every block comes from `System` with `actual(layout)`, which has
// the requested size and an alignment at least the requested one, and goes
// back to `System` with the same `actual(layout)` (a pure function of the
// layout the caller passes back).
unsafe impl GlobalAlloc for HugePageAlloc {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: `actual` keeps the caller's nonzero size.
        let p = unsafe { System.alloc(actual(layout)) };
        advise(p, layout.size());
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: as in `alloc`.
        let p = unsafe { System.alloc_zeroed(actual(layout)) };
        advise(p, layout.size());
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` was allocated by `System` with `actual(layout)`.
        unsafe { System.dealloc(ptr, actual(layout)) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: the caller guarantees a valid `new_size` for `layout`'s
        // alignment.
        let new = unsafe { Layout::from_size_align_unchecked(new_size, layout.align()) };
        if actual(layout) == layout && actual(new) == new {
            // Both small: the system's own realloc (it may grow in place).
            // SAFETY: `ptr` came from `System` with `layout` itself.
            return unsafe { System.realloc(ptr, layout, new_size) };
        }
        // SAFETY: `new` has a nonzero size (the caller's contract).
        let p = unsafe { self.alloc(new) };
        if !p.is_null() {
            // SAFETY: both blocks are live, distinct, and at least
            // `min(old, new)` bytes long.
            unsafe {
                std::ptr::copy_nonoverlapping(ptr, p, layout.size().min(new_size));
                self.dealloc(ptr, layout);
            }
        }
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn large_blocks_are_huge_page_aligned_and_small_ones_untouched() {
        let small = Layout::from_size_align(1000, 8).unwrap();
        assert_eq!(actual(small), small);
        let large = Layout::from_size_align(HUGE_MIN, 8).unwrap();
        assert_eq!(actual(large).align(), HUGE_PAGE);
        assert_eq!(actual(large).size(), HUGE_MIN);
    }

    #[test]
    fn growing_across_the_threshold_keeps_the_contents() {
        let a = HugePageAlloc;
        let layout = Layout::from_size_align(1 << 20, 8).unwrap();
        // SAFETY: sizes are nonzero; every pointer is used within its block
        // and freed once with the layout it has at that moment.
        unsafe {
            let p = a.alloc(layout);
            assert!(!p.is_null());
            for i in 0..layout.size() {
                *p.add(i) = (i % 251) as u8;
            }
            let q = a.realloc(p, layout, 8 << 20);
            assert!(!q.is_null());
            assert_eq!(q as usize % HUGE_PAGE, 0);
            for i in 0..layout.size() {
                assert_eq!(*q.add(i), (i % 251) as u8);
            }
            let big = Layout::from_size_align(8 << 20, 8).unwrap();
            let r = a.realloc(q, big, 1 << 10);
            assert!(!r.is_null());
            for i in 0..1 << 10 {
                assert_eq!(*r.add(i), (i % 251) as u8);
            }
            a.dealloc(r, Layout::from_size_align(1 << 10, 8).unwrap());
        }
    }
}
